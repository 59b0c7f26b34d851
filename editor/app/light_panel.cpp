// The light panel: the 360° source with the detected lights (id, circle of their angular size;
// pinned ones in cyan with a square), the rejected candidates (with their reasons; suppressed
// ones in red) drawn on it — a click on a light selects its row —, the detection parameters
// (threshold, minimum power, working width, each with "reset"), the per-light values with pin /
// unpin / suppress, the selected pinned light's values (its distance typed in metres), and the
// rejected candidates with promote.
// Every edit is a SetSettings command (editor/core/light_pin_edit.hpp); a slider drag is one
// undo step, and the viewport estimates again as the slider moves.
#include "panels.hpp"

#include <editor/core/light_pin_edit.hpp>

#include <lumis/core/error.hpp>
#include <lumis/core/sphere/equirect.hpp>

#include <glm/geometric.hpp>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>

namespace lumis::editor {
namespace {

constexpr ImU32 kLightColour = IM_COL32(255, 220, 40, 255);
constexpr ImU32 kPinnedColour = IM_COL32(60, 220, 255, 255);
constexpr ImU32 kRejectedColour = IM_COL32(160, 160, 160, 255);
constexpr ImU32 kSuppressedColour = IM_COL32(255, 90, 70, 255);

// The panel's own state across frames (one editor window per process): the selected light, by
// direction, so it stays selected when the estimate is redone (a light keeps its place unless
// its pin moves it; the pin editor then moves the selection along).
struct PanelState {
    std::optional<glm::dvec3> selected;
    // A pinned light is selected by its pin: it stays selected while its pin moves it, before
    // the estimate has caught up.
    std::optional<std::size_t> selected_pin;
    bool scroll_to_selected = false;
    // A gesture this panel opened, and the document generation it was opened in: closed on the
    // widget's release, or when no widget is held any more (a colour picker's popup may end a
    // drag without a release on the widget itself).
    bool gesture_open = false;
    std::uint64_t gesture_generation = 0;
};
PanelState& panelState()
{
    static PanelState state;
    return state;
}

// The equirectangular convention (design.md): u = az / 2π + 0.5, v = 0.5 − el / π.
ImVec2 onPanorama(const Light& light, ImVec2 origin, ImVec2 size)
{
    const double u = light.azimuth_deg / 360.0 + 0.5, v = 0.5 - light.elevation_deg / 180.0;
    return ImVec2(origin.x + static_cast<float>(u) * size.x, origin.y + static_cast<float>(v) * size.y);
}

int shownId(const Light& light, std::size_t row) { return light.id > 0 ? light.id : static_cast<int>(row + 1); }

bool isSelected(const Light& light, const std::vector<LightPin>& pins)
{
    const PanelState& panel = panelState();
    if (panel.selected_pin)
        return pinHolding(pins, light) == panel.selected_pin;
    return panel.selected && glm::dot(*panel.selected, light.direction) > std::cos(equirect::radians(0.5));
}

void select(const Light& light, const std::vector<LightPin>& pins)
{
    panelState().selected = light.direction;
    panelState().selected_pin = pinHolding(pins, light);
}

// Runs an edit; a refused one (a value out of range) goes to the log, the document unchanged.
template <class Edit>
void attempt(EditorState& state, Edit edit)
{
    try {
        edit();
    } catch (const Error& e) {
        state.error(e.what());
    }
}

// A widget that edits while it is held: its activation opens a gesture, its release closes it.
template <class Apply>
void edited(EditorState& state, LightPinEdit& edit, bool changed, Apply apply)
{
    PanelState& panel = panelState();
    if (ImGui::IsItemActivated() && !panel.gesture_open) {
        edit.beginEdit();
        panel.gesture_open = true;
        panel.gesture_generation = state.session.generation();
    }
    if (changed)
        attempt(state, apply);
    if (ImGui::IsItemDeactivated() && panel.gesture_open) {
        edit.endEdit();
        panel.gesture_open = false;
    }
}

void closeLostGesture(EditorState& state, LightPinEdit& edit)
{
    PanelState& panel = panelState();
    if (!panel.gesture_open)
        return;
    if (panel.gesture_generation != state.session.generation()) {
        panel.gesture_open = false; // its stack went with the old document
        return;
    }
    if (!ImGui::IsAnyItemActive()) {
        edit.endEdit();
        panel.gesture_open = false;
    }
}

void drawOnPanorama(const LightEstimate& lights, const std::vector<LightPin>& pins, ImVec2 origin, ImVec2 size)
{
    ImDrawList* draw = ImGui::GetWindowDrawList();
    const ImVec2 mouse = ImGui::GetIO().MousePos;
    for (const RejectedLight& rejected : lights.rejected) {
        const ImVec2 p = onPanorama(rejected.light, origin, size);
        const ImU32 colour = rejected.reason == RejectionReason::Suppressed ? kSuppressedColour : kRejectedColour;
        draw->AddLine(ImVec2(p.x - 4, p.y - 4), ImVec2(p.x + 4, p.y + 4), colour, 1.5f);
        draw->AddLine(ImVec2(p.x - 4, p.y + 4), ImVec2(p.x + 4, p.y - 4), colour, 1.5f);
        if (std::abs(mouse.x - p.x) < 6 && std::abs(mouse.y - p.y) < 6)
            ImGui::SetTooltip("rejected: %s\n%s", toString(rejected.reason), rejected.detail.c_str());
    }
    for (std::size_t i = 0; i < lights.lights.size(); ++i) {
        const Light& light = lights.lights[i];
        const ImVec2 p = onPanorama(light, origin, size);
        const float radius = std::max(4.0f, static_cast<float>(light.angular_radius_deg / 360.0) * size.x);
        const bool pinned = pinHolding(pins, light).has_value();
        const ImU32 colour = pinned ? kPinnedColour : kLightColour;
        draw->AddCircle(p, radius, colour, 24, isSelected(light, pins) ? 3.5f : 2.0f);
        if (pinned)
            draw->AddRect(ImVec2(p.x - 3, p.y - 3), ImVec2(p.x + 3, p.y + 3), colour, 0.0f, 0, 1.5f);
        const std::string id = std::to_string(shownId(light, i)) + (pinned ? " pinned" : "");
        draw->AddText(ImVec2(p.x + radius + 2, p.y - 7), colour, id.c_str());
    }
}

// A slider with a "reset" beside it (disabled while the document leaves the value unset).
bool resetButton(const char* id, bool is_set)
{
    ImGui::SameLine();
    ImGui::BeginDisabled(!is_set);
    const bool clicked = ImGui::SmallButton(id);
    ImGui::EndDisabled();
    return clicked;
}

void drawDetectionParameters(EditorState& state, LightPinEdit& edit)
{
    const EstimateSettings& settings = state.session.document().settings().estimate;
    ImGui::PushItemWidth(ImGui::GetContentRegionAvail().x * 0.4f);

    float ratio = static_cast<float>(effectiveDetectionRatio(settings));
    const bool ratio_changed = ImGui::SliderFloat("threshold", &ratio, static_cast<float>(kDetectionRatioSliderMin),
                                                  static_cast<float>(kDetectionRatioSliderMax), "%.1f x background",
                                                  ImGuiSliderFlags_Logarithmic);
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("a candidate pixel exceeds this many times the background luminance");
    edited(state, edit, ratio_changed, [&] { edit.setDetectionRatio(ratio); });
    if (resetButton("reset##ratio", settings.detection_ratio.has_value()))
        attempt(state, [&] { edit.setDetectionRatio(std::nullopt); });

    float power = static_cast<float>(effectiveMinPowerFraction(settings) * 100.0);
    const bool power_changed =
        ImGui::SliderFloat("min power", &power, 0.0f, static_cast<float>(kMinPowerFractionSliderMax * 100.0), "%.2f %% of the map");
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("lights delivering less of the map's irradiance are rejected as weak");
    edited(state, edit, power_changed, [&] { edit.setMinPowerFraction(power / 100.0); });
    if (resetButton("reset##power", settings.min_power_fraction.has_value()))
        attempt(state, [&] { edit.setMinPowerFraction(std::nullopt); });

    const bool full = effectiveDetectionWidth(settings) >= kFullResolutionDetectionWidth;
    int width = full ? kDetectionWidthSliderMax : effectiveDetectionWidth(settings);
    ImGui::BeginDisabled(full);
    const bool width_changed = ImGui::SliderInt("width", &width, kDetectionWidthSliderMin, kDetectionWidthSliderMax,
                                                full ? "full resolution" : "%d px", ImGuiSliderFlags_Logarithmic);
    edited(state, edit, width_changed, [&] { edit.setDetectionWidth(width); });
    ImGui::EndDisabled();
    ImGui::SameLine();
    bool full_resolution = full;
    if (ImGui::Checkbox("full", &full_resolution))
        attempt(state, [&] { edit.setDetectionWidth(full_resolution ? kFullResolutionDetectionWidth : 0); });
    if (resetButton("reset##width", settings.detection_width != 0))
        attempt(state, [&] { edit.setDetectionWidth(0); });
    ImGui::PopItemWidth();
}

// A pinned light's values: direction, colour, irradiance and size, edited live, and its distance.
void drawPinEditor(EditorState& state, LightPinEdit& edit, std::size_t index, LightPin pin)
{
    ImGui::PushItemWidth(ImGui::GetContentRegionAvail().x * 0.45f);
    const auto apply = [&] { edit.setPinValues(index, pin); };
    float direction[2] = {static_cast<float>(pin.azimuth_deg), static_cast<float>(pin.elevation_deg)};
    const bool moved = ImGui::DragFloat2("az / el (deg)", direction, 0.25f, -180.0f, 180.0f, "%.1f", ImGuiSliderFlags_AlwaysClamp);
    pin.azimuth_deg = direction[0];
    pin.elevation_deg = std::clamp(static_cast<double>(direction[1]), -90.0, 90.0);
    edited(state, edit, moved, apply);
    float colour[3] = {static_cast<float>(pin.colour.r), static_cast<float>(pin.colour.g), static_cast<float>(pin.colour.b)};
    const bool recoloured = ImGui::ColorEdit3("colour (linear)", colour, ImGuiColorEditFlags_Float);
    pin.colour = glm::dvec3(colour[0], colour[1], colour[2]);
    edited(state, edit, recoloured, apply);
    float irradiance = static_cast<float>(pin.irradiance);
    const bool brighter = ImGui::DragFloat("irradiance", &irradiance, std::max(irradiance, 1e-3f) * 0.01f, 0.0f, 1e6f, "%.4g",
                                           ImGuiSliderFlags_AlwaysClamp);
    pin.irradiance = irradiance;
    edited(state, edit, brighter, apply);
    float radius = static_cast<float>(pin.angular_radius_deg);
    const bool resized = ImGui::SliderFloat("radius (deg)", &radius, 0.05f, 45.0f, "%.2f", ImGuiSliderFlags_Logarithmic);
    pin.angular_radius_deg = radius;
    edited(state, edit, resized, apply);
    // Typed, not dragged: one undo step when the field is left; 0 = a direction only.
    double distance = pin.distance_m.value_or(0.0);
    ImGui::InputDouble("distance (m)", &distance, 0.0, 0.0, "%.3f");
    if (ImGui::IsItemDeactivatedAfterEdit())
        attempt(state, [&] { edit.setPinDistance(index, distance); });
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("metres from the 360° camera (settings.panorama_position) to the lamp; 0 = a direction only");
    ImGui::PopItemWidth();
}

void drawLightRows(const LightEstimate& lights, const std::vector<LightPin>& pins)
{
    if (!ImGui::BeginTable("lights", 7, ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingFixedFit | ImGuiTableFlags_ScrollY | ImGuiTableFlags_ScrollX,
                           ImVec2(0, 74)))
        return;
    ImGui::TableSetupScrollFreeze(1, 1);
    for (const char* column : {"id", "az / el", "colour", "irradiance", "soft", "DoLP", "distance"})
        ImGui::TableSetupColumn(column);
    ImGui::TableHeadersRow();
    for (std::size_t i = 0; i < lights.lights.size(); ++i) {
        const Light& light = lights.lights[i];
        ImGui::PushID(static_cast<int>(i));
        ImGui::TableNextRow();
        ImGui::TableSetColumnIndex(0);
        const std::string label = std::to_string(shownId(light, i)) + (pinHolding(pins, light) ? " P" : "");
        if (ImGui::Selectable(label.c_str(), isSelected(light, pins), ImGuiSelectableFlags_SpanAllColumns))
            select(light, pins);
        if (isSelected(light, pins) && panelState().scroll_to_selected) {
            ImGui::SetScrollHereY();
            panelState().scroll_to_selected = false;
        }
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
        ImGui::TableSetColumnIndex(6); // where the light is: pinned, or on a ceiling or the mesh
        if (light.placement != LightPlacement::None)
            ImGui::Text("%.2f m (%s)", light.distance_m, toString(light.placement));
        else
            ImGui::TextDisabled("-");
        ImGui::PopID();
    }
    ImGui::EndTable();
}

// The selected light: pin / suppress it, or (pinned) unpin it and edit its values.
void drawSelectedLight(EditorState& state, LightPinEdit& edit, const LightEstimate& lights, const std::vector<LightPin>& pins)
{
    PanelState& panel = panelState();
    if (panel.selected_pin && (*panel.selected_pin >= pins.size() || pins[*panel.selected_pin].suppress))
        panel.selected_pin.reset(); // undone, or removed
    if (panel.selected_pin) {
        const std::size_t pin = *panel.selected_pin;
        ImGui::Text("pin %zu:", pin + 1);
        ImGui::SameLine();
        if (ImGui::SmallButton("unpin")) {
            attempt(state, [&] { edit.unpin(pin); });
            panel.selected_pin.reset();
            return;
        }
        if (ImGui::IsItemHovered())
            ImGui::SetTooltip("the detector decides again");
        drawPinEditor(state, edit, pin, pins[pin]);
        return;
    }
    const Light* selected = nullptr;
    std::size_t row = 0;
    for (std::size_t i = 0; i < lights.lights.size() && !selected; ++i)
        if (isSelected(lights.lights[i], pins)) {
            selected = &lights.lights[i];
            row = i;
        }
    if (!selected) {
        ImGui::TextDisabled("select a light (its row, or on the view)");
        return;
    }
    const Light light = *selected;
    ImGui::Text("light %d:", shownId(light, row));
    ImGui::SameLine();
    if (ImGui::SmallButton("pin"))
        attempt(state, [&] { panel.selected_pin = edit.pin(light); });
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("hold this light with its current values (then edit them)");
    ImGui::SameLine();
    if (ImGui::SmallButton("suppress"))
        attempt(state, [&] { edit.suppress(light); });
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("not a light (a reflection, a hot spot): the scene is not lit by it");
}

void drawRejectedRows(EditorState& state, LightPinEdit& edit, const LightEstimate& lights, const std::vector<LightPin>& pins)
{
    if (lights.rejected.empty())
        ImGui::TextDisabled("no rejected candidates");
    for (std::size_t i = 0; i < lights.rejected.size(); ++i) {
        const RejectedLight& rejected = lights.rejected[i];
        ImGui::PushID(static_cast<int>(i));
        const std::optional<std::size_t> suppressing = pinSuppressing(pins, rejected);
        if (suppressing) {
            if (ImGui::SmallButton("unsuppress"))
                attempt(state, [&] { edit.unpin(*suppressing); });
        } else if (ImGui::SmallButton("promote")) {
            attempt(state, [&] { panelState().selected_pin = edit.promote(rejected); });
        }
        ImGui::SameLine();
        ImGui::Text("%s at %.0f / %.0f, %.3g", toString(rejected.reason), rejected.light.azimuth_deg, rejected.light.elevation_deg,
                    rejected.light.irradiance);
        if (ImGui::IsItemHovered())
            ImGui::SetTooltip("%s", rejected.detail.c_str());
        ImGui::PopID();
    }
}

} // namespace

void drawLightPanel(EditorState& state, const Layout& layout)
{
    if (!state.show_lights || !state.viewport)
        return;
    const float width = layout.viewport_x + layout.viewport_w;
    const float x = width * 0.52f, w = width * 0.30f;
    ImGui::SetNextWindowPos(ImVec2(x, layout.bottom_y));
    ImGui::SetNextWindowSize(ImVec2(w, layout.bottom_h));
    ImGui::Begin("Lights", &state.show_lights, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
    const auto& estimate = state.viewport->estimate();
    if (!estimate.error().empty())
        ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.35f, 1.0f), "%s", estimate.error().c_str());
    if (!estimate.hasPanorama()) {
        ImGui::TextDisabled("The scene names no 360° source (settings.panorama).");
        ImGui::End();
        return;
    }
    if (state.panorama_texture.empty() && !estimate.panoramaPreview().empty())
        state.panorama_texture.upload(estimate.panoramaPreview());
    // The view at 2:1, small enough to leave the tabs below room; the counts beside it.
    const ImVec2 avail = ImGui::GetContentRegionAvail();
    const float image_w = std::min(avail.x * 0.72f, 2.0f * std::max(48.0f, avail.y * 0.42f));
    const ImVec2 size(image_w, image_w / 2.0f);
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    ImGui::Image(state.panorama_texture.imguiId(), size);
    const LightEstimate& lights = estimate.estimate();
    const std::vector<LightPin>& pins = state.session.document().settings().estimate.light_pins;
    if (ImGui::IsItemClicked()) {
        const ImVec2 mouse = ImGui::GetIO().MousePos;
        if (const std::optional<std::size_t> hit =
                lightAtViewPoint(lights, mouse.x - origin.x, mouse.y - origin.y, size.x, size.y, 6.0)) {
            select(lights.lights[*hit], pins);
            panelState().scroll_to_selected = true;
        }
    }
    drawOnPanorama(lights, pins, origin, size);
    ImGui::SameLine();
    ImGui::BeginGroup();
    ImGui::Text("%zu lights", lights.lights.size());
    ImGui::Text("%zu rejected", lights.rejected.size());
    ImGui::Text("%zu pins", pins.size());
    ImGui::Text("%.0f ms", state.viewport->lastEstimateMs());
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("the last estimate (detection %.1f ms)", lights.time_ms);
    ImGui::EndGroup();

    // A LightPinEdit holds no state: one per frame over the session's current document.
    LightPinEdit edit(state.session.commands(), state.session.document());
    if (ImGui::BeginTabBar("light tabs")) {
        if (ImGui::BeginTabItem("lights")) {
            drawLightRows(lights, pins);
            drawSelectedLight(state, edit, lights, pins);
            ImGui::EndTabItem();
        }
        if (ImGui::BeginTabItem("detection")) {
            drawDetectionParameters(state, edit);
            ImGui::EndTabItem();
        }
        const std::string rejected_tab = "rejected (" + std::to_string(lights.rejected.size()) + ")###rejected";
        if (ImGui::BeginTabItem(rejected_tab.c_str())) {
            drawRejectedRows(state, edit, lights, pins);
            ImGui::EndTabItem();
        }
        ImGui::EndTabBar();
    }
    closeLostGesture(state, edit);
    ImGui::End();
}

} // namespace lumis::editor
