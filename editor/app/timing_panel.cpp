// The timing panel: FPS and the last frame's parts (ImGui, viewport, preview, behaviours), the
// renders' own times, and the source estimate's pipeline stages.
#include "panels.hpp"

#include <imgui.h>

namespace lumis::editor {

void drawTimingPanel(EditorState& state, const Layout& layout)
{
    if (!state.show_timing)
        return;
    const float width = layout.viewport_x + layout.viewport_w;
    const float x = width * 0.82f;
    ImGui::SetNextWindowPos(ImVec2(x, layout.bottom_y));
    ImGui::SetNextWindowSize(ImVec2(width - x, layout.bottom_h));
    ImGui::Begin("Timing", &state.show_timing, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
    const FrameTiming& t = state.timing;
    ImGui::Text("FPS %.1f", ImGui::GetIO().Framerate);
    ImGui::Text("frame     %6.2f ms", t.frame_ms);
    ImGui::Text("UI build  %6.2f ms", t.ui_ms);
    ImGui::Text("ImGui draw%6.2f ms", t.imgui_draw_ms);
    ImGui::Text("viewport  %6.2f ms", t.viewport_ms);
    ImGui::Text("preview   %6.2f ms", t.preview_ms);
    ImGui::Text("scripts   %6.2f ms", t.behaviours_ms);
    if (state.viewport) {
        ImGui::Separator();
        ImGui::Text("last viewport render %.1f ms", state.viewport->lastRenderMs());
        ImGui::Text("renders %d", state.viewport->renders());
        if (const FrameOutputs* outputs = state.viewport->estimate().outputs()) {
            ImGui::Text("estimate %.1f ms:", state.viewport->lastEstimateMs());
            for (std::size_t i = 0; i < kStageCount; ++i)
                if (outputs->stage_ms[i] >= 0.0)
                    ImGui::Text("  %s %.1f", toString(static_cast<Stage>(i)), outputs->stage_ms[i]);
        }
    }
    ImGui::End();
}

} // namespace lumis::editor
