#pragma once
// "Drop on the floor / nearest detected plane". The node moves along world −Z (up is +Z) until
// its world bounds (an axis-aligned box) touch a plane that faces up — the floor or a table top,
// tilted at most max_tilt_deg — at the box's corner lowest with respect to that plane (on a
// horizontal plane, its bottom face). Which plane: of those whose polygon holds the footprint
// centre (the box's bottom centre taken straight down onto the plane), the first one the box
// meets going down; when none is under it (beside every table and off the floor's extent, or
// sunk below them all), the nearest one by distance from the footprint centre to the plane's
// polygon, and the box moves (up or down) onto that plane's surface.
#include <lumis/core/geometry/plane_tracker.hpp>
#include <lumis/core/spatial/aabb.hpp>
#include <lumis/scene/document/scene_document.hpp>

#include <optional>
#include <string>
#include <vector>

namespace lumis::editor {

struct DropTarget {
    double dz = 0.0;      // the move along world Z that puts the box on the plane (negative: down)
    double z = 0.0;       // the plane's height under the footprint centre
    int plane_id = 0;     // the plane's id (scenePlanes: 1 is the catcher floor)
    std::string label;    // "the floor (plane 1)", "a table (plane 3)", "plane 4"
    bool under = true;    // false: no plane was under the footprint, this is the nearest one
};

struct PlacementOptions {
    double max_tilt_deg = 10.0; // a plane faces up when its normal is within this of +Z
    double tolerance = 1e-4;    // metres: a plane this far above the box still counts as below it
};

// The plane the box drops onto among `planes` (the floor included: scenePlanes gives it as
// plane 1); nullopt when none faces up.
std::optional<DropTarget> dropTarget(const Aabb& world_bounds, const std::vector<TrackedPlane>& planes,
                                     const PlacementOptions& options = {});

// The node's local transform after moving its world bounds by `dz` along world Z (through its
// parents' matrices: a scaled or turned parent moves it the same in the world).
Transform raisedBy(const SceneDocument& document, NodeId node, double dz);

} // namespace lumis::editor
