#pragma once
// The editor's windows, each drawn once per frame over the shared state (one file each).
#include "editor_state.hpp"

namespace lumis::editor {

// Fixed places in a window of `width` × `height` (ImGui 1.86 has no docking): the tree left, the
// viewport centre, the inspector right, the small panels below. The test scripts' coordinates
// rely on this layout.
struct Layout {
    float menu_height = 20.0f;
    float tree_x = 0, tree_w = 0, viewport_x = 0, viewport_w = 0, inspector_x = 0, inspector_w = 0;
    float top_h = 0, bottom_y = 0, bottom_h = 0;
};
Layout layoutFor(float width, float height);

void drawMainMenu(EditorState& state);
void drawViewport(EditorState& state, const Layout& layout);
void drawSceneTree(EditorState& state, const Layout& layout);
void drawInspector(EditorState& state, const Layout& layout);
void drawMaterialEditor(EditorState& state, NodeId node);
void drawScriptSection(EditorState& state, NodeId node);
void drawPreview(EditorState& state, const Layout& layout);
void drawScriptsPanel(EditorState& state, const Layout& layout);
void drawLightPanel(EditorState& state, const Layout& layout);
void drawTimingPanel(EditorState& state, const Layout& layout);
void drawHelpWindow(EditorState& state);
// The modal questions (unsaved changes, recovery) and the file dialog's answer.
void drawDialogs(EditorState& state);

// File actions the menu, the shortcuts and the dialogs share.
void newScene(EditorState& state);
void openScene(EditorState& state, const std::string& path);
void saveScene(EditorState& state); // save as when the scene has no file yet
void saveSceneAs(EditorState& state, const std::string& path);
void requestQuit(EditorState& state);
void undo(EditorState& state);
void redo(EditorState& state);
// OVERLAY: "drop on plane" for the selected node (the viewport's button; a shortcut can call it).
void dropSelectedOnPlane(EditorState& state);

} // namespace lumis::editor
