#pragma once
// The real scene drawn over the viewport's picture: the detected planes (outline and a light
// fill, by role) and the real-scene mesh as a wireframe, with ImGui's draw list, projected with
// the camera the picture was rendered with (editor/core/overlay_projection.hpp), so showing,
// hiding or moving them costs no render. Each is toggled per camera mode in the View menu: on
// in the free camera, off over the AR camera's frame.
#include <editor/core/real_geometry.hpp>
#include <editor/core/view_camera.hpp>

#include <imgui.h>

#include <string>

namespace lumis::editor {

struct EditorState;

struct SceneOverlays {
    bool planes_free = true, mesh_free = true; // in the free camera
    bool planes_ar = false, mesh_ar = false;   // over the AR camera's frame
    RealGeometryCache geometry;                // read when first shown or dropped on
    int logged_loads = 0;                      // loads of `geometry` already told in the log

    bool& planes(bool free_camera) { return free_camera ? planes_free : planes_ar; }
    bool& mesh(bool free_camera) { return free_camera ? mesh_free : mesh_ar; }
};

// The real geometry of the session's document (read again when its settings name another
// mesh); a read error goes to the log once.
const RealGeometry& realGeometry(EditorState& state);

// Draws the shown overlays over the picture at `origin` (screen), `scale` screen pixels per
// render pixel, `size` the picture on screen.
void drawSceneOverlays(EditorState& state, const ViewCamera& camera, bool free_camera, ImVec2 origin, float scale,
                       ImVec2 size);

// The View menu's toggles for the current camera mode.
void drawOverlayMenuItems(EditorState& state, bool free_camera);

} // namespace lumis::editor
