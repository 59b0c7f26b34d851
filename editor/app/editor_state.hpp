#pragma once
// What the panels share: the session (document, commands, file), the selection, the renderers,
// the behaviours, the camera and gizmo settings, the log. Panels are functions over it
// (panels.hpp); EditorApp (editor_app.hpp) owns it and runs the frame.
#include "file_dialog.hpp"
#include "gl_texture.hpp"
#include "preview_renderer.hpp"
#include "scene_overlays.hpp" // OVERLAY
#include "viewport_renderer.hpp"

#include <editor/core/editor_session.hpp>
#include <editor/core/gizmo.hpp>
#include <editor/core/material_panel.hpp>
#include <editor/core/orbit_camera.hpp>
#include <editor/core/selection.hpp>
#include <lumis/lua/behaviour_host.hpp>

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

struct GLFWwindow;

namespace lumis::editor {

struct LogLine {
    enum class Level { Info, Warning, Error } level = Level::Info;
    std::string text;
};

// Milliseconds of the last frame, by part (the timing panel, --timing-out).
struct FrameTiming {
    double frame_ms = 0;     // the whole frame, input to present
    double ui_ms = 0;        // building the ImGui frame (panels), renders excluded
    double imgui_draw_ms = 0; // ImGui's draw data into the window, finished
    double viewport_ms = 0;  // the viewport's render this frame (0 when it did not render)
    double preview_ms = 0;   // the material preview's render this frame (0 when it did not render)
    double behaviours_ms = 0;
};

// A question the user must answer before an action goes on (unsaved changes, recovery).
struct PendingAction {
    std::string what;                // "quit", "open room.json", …
    std::function<void()> proceed;   // runs after a save or a discard
};

struct EditorState {
    explicit EditorState(SessionOptions options) : session(std::move(options)) {}

    EditorSession session;
    std::uint64_t generation = ~0ull; // of the document the members below follow
    GLFWwindow* window = nullptr;
    bool test_mode = false;

    std::unique_ptr<Selection> selection;
    std::unique_ptr<MaterialEdit> material_edit;
    std::unique_ptr<ViewportRenderer> viewport;
    std::unique_ptr<PreviewRenderer> preview;
    std::unique_ptr<BehaviourHost> behaviours;
    GlTexture viewport_texture, preview_texture, panorama_texture;
    MaterialClipboard clipboard;

    // Viewport
    bool free_camera = false;
    OrbitCamera orbit;
    GizmoMode gizmo_mode = GizmoMode::Translate;
    GizmoSpace gizmo_space = GizmoSpace::World;
    GizmoSnap snap;
    std::optional<GizmoDrag> drag;
    // OVERLAY: the real planes and mesh over the picture, and the geometry "drop on plane" uses
    SceneOverlays overlays;

    // Behaviours
    bool playing = false;
    bool step_requested = false;
    std::size_t behaviour_log_seen = 0;

    // Windows and dialogs
    bool show_help = false, show_timing = true, show_lights = true, show_scripts = true;
    FileDialog file_dialog;
    std::optional<PendingAction> confirm_unsaved; // asks save / discard / cancel
    std::optional<RecoveryCandidate> recovery;    // asks recover / discard
    bool quit = false;                            // the loop ends after this frame

    std::vector<LogLine> log;
    std::string status; // one line under the menu
    FrameTiming timing;

    void info(const std::string& text);
    void error(const std::string& text);
    NodeId selected() const { return selection ? selection->primary() : kNoNode; }
    // Runs `action` now, or after the user answered the unsaved-changes question.
    void whenSaved(const std::string& what, std::function<void()> action);
};

} // namespace lumis::editor
