#pragma once
// What the scene bindings read and change (docs/scripting.md, "API reference"): one context per
// BehaviourHost, owned by it at a fixed address; every binding function captures a pointer to it.
// Objects reach scripts as ids (nodes, planes, lights) that each call looks up here again, so a
// script holding a node that was removed gets a Lua error naming it, never a dangling pointer.
#include <lumis/core/geometry/mesh.hpp>
#include <lumis/core/geometry/plane_tracker.hpp>
#include <lumis/core/lights/light_estimate.hpp>
#include <lumis/scene/document/scene_document.hpp>

#include <glm/vec3.hpp>

#include <functional>
#include <string>
#include <vector>

namespace lumis::lua_detail {

enum class BindLogLevel { Info, Warning, Error };

// The real-scene mesh with its bounds, so a ray that misses the box skips every triangle.
struct RealMesh {
    Mesh mesh;
    glm::dvec3 lower{0.0}, upper{0.0};
    bool empty() const { return mesh.triangles.empty(); }
};
RealMesh makeRealMesh(Mesh mesh);

struct BindingContext {
    SceneDocument* document = nullptr;
    NodeId current_node = kNoNode; // the node whose callback the host runs
    // The node of the instance whose callback the runtime runs on its own (on_reload); kNoNode
    // when none.
    std::function<NodeId()> node_of_running_instance;

    LightEstimate estimate;
    bool has_estimate = false; // before the first estimate, estimate.get() is an empty one
    std::vector<TrackedPlane> planes;
    RealMesh real_mesh;

    double time_s = 0.0; // seconds since the host's first frame, at this frame
    double dt_s = 0.0;   // this frame's step
    long long frame = 0; // frames run, counting this one

    // log.info/warn/error; file and line are where the script called it.
    std::function<void(BindLogLevel level, const std::string& file, int line, const std::string& text)> log;

    SceneDocument& doc() const { return *document; }
    // The node whose callback runs (nodes.self(), the log's node), or kNoNode.
    NodeId runningNode() const
    {
        if (current_node != kNoNode || !node_of_running_instance)
            return current_node;
        return node_of_running_instance();
    }
};

} // namespace lumis::lua_detail
