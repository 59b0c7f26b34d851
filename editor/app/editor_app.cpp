#include "editor_app.hpp"

#include "editor_window.hpp"
#include "frame_stats.hpp"
#include "input_player.hpp"
#include "key_names.hpp"
#include "panels.hpp"
#include "view_lifetime.hpp"

#include <editor/core/picking.hpp>
#include <editor/core/scene_tree_ops.hpp>
#include <editor/core/shortcuts.hpp>
#include <lumis/core/error.hpp>

#include <GLFW/glfw3.h>
#include <imgui.h>

#include <chrono>
#include <cstdio>
#include <filesystem>

#ifndef LUMIS_EDITOR_MATERIALS_DIR
#error "LUMIS_EDITOR_MATERIALS_DIR must name the material library (editor/app/CMakeLists.txt)"
#endif

namespace lumis::editor {
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point start) { return std::chrono::duration<double, std::milli>(Clock::now() - start).count(); }

constexpr double kTestFrameSeconds = 1.0 / 30.0; // test mode's fixed time step

void perform(EditorState& state, Action action)
{
    CommandStack& commands = state.session.commands();
    const SceneDocument& document = state.session.document();
    try {
        switch (action) {
        case Action::Undo: undo(state); break;
        case Action::Redo: redo(state); break;
        case Action::Save: saveScene(state); break;
        case Action::SaveAs:
            state.file_dialog.open(FilePurpose::SaveAs, "Save scene as", {".json"}, ".",
                                   std::filesystem::path(state.session.path()).filename().string());
            break;
        case Action::Open: state.file_dialog.open(FilePurpose::Open, "Open scene", {".json"}, "."); break;
        case Action::New: newScene(state); break;
        case Action::Duplicate: {
            const std::vector<NodeId> copies = duplicateNodes(commands, document, state.selection->topLevel());
            state.selection->clear();
            for (NodeId id : copies)
                state.selection->add(id);
            break;
        }
        case Action::Delete: deleteNodes(commands, document, state.selection->topLevel()); break;
        case Action::Focus:
            if (state.selected() != kNoNode)
                if (auto bounds = subtreeWorldBounds(state.viewport->scene().view(), document, state.selected())) {
                    state.orbit.focus(*bounds);
                    state.free_camera = true;
                }
            break;
        case Action::TranslateMode: state.gizmo_mode = GizmoMode::Translate; break;
        case Action::RotateMode: state.gizmo_mode = GizmoMode::Rotate; break;
        case Action::ScaleMode: state.gizmo_mode = GizmoMode::Scale; break;
        case Action::ToggleSnap: state.snap.enabled = !state.snap.enabled; break;
        case Action::DropOnPlane: dropSelectedOnPlane(state); break;
        case Action::PlayPause: state.playing = !state.playing; break;
        case Action::Help: state.show_help = !state.show_help; break;
        }
    } catch (const Error& e) {
        state.error(e.what());
    }
}

void handleShortcuts(EditorState& state)
{
    const ImGuiIO& io = ImGui::GetIO();
    if (io.WantTextInput || ImGui::IsPopupOpen(nullptr, ImGuiPopupFlags_AnyPopupId))
        return;
    int count = 0;
    const int* keys = namedKeys(count);
    for (int i = 0; i < count; ++i) {
        if (!ImGui::IsKeyPressed(keys[i], false))
            continue;
        const Chord chord{*keyNameFor(keys[i]), io.KeyCtrl, io.KeyShift, io.KeyAlt};
        if (const std::optional<Action> action = actionFor(chord))
            perform(state, *action);
    }
}

void runBehaviours(EditorState& state, double dt, unsigned& estimate_version)
{
    state.timing.behaviours_ms = 0;
    if (!state.behaviours || (!state.playing && !state.step_requested))
        return;
    const SourceEstimate& estimate = state.viewport->estimate();
    if (estimate.version() != estimate_version) {
        state.behaviours->setEstimate(estimate.estimate());
        estimate_version = estimate.version();
    }
    state.behaviours->update(dt);
    state.timing.behaviours_ms = state.behaviours->lastStats().total_ms;
}

// What the editor last saw of the viewport's sources, to log each new problem once and to
// upload the 360° view again when it changed.
struct SourceWatch {
    const ViewportRenderer* viewport = nullptr;
    unsigned problems = 0, panorama = 0;
};

// The scene's recordings and cameras play with the behaviours (Play / Pause / Step, Space): one
// clock for everything that moves, so a stepped frame of a script sees the stepped frame of
// the room.
void playSources(EditorState& state, double dt)
{
    if (state.viewport)
        state.viewport->advanceSources(state.playing, state.step_requested, dt);
}

