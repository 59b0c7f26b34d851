// The timing panel: FPS and the last frame's parts (ImGui, viewport, preview, behaviours), the
// viewport's renders (count, last picture, its last pass's draw and readback), and the source
// estimate's pipeline stages (this frame's time, runs, skips, mean).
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
        ImGui::Text("%d renders, last %.0f ms", state.viewport->renders(), state.viewport->lastRenderMs());
        const RenderTiming& pass = state.viewport->scene().lastRenderTiming();
        ImGui::Text("pass: draw %.0f, read %.1f", pass.draw_ms, pass.readback_ms);
        const FrameOutputs* outputs = state.viewport->estimate().outputs();
        const FramePipeline* pipeline = state.viewport->estimate().pipeline();
        if (outputs && pipeline) {
            ImGui::Text("estimate %.1f ms", state.viewport->lastEstimateMs());
            // Per stage: this frame's time (- when it did not run), its runs, the runs it skipped
            // (by its interval or an unchanged input) and its mean over all runs.
            // Scrolls sideways: the panel is narrow (layoutFor), the stage names are not.
            const ImGuiTableFlags flags = ImGuiTableFlags_SizingFixedFit | ImGuiTableFlags_RowBg | ImGuiTableFlags_ScrollX |
                                          ImGuiTableFlags_ScrollY;
            if (ImGui::BeginTable("stages", 5, flags, ImVec2(0.0f, ImGui::GetContentRegionAvail().y))) {
                ImGui::TableSetupScrollFreeze(0, 1);
                for (const char* column : {"stage", "ms", "runs", "skip", "mean"})
                    ImGui::TableSetupColumn(column);
                ImGui::TableHeadersRow();
                for (std::size_t i = 0; i < kStageCount; ++i) {
                    const Stage stage = static_cast<Stage>(i);
                    const StageStats stats = pipeline->stats(stage);
                    if (stats.runs == 0 && stats.skipped_interval == 0 && stats.skipped_unchanged == 0)
                        continue; // a stage this scene never asks for
                    ImGui::TableNextRow();
                    ImGui::TableSetColumnIndex(0);
                    ImGui::TextUnformatted(toString(stage));
                    ImGui::TableSetColumnIndex(1);
                    if (outputs->stage_ms[i] >= 0.0)
                        ImGui::Text("%.1f", outputs->stage_ms[i]);
                    else
                        ImGui::TextDisabled("-");
                    ImGui::TableSetColumnIndex(2);
                    ImGui::Text("%lld", stats.runs);
                    ImGui::TableSetColumnIndex(3);
                    ImGui::Text("%lld", stats.skipped_interval + stats.skipped_unchanged);
                    ImGui::TableSetColumnIndex(4);
                    ImGui::Text("%.1f", stats.mean_ms);
                }
                ImGui::EndTable();
            }
        }
    }
    ImGui::End();
}

} // namespace lumis::editor
