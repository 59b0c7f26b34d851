#include <editor/core/placement.hpp>

#include <editor/core/detail/convex_polygon.hpp>
#include <editor/core/transform_math.hpp>

#include <glm/geometric.hpp>
#include <glm/gtc/constants.hpp>
#include <glm/matrix.hpp>

#include <cmath>

namespace lumis::editor {

namespace {

// Whether the plane's extent holds the point (on the plane) — its convex polygon, else its rectangle.
bool holds(const Plane& plane, const glm::dvec3& point)
{
    const glm::dvec3 local = glm::transpose(plane.orientation) * (point - plane.centre);
    if (plane.polygon.size() >= 3)
        return detail::insideConvex({local.x, local.y}, plane.polygon);
    return std::abs(local.x) <= 0.5 * plane.extent.x && std::abs(local.y) <= 0.5 * plane.extent.y;
}

} // namespace

std::optional<DropTarget> dropTarget(const Aabb& bounds, double catcher_z, const std::vector<TrackedPlane>& planes,
                                     const PlacementOptions& options)
{
    const double x = 0.5 * (bounds.min.x + bounds.max.x), y = 0.5 * (bounds.min.y + bounds.max.y);
    const double lowest = bounds.min.z;
    std::vector<DropTarget> candidates = {{catcher_z, 0, "the floor"}};
    const double min_up = std::cos(options.max_tilt_deg * glm::pi<double>() / 180.0);
    for (const TrackedPlane& tracked : planes) {
        const Plane& p = tracked.plane;
        const double length = glm::length(p.normal);
        if (!(length > 0.0))
            continue;
        const glm::dvec3 n = p.normal / length;
        if (n.z < min_up) // a wall, a ceiling (facing down) or a slope
            continue;
        const double z = (p.offset / length - n.x * x - n.y * y) / n.z;
        if (!std::isfinite(z) || !holds(p, {x, y, z}))
            continue;
        candidates.push_back({z, tracked.id, "plane " + std::to_string(tracked.id)});
    }
    const DropTarget* best = nullptr;
    for (const DropTarget& c : candidates) // the highest below the lowest point
        if (c.z <= lowest + options.tolerance && (!best || c.z > best->z))
            best = &c;
    if (!best) // everything is above it (it sank under the floor): the nearest
        for (const DropTarget& c : candidates)
            if (!best || std::abs(c.z - lowest) < std::abs(best->z - lowest))
                best = &c;
    if (!best)
        return std::nullopt;
    return *best;
}

Transform raisedBy(const SceneDocument& document, NodeId node, double dz)
{
    const Node* n = document.node(node);
    Transform t = n ? n->transform : Transform{};
    const glm::dmat3 parent(parentWorldMatrix(document, node));
    t.position += glm::inverse(parent) * glm::dvec3(0.0, 0.0, dz);
    return t;
}

} // namespace lumis::editor
