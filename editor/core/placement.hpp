#pragma once
// "Drop on the floor / nearest detected plane": the node moves along world Z until the lowest
// point of its world bounds rests on a horizontal plane — the highest one below it that is
// under the node (the real floor, z = catcher_z, or a detected table), else the nearest one.
#include <lumis/core/geometry/plane_tracker.hpp>
#include <lumis/core/spatial/aabb.hpp>
#include <lumis/scene/document/scene_document.hpp>

#include <optional>
#include <string>
#include <vector>

namespace lumis::editor {

struct DropTarget {
    double z = 0.0;       // the plane's height under the node's centre
    int plane_id = 0;     // the tracked plane's id; 0 for the floor (the shadow catcher)
    std::string label;    // "the floor" / "plane 3"
};

struct PlacementOptions {
    double max_tilt_deg = 10.0; // a detected plane counts as horizontal within this of +Z
    double tolerance = 1e-4;    // metres: a plane this far above the lowest point still counts as below
};

// The plane the box drops onto: the catcher plane and the horizontal detected planes whose
// extent (polygon) holds the box's centre in XY. Nullopt only when none is horizontal and under
// it and there is no floor (never with `catcher_z`).
std::optional<DropTarget> dropTarget(const Aabb& world_bounds, double catcher_z,
                                     const std::vector<TrackedPlane>& planes, const PlacementOptions& options = {});

// The node's local transform after moving its world bounds by `dz` along world Z (through its
// parents' matrices: a scaled or turned parent moves it the same in the world).
Transform raisedBy(const SceneDocument& document, NodeId node, double dz);

} // namespace lumis::editor
