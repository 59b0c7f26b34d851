#include <editor/core/placement.hpp>

#include <editor/core/detail/convex_polygon.hpp>
#include <editor/core/real_geometry.hpp>
#include <editor/core/transform_math.hpp>

#include <glm/geometric.hpp>
#include <glm/gtc/constants.hpp>
#include <glm/matrix.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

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

double distanceToSegment(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b)
{
    const glm::dvec3 ab = b - a;
    const double length2 = glm::dot(ab, ab);
    const double t = length2 > 0.0 ? std::clamp(glm::dot(p - a, ab) / length2, 0.0, 1.0) : 0.0;
    return glm::length(p - (a + t * ab));
}

// Distance from a point to the plane's polygon (its extent when it has none).
double distanceToExtent(const Plane& plane, const glm::dvec3& n, double offset, const glm::dvec3& p)
{
    const double height = glm::dot(n, p) - offset;
    if (holds(plane, p - height * n))
        return std::abs(height);
    const std::vector<glm::dvec3> outline = planeOutline(plane);
    double best = outline.empty() ? std::abs(height) : std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < outline.size(); ++i)
        best = std::min(best, distanceToSegment(p, outline[i], outline[(i + 1) % outline.size()]));
    return best;
}

std::string labelOf(const TrackedPlane& tracked)
{
    const std::string id = "plane " + std::to_string(tracked.id);
    switch (tracked.plane.role) {
    case PlaneRole::Floor: return "the floor (" + id + ")";
    case PlaneRole::Table: return "a table (" + id + ")";
    default: return id;
    }
}

} // namespace

std::optional<DropTarget> dropTarget(const Aabb& bounds, const std::vector<TrackedPlane>& planes, const PlacementOptions& options)
{
    const glm::dvec3 footprint(0.5 * (bounds.min.x + bounds.max.x), 0.5 * (bounds.min.y + bounds.max.y), bounds.min.z);
    const double min_up = std::cos(options.max_tilt_deg * glm::pi<double>() / 180.0);
    std::optional<DropTarget> under, nearest;
    double nearest_distance = std::numeric_limits<double>::infinity();
    for (const TrackedPlane& tracked : planes) {
        const Plane& p = tracked.plane;
        const double length = glm::length(p.normal);
        if (!(length > 0.0) || !std::isfinite(length))
            continue;
        const glm::dvec3 n = p.normal / length;
        const double offset = p.offset / length;
        if (n.z < min_up) // a wall, a ceiling (facing down) or a slope
            continue;
        // The box's corner lowest with respect to the plane touches it: moving by dz along Z
        // changes n·x by n.z · dz.
        const glm::dvec3 corner(n.x > 0.0 ? bounds.min.x : bounds.max.x, n.y > 0.0 ? bounds.min.y : bounds.max.y, bounds.min.z);
        DropTarget target;
        target.dz = -(glm::dot(n, corner) - offset) / n.z;
        target.z = (offset - n.x * footprint.x - n.y * footprint.y) / n.z;
        target.plane_id = tracked.id;
        target.label = labelOf(tracked);
        if (!std::isfinite(target.dz) || !std::isfinite(target.z))
            continue;
        const glm::dvec3 below(footprint.x, footprint.y, target.z);
        // Below the box (a plane it rests on already, within the tolerance, counts) and under its footprint:
        // the first one it meets going down is the one with the smallest drop.
        if (target.dz <= options.tolerance && holds(p, below) && (!under || target.dz > under->dz))
            under = target;
        const double distance = distanceToExtent(p, n, offset, footprint);
        if (distance < nearest_distance) {
            nearest_distance = distance;
            nearest = target;
        }
    }
    if (under)
        return under;
    if (nearest)
        nearest->under = false;
    return nearest;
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
