// New / open / save / save as / quit with the unsaved-changes question, undo / redo, and the
// modal dialogs (the question, recovery, the file browser's answer).
#include "panels.hpp"
#include "view_lifetime.hpp"

#include <editor/core/scene_tree_ops.hpp>
#include <lumis/core/error.hpp>

#include <GLFW/glfw3.h>
#include <imgui.h>

#include <filesystem>

namespace lumis::editor {

void EditorState::info(const std::string& text)
{
    log.push_back({LogLine::Level::Info, text});
    status = text;
}

void EditorState::error(const std::string& text)
{
    log.push_back({LogLine::Level::Error, text});
    status = "error: " + text;
}

void EditorState::whenSaved(const std::string& what, std::function<void()> action)
{
    if (session.needsSaveConfirmation())
        confirm_unsaved = PendingAction{what, std::move(action)};
    else
        action();
}

void newScene(EditorState& state)
{
    state.whenSaved("start a new scene", [&state] {
        state.session.closeCleanly();
        detachViews(state); // the session replaces the document they follow
        state.session.newScene();
        state.info("new scene");
    });
}

void openScene(EditorState& state, const std::string& path)
{
    state.whenSaved("open " + path, [&state, path] {
        try {
            const std::optional<RecoveryCandidate> candidate = state.session.recoveryCandidate(path);
            detachViews(state);
            state.session.closeCleanly();
            state.session.open(path);
            state.info("opened " + path);
            state.recovery = candidate;
        } catch (const Error& e) {
            state.error(e.what());
        }
    });
}

void saveScene(EditorState& state)
{
    if (state.session.path().empty()) {
        state.file_dialog.open(FilePurpose::SaveAs, "Save scene as", {".json"}, ".", "scene.json");
        return;
    }
    try {
        state.session.save();
        state.info("saved " + state.session.path());
    } catch (const Error& e) {
        state.error(e.what());
    }
}

void saveSceneAs(EditorState& state, const std::string& path)
{
    try {
        detachViews(state); // save as into another folder reopens the scene from the new file
        state.session.saveAs(path);
        state.info("saved " + path);
    } catch (const Error& e) {
        state.error(e.what());
    }
}

void requestQuit(EditorState& state)
{
    state.whenSaved("quit", [&state] {
        state.session.closeCleanly();
        state.quit = true;
    });
}

void undo(EditorState& state)
{
    CommandStack& commands = state.session.commands();
    if (!commands.canUndo())
        return;
    const std::string label = commands.undoLabel();
    try {
        commands.undo();
        state.info("undo: " + label);
    } catch (const Error& e) {
        state.error(e.what());
    }
}

void redo(EditorState& state)
{
    CommandStack& commands = state.session.commands();
    if (!commands.canRedo())
        return;
    const std::string label = commands.redoLabel();
    try {
        commands.redo();
        state.info("redo: " + label);
    } catch (const Error& e) {
        state.error(e.what());
    }
}

namespace {

void drawUnsavedQuestion(EditorState& state)
{
    if (!state.confirm_unsaved)
        return;
    const char* id = "Unsaved changes";
    if (!ImGui::IsPopupOpen(id))
        ImGui::OpenPopup(id);
    if (!ImGui::BeginPopupModal(id, nullptr, ImGuiWindowFlags_AlwaysAutoResize))
        return;
    ImGui::Text("%s has unsaved changes.", state.session.title().c_str());
    ImGui::Text("Save them before you %s?", state.confirm_unsaved->what.c_str());
    std::function<void()> proceed;
    if (ImGui::Button("Save")) {
        saveScene(state);
        if (!state.session.modified())
            proceed = state.confirm_unsaved->proceed;
        state.confirm_unsaved.reset();
        ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Discard")) {
        proceed = state.confirm_unsaved->proceed;
        state.confirm_unsaved.reset();
        ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) {
        state.confirm_unsaved.reset();
        ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
    if (proceed)
        proceed();
}

void drawRecoveryQuestion(EditorState& state)
{
    if (!state.recovery)
        return;
    const char* id = "Recover autosave";
    if (!ImGui::IsPopupOpen(id))
        ImGui::OpenPopup(id);
    if (!ImGui::BeginPopupModal(id, nullptr, ImGuiWindowFlags_AlwaysAutoResize))
        return;
    const RecoveryCandidate& candidate = *state.recovery;
    ImGui::Text("The editor did not close cleanly: an autosave newer than the scene exists.");
    ImGui::Text("scene: %s", candidate.scene_path.empty() ? "(never saved)" : candidate.scene_path.c_str());
    ImGui::Text("autosave: %s", candidate.autosave_path.c_str());
    if (ImGui::Button("Recover")) {
        try {
            detachViews(state);
            state.session.recover(candidate);
            state.info("recovered " + candidate.autosave_path);
        } catch (const Error& e) {
            state.error(e.what());
        }
        state.recovery.reset();
        ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Discard the autosave")) {
        EditorSession::discardRecovery(candidate);
        state.recovery.reset();
        ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
}

void fileChosen(EditorState& state, FilePurpose purpose, const std::string& path)
{
    try {
        switch (purpose) {
        case FilePurpose::Open:
            openScene(state, path);
            break;
        case FilePurpose::SaveAs:
            saveSceneAs(state, path);
            break;
        case FilePurpose::AddModel: {
            const NodeId id = addModelNode(state.session.commands(), state.session.document(), path);
            state.selection->select(id);
            state.info("added " + path);
            break;
        }
        case FilePurpose::LoadPreset: {
            const NodeId node = state.selected();
            if (node == kNoNode)
                throw Error("select a node to load a preset onto");
            const SceneDocument& document = state.session.document();
            applyMaterial(state.session.commands(), node, loadMaterialPreset(path, document.materials(), documentFolder(document)));
            state.info("preset " + path + " applied");
            break;
        }
        case FilePurpose::SavePreset: {
            const Node* node = state.session.document().node(state.selected());
            if (node == nullptr || !node->material)
                throw Error("select a node with a material to save its preset");
            saveMaterialPreset(*node->material, path, documentFolder(state.session.document()));
            state.info("preset saved to " + path);
            break;
        }
        }
    } catch (const Error& e) {
        state.error(e.what());
    }
}

} // namespace

void drawDialogs(EditorState& state)
{
    drawRecoveryQuestion(state);
    drawUnsavedQuestion(state);
    const FilePurpose purpose = state.file_dialog.purpose();
    if (const std::optional<std::string> path = state.file_dialog.draw())
        fileChosen(state, purpose, *path);
}

} // namespace lumis::editor
