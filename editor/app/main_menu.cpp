// The main menu: File (New / Open / Save / Save As / Quit), Edit (Undo / Redo, named after the
// command), View (the panels, help).
#include "panels.hpp"

#include <editor/core/shortcuts.hpp>

#include <imgui.h>

#include <filesystem>

namespace lumis::editor {
namespace {

std::string chordText(Action action)
{
    const std::vector<Chord> chords = chordsFor(action);
    return chords.empty() ? std::string() : formatChord(chords.front());
}

std::string sceneFolder(const EditorState& state)
{
    const std::string& path = state.session.path();
    return path.empty() ? std::string(".") : std::filesystem::path(path).parent_path().string();
}

} // namespace

void drawMainMenu(EditorState& state)
{
    if (!ImGui::BeginMainMenuBar())
        return;
    if (ImGui::BeginMenu("File")) {
        if (ImGui::MenuItem("New", chordText(Action::New).c_str()))
            newScene(state);
        if (ImGui::MenuItem("Open...", chordText(Action::Open).c_str()))
            state.file_dialog.open(FilePurpose::Open, "Open scene", {".json"}, sceneFolder(state));
        if (ImGui::MenuItem("Save", chordText(Action::Save).c_str()))
            saveScene(state);
        if (ImGui::MenuItem("Save As...", chordText(Action::SaveAs).c_str()))
            state.file_dialog.open(FilePurpose::SaveAs, "Save scene as", {".json"}, sceneFolder(state),
                                   std::filesystem::path(state.session.path()).filename().string());
        ImGui::Separator();
        if (ImGui::MenuItem("Quit"))
            requestQuit(state);
        ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("Edit")) {
        CommandStack& commands = state.session.commands();
        const std::string undo_text = "Undo " + commands.undoLabel(), redo_text = "Redo " + commands.redoLabel();
        if (ImGui::MenuItem(undo_text.c_str(), chordText(Action::Undo).c_str(), false, commands.canUndo()))
            undo(state);
        if (ImGui::MenuItem(redo_text.c_str(), chordText(Action::Redo).c_str(), false, commands.canRedo()))
            redo(state);
        ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("View")) {
        ImGui::MenuItem("Scripts", nullptr, &state.show_scripts);
        ImGui::MenuItem("Lights", nullptr, &state.show_lights);
        ImGui::MenuItem("Timing", nullptr, &state.show_timing);
        ImGui::MenuItem("Shortcuts", chordText(Action::Help).c_str(), &state.show_help);
        drawOverlayMenuItems(state, state.free_camera || !state.viewport || !state.viewport->hasArCamera()); // OVERLAY
        ImGui::EndMenu();
    }
    ImGui::Separator();
    // The default font has no "•": the modified marker shows as "*".
    std::string title = state.session.title();
    if (const std::size_t dot = title.find("\u2022"); dot != std::string::npos) {
        title.resize(dot); // the marker ends the title
        title.push_back('*');
    }
    ImGui::TextUnformatted(title.c_str());
    if (!state.status.empty()) {
        ImGui::Separator();
        ImGui::TextUnformatted(state.status.c_str());
    }
    ImGui::EndMainMenuBar();
}

void drawHelpWindow(EditorState& state)
{
    if (!state.show_help)
        return;
    ImGui::SetNextWindowSize(ImVec2(660, 400), ImGuiCond_FirstUseEver);
    if (ImGui::Begin("Shortcuts", &state.show_help)) {
        if (ImGui::BeginTable("shortcuts", 2, ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingFixedFit)) {
            for (const Shortcut& shortcut : shortcuts()) {
                ImGui::TableNextRow();
                ImGui::TableSetColumnIndex(0);
                ImGui::TextUnformatted(formatChord(shortcut.chord).c_str());
                ImGui::TableSetColumnIndex(1);
                ImGui::TextUnformatted(shortcut.help.c_str());
            }
            ImGui::EndTable();
        }
        ImGui::TextWrapped("Viewport: left click selects (Ctrl adds), drag a gizmo handle to move / turn / scale; "
                           "free camera: right drag orbits, middle drag pans, the wheel zooms.");
    }
    ImGui::End();
}

} // namespace lumis::editor