// Before the panels: a new 360° preview replaces the light panel's texture (the panel uploads
// it when the texture is empty), a new problem of the sources goes to the log.
void watchSources(EditorState& state, SourceWatch& watch)
{
    if (!state.viewport)
        return;
    const SourceEstimate& estimate = state.viewport->estimate();
    if (watch.viewport != state.viewport.get())
        watch = {state.viewport.get(), ~0u, estimate.panoramaVersion()};
    if (estimate.panoramaVersion() != watch.panorama) {
        watch.panorama = estimate.panoramaVersion();
        state.panorama_texture.clear();
    }
    if (estimate.problemVersion() != watch.problems) {
        watch.problems = estimate.problemVersion();
        if (!estimate.error().empty())
            state.log.push_back({LogLine::Level::Warning, "sources: " + estimate.error()});
    }
}

} // namespace

int runEditor(const EditorOptions& options)
{
    const bool test_mode = !options.script_input.empty();
    std::vector<ScriptStep> steps;
    if (test_mode)
        steps = loadInputScript(options.script_input); // a wrong script fails before the window opens

    SessionOptions session_options;
    session_options.default_materials = LUMIS_EDITOR_MATERIALS_DIR;
    if (test_mode)
        session_options.autosave_interval = std::chrono::seconds(0); // deterministic: no timer
    EditorState state(session_options);
    state.test_mode = test_mode;

    EditorWindow window(options.width, options.height, "lumis-editor", test_mode);
    state.window = window.handle();
    if (!options.scene.empty()) {
        // Recovery is asked before the scene opens from disk (the side file is newer).
        std::optional<RecoveryCandidate> candidate = state.session.recoveryCandidate(options.scene);
        state.session.open(options.scene);
        state.info("opened " + options.scene);
        state.recovery = candidate;
    } else {
        const std::vector<RecoveryCandidate> untitled = state.session.untitledRecoveryCandidates();
        if (!untitled.empty())
            state.recovery = untitled.front();
    }

    std::optional<InputPlayer> player;
    if (test_mode)
        player.emplace(steps, options.screenshot_dir);
    FrameStats stats;
    unsigned behaviour_estimate = ~0u;
    SourceWatch source_watch;
    long long frames = 0;
    auto last = Clock::now();
    while (!state.quit) {
        const auto frame_start = Clock::now();
        const double dt = test_mode ? kTestFrameSeconds : std::chrono::duration<double>(frame_start - last).count();
        last = frame_start;
        if (player)
            player->beforeFrame(state);
        window.beginFrame(kTestFrameSeconds);
        syncViews(state);
        watchSources(state, source_watch);
        // A picture replaced within a moment — a drag of a handle, the camera or a slider
        // (ImGui's active item, from the last frame), or a playing scene — is drawn cheaper.
        if (state.viewport)
            state.viewport->setInteractive(ImGui::IsAnyItemActive() || state.playing);

        handleShortcuts(state);
        const ImGuiIO& io = ImGui::GetIO();
        const Layout layout = layoutFor(io.DisplaySize.x, io.DisplaySize.y);
        drawMainMenu(state);
        drawSceneTree(state, layout);
        drawViewport(state, layout);
        drawInspector(state, layout);
        drawPreview(state, layout);
        drawScriptsPanel(state, layout);
        drawLightPanel(state, layout);
        drawTimingPanel(state, layout);
        drawHelpWindow(state);
        drawDialogs(state);
        playSources(state, dt);
        runBehaviours(state, dt, behaviour_estimate);
        state.step_requested = false;
        if (!test_mode)
            state.session.autosaveIfDue(SessionClock::now());
        window.setTitle("lumis-editor - " + state.session.title());
        state.timing.ui_ms =
            msSince(frame_start) - state.timing.viewport_ms - state.timing.preview_ms - state.timing.behaviours_ms;

        const auto draw_start = Clock::now();
        window.render();
        glFinish(); // the draw's cost, not the queue's (llvmpipe draws in the driver's threads)
        state.timing.imgui_draw_ms = msSince(draw_start);
        if (player)
            player->afterRender(window, state);
        window.present();
        state.timing.frame_ms = msSince(frame_start);
        stats.add(state.timing);

        ++frames;
        if (window.closeRequested()) {
            window.setCloseRequested(false); // the answer decides
            requestQuit(state);
        }
        if ((options.frames && frames >= *options.frames) || (player && player->finished()))
            state.quit = true;
    }
    if (!state.session.modified())
        state.session.closeCleanly();
    if (!options.timing_out.empty())
        stats.write(options.timing_out, options.width, options.height);
    detachViews(state);
    if (player && !player->failure().empty()) {
        std::fprintf(stderr, "lumis-editor: %s\n", player->failure().c_str());
        return 1;
    }
    for (const LogLine& line : state.log)
        if (line.level == LogLine::Level::Error)
            std::fprintf(stderr, "lumis-editor: %s\n", line.text.c_str());
    return 0;
}

} // namespace lumis::editor
