#pragma once
// Runs the behaviours of a scene document (docs/scripting.md): one LuaRuntime with the scene
// bindings, one instance per node that has a script component, and the callbacks of each frame.
//
//   SceneDocument doc = loadSceneDocument("scene.json", "materials");
//   BehaviourHost host(doc);
//   for (;;) {
//       host.setEstimate(outputs.estimate);     // the live estimate, when it changed
//       host.postEvent(BehaviourEvent::pointerEvent(PointerKind::Down, x, y));
//       const BehaviourFrameStats stats = host.update(1.0 / 30.0);
//   }
//
// Each update: scripts whose file changed are reloaded (on_reload keeps state), the document's
// changes since the last frame are followed (a script attached, changed or detached, a property
// edited, a node removed → on_destroy), new instances get on_start, then on_lights_changed when
// the estimate's lights changed, on_event for every event (the host's own and plane/light events
// it derives from successive estimates and plane lists), and on_update(self, dt). A failing
// script is logged (file:line, traceback), its node's behaviour is paused and the frame goes on.
//
// Scripts change the scene only through the document's commands (applied unrecorded); a view
// of the document (SceneView, LiveArScene) follows them through the change signal like any edit.
// Not thread-safe: the host, its document and its runtime belong to one thread.
#include <lumis/core/geometry/mesh.hpp>
#include <lumis/core/geometry/plane_tracker.hpp>
#include <lumis/core/lights/light_estimate.hpp>
#include <lumis/lua/behaviour_event.hpp>
#include <lumis/lua/lua_runtime.hpp>
#include <lumis/scene/document/scene_document.hpp>

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace lumis {

struct BehaviourHostOptions {
    SandboxLimits limits;
    // Relative script paths resolve against this folder; empty: the document's own
    // (SceneDocument::resolvePath, the scene file's folder).
    std::filesystem::path scene_folder;
    // on_lights_changed runs when a light appears or disappears (by id), when one moved by more
    // than this since the estimate the scripts last saw, or when the total irradiance changed by
    // more than the relative amount.
    double light_moved_deg = 2.0;
    double irradiance_change = 0.10;
    // Poll the script files every frame (hot reload); off for a fixed set of scripts.
    bool hot_reload = true;
    // Keep at most this many log entries (the oldest go first); the sink sees every one.
    std::size_t max_log_entries = 1000;
};

enum class BehaviourLogLevel { Info, Warning, Error };
const char* behaviourLogLevelName(BehaviourLogLevel level); // "info", "warning", "error"

struct BehaviourLogEntry {
    BehaviourLogLevel level = BehaviourLogLevel::Info;
    std::string file; // the script, as given to the runtime (empty for the host's own entries)
    int line = 0;
    NodeId node = kNoNode; // the node whose behaviour wrote it, kNoNode for the host's
    std::string text;
    std::string traceback; // for script errors, when there was one
    long long frame = 0;

    // "file:line: warning: text (node 3)", one line (no level for info).
    std::string describe() const;
};

struct BehaviourFrameStats {
    long long frame = 0;
    int instances = 0;     // behaviours alive
    int paused = 0;        // of them, paused after an error
    int callbacks = 0;     // callbacks that ran this frame (defined and not paused)
    int errors = 0;        // failures this frame (callbacks, loads, reloads, properties)
    int events = 0;        // events delivered (each to every instance counts once)
    int reloaded = 0;      // scripts reloaded this frame
    double lua_ms = 0.0;   // time inside the runtime's callbacks
    double total_ms = 0.0; // the whole update
};

class BehaviourHost {
public:
    // Registers the bindings, subscribes to the document and creates the instances of every node
    // with a script (their on_start runs in the first update). The document must outlive the host.
    explicit BehaviourHost(SceneDocument& document, BehaviourHostOptions options = {});
    // Calls on_destroy of every instance still alive.
    ~BehaviourHost();
    BehaviourHost(const BehaviourHost&) = delete;
    BehaviourHost& operator=(const BehaviourHost&) = delete;

    // ---- What the scripts see of the real scene (read by the next update)
    void setEstimate(const LightEstimate& estimate);
    // The detected planes, with ids stable across frames (PlaneMap): ids that appear become
    // plane_found events, ids that disappear plane_lost.
    void setPlanes(std::vector<TrackedPlane> planes);
    // The real-scene mesh for mesh.raycast (empty: none).
    void setRealMesh(Mesh mesh);
    // An input event for on_event; every instance gets it in the next update, in order.
    void postEvent(BehaviourEvent event);

    // ---- One frame
    BehaviourFrameStats update(double dt_seconds);

    // ---- What happened
    const std::vector<BehaviourLogEntry>& log() const;
    // Every error so far (script failures, failed loads and reloads, properties the script's
    // declarations refuse), as log entries of level Error.
    const std::vector<BehaviourLogEntry>& errors() const;
    void clearLog();
    // Sees every entry as it is written (e.g. to print the script log); default: none.
    void setLogSink(std::function<void(const BehaviourLogEntry&)> sink);

    // ---- Inspection (tests, an editor's script panel)
    // The node's instance, when it has one (its script loaded and its properties fit).
    std::optional<InstanceId> instanceOf(NodeId node) const;
    bool paused(NodeId node) const;
    const BehaviourFrameStats& lastStats() const;
    double time() const; // seconds of update steps so far
    LuaRuntime& runtime();

    struct Impl;

private:
    std::unique_ptr<Impl> impl_;
};

} // namespace lumis
