// The light panel: the 360° source with the detected lights (id, circle of their angular size)
// and the rejected candidates (with their reasons) drawn on it, the per-light values, and the
// detection's working width (a document setting: editing it estimates again).
#include "panels.hpp"

#include <lumis/core/error.hpp>
#include <lumis/scene/document/commands.hpp>

#include <imgui.h>

#include <cmath>

namespace lumis::editor {
namespace {

// The equirectangular convention (design.md): u = az / 2π + 0.5, v = 0.5 − el / π.
ImVec2 onPanorama(const Light& light, ImVec2 origin, ImVec2 size)
{
    const double u = light.azimuth_deg / 360.0 + 0.5, v = 0.5 - light.elevation_deg / 180.0;
    return ImVec2(origin.x + static_cast<float>(u) * size.x, origin.y + static_cast<float>(v) * size.y);
}

} // namespace

void drawLightPanel(EditorState& state, const Layout& layout)
{
    if (!state.show_lights)
        return;
    const float width = layout.viewport_x + layout.viewport_w;
    const float x = width * 0.52f, w = width * 0.30f;
    ImGui::SetNextWindowPos(ImVec2(x, layout.bottom_y));
    ImGui::SetNextWindowSize(ImVec2(w, layout.bottom_h));
    ImGui::Begin("Lights", &state.show_lights, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
    const StillEstimate& estimate = state.viewport->estimate();
    if (!estimate.error().empty())
        ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.35f, 1.0f), "%s", estimate.error().c_str());
    if (!estimate.hasPanorama()) {
        ImGui::TextDisabled("The scene names no 360° source (settings.panorama).");
        ImGui::End();
        return;
    }
    if (state.panorama_texture.empty() && !estimate.panoramaPreview().empty())
        state.panorama_texture.upload(estimate.panoramaPreview());
    const float image_w = ImGui::GetContentRegionAvail().x;
    const ImVec2 size(image_w, image_w / 2.0f);
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    ImGui::Image(state.panorama_texture.imguiId(), size);
    ImDrawList* draw = ImGui::GetWindowDrawList();
    const LightEstimate& lights = estimate.estimate();
    const ImVec2 mouse = ImGui::GetIO().MousePos;
    for (const RejectedLight& rejected : lights.rejected) {
        const ImVec2 p = onPanorama(rejected.light, origin, size);
        draw->AddLine(ImVec2(p.x - 4, p.y - 4), ImVec2(p.x + 4, p.y + 4), IM_COL32(160, 160, 160, 255), 1.5f);
        draw->AddLine(ImVec2(p.x - 4, p.y + 4), ImVec2(p.x + 4, p.y - 4), IM_COL32(160, 160, 160, 255), 1.5f);
        if (std::abs(mouse.x - p.x) < 6 && std::abs(mouse.y - p.y) < 6)
            ImGui::SetTooltip("rejected: %s\n%s", toString(rejected.reason), rejected.detail.c_str());
    }
    for (std::size_t i = 0; i < lights.lights.size(); ++i) {
        const Light& light = lights.lights[i];
        const ImVec2 p = onPanorama(light, origin, size);
        const float radius = std::max(4.0f, static_cast<float>(light.angular_radius_deg / 360.0) * size.x);
        draw->AddCircle(p, radius, IM_COL32(255, 220, 40, 255), 24, 2.0f);
        const std::string id = std::to_string(light.id > 0 ? light.id : static_cast<int>(i + 1));
        draw->AddText(ImVec2(p.x + radius + 2, p.y - 7), IM_COL32(255, 220, 40, 255), id.c_str());
    }
    ImGui::Text("%zu lights, %zu rejected; detection %.1f ms", lights.lights.size(), lights.rejected.size(), lights.time_ms);
    if (ImGui::BeginTable("lights", 6, ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingFixedFit | ImGuiTableFlags_ScrollY,
                          ImVec2(0, 90))) {
        for (const char* column : {"id", "az / el", "colour", "irradiance", "soft", "DoLP"})
            ImGui::TableSetupColumn(column);
        ImGui::TableHeadersRow();
        for (std::size_t i = 0; i < lights.lights.size(); ++i) {
            const Light& light = lights.lights[i];
            ImGui::TableNextRow();
            ImGui::TableSetColumnIndex(0);
            ImGui::Text("%d", light.id > 0 ? light.id : static_cast<int>(i + 1));
            ImGui::TableSetColumnIndex(1);
            ImGui::Text("%.0f / %.0f", light.azimuth_deg, light.elevation_deg);
            ImGui::TableSetColumnIndex(2);
            ImGui::ColorButton("##c", ImVec4(static_cast<float>(light.color.x), static_cast<float>(light.color.y),
                                             static_cast<float>(light.color.z), 1.0f));
            ImGui::TableSetColumnIndex(3);
            ImGui::Text("%.3g", light.irradiance);
            ImGui::TableSetColumnIndex(4);
            ImGui::Text("%.2f", light.shadow_softness);
            ImGui::TableSetColumnIndex(5);
            if (light.polarization.measured)
                ImGui::Text("%.2f", light.polarization.dolp);
            else
                ImGui::TextDisabled("-");
        }
        ImGui::EndTable();
    }
    // The detection's working width lives in the document (settings.estimate): one undo step.
    int detection_width = state.session.document().settings().estimate.detection_width;
    ImGui::SetNextItemWidth(120);
    ImGui::InputInt("detection width (0: default)", &detection_width, 64, 256);
    if (ImGui::IsItemDeactivatedAfterEdit()) {
        SceneSettings settings = state.session.document().settings();
        settings.estimate.detection_width = std::max(0, detection_width);
        try {
            state.session.commands().execute(std::make_unique<SetSettings>(settings));
        } catch (const Error& e) {
            state.error(e.what());
        }
    }
    ImGui::End();
}

} // namespace lumis::editor
