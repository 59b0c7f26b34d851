// The scripts panel: play / pause / step the behaviours (BehaviourHost), their frame stats, and
// the log — the editor's messages and the behaviours' (errors as file:line with the traceback).
#include "panels.hpp"

#include <imgui.h>

namespace lumis::editor {

void drawScriptsPanel(EditorState& state, const Layout& layout)
{
    if (!state.show_scripts)
        return;
    const float width = layout.viewport_x + layout.viewport_w;
    ImGui::SetNextWindowPos(ImVec2(0, layout.bottom_y));
    ImGui::SetNextWindowSize(ImVec2(width * 0.52f, layout.bottom_h));
    ImGui::Begin("Scripts and log", &state.show_scripts, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
    if (ImGui::Button(state.playing ? "Pause" : "Play"))
        state.playing = !state.playing;
    ImGui::SameLine();
    if (ImGui::Button("Step"))
        state.step_requested = true;
    ImGui::SameLine();
    if (state.behaviours) {
        const BehaviourFrameStats& stats = state.behaviours->lastStats();
        ImGui::Text("frame %lld  t %.2f s  %d behaviours (%d paused)  %.2f ms", stats.frame, state.behaviours->time(),
                    stats.instances, stats.paused, stats.total_ms);
    }
    ImGui::SameLine();
    if (ImGui::SmallButton("Clear")) {
        state.log.clear();
        if (state.behaviours)
            state.behaviours->clearLog();
    }
    ImGui::Separator();
    ImGui::BeginChild("log");
    for (const LogLine& line : state.log) {
        const ImVec4 colour = line.level == LogLine::Level::Error     ? ImVec4(1.0f, 0.45f, 0.35f, 1.0f)
                              : line.level == LogLine::Level::Warning ? ImVec4(1.0f, 0.85f, 0.4f, 1.0f)
                                                                      : ImVec4(0.85f, 0.85f, 0.85f, 1.0f);
        ImGui::TextColored(colour, "%s", line.text.c_str());
    }
    if (ImGui::GetScrollY() >= ImGui::GetScrollMaxY())
        ImGui::SetScrollHereY(1.0f);
    ImGui::EndChild();
    ImGui::End();
}

} // namespace lumis::editor
