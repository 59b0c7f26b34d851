#include <lumis/lua/detail/bind_raycast.hpp>
#include <lumis/core/spatial/ray_intersection.hpp>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace lumis::lua_detail {

RealMesh makeRealMesh(Mesh mesh)
{
    RealMesh real;
    real.mesh = std::move(mesh);
    if (real.mesh.vertices.empty())
        return real;
    real.lower = real.upper = real.mesh.vertices.front();
    for (const glm::dvec3& v : real.mesh.vertices) {
        real.lower = glm::min(real.lower, v);
        real.upper = glm::max(real.upper, v);
    }
    return real;
}

namespace {

constexpr double kParallel = 1e-12; // |n·d| below this: the ray runs along the surface

glm::dvec2 planeCoordinates(const Plane& plane, const glm::dvec3& point)
{
    const glm::dvec3 d = point - plane.centre;
    return {glm::dot(d, plane.orientation[0]), glm::dot(d, plane.orientation[1])};
}

double cross2(const glm::dvec2& a, const glm::dvec2& b) { return a.x * b.y - a.y * b.x; }

// Distance in the plane from q to the segment a–b.
double segmentDistance(const glm::dvec2& q, const glm::dvec2& a, const glm::dvec2& b)
{
    const glm::dvec2 ab = b - a;
    const double len2 = glm::dot(ab, ab);
    const double s = len2 > 0.0 ? std::clamp(glm::dot(q - a, ab) / len2, 0.0, 1.0) : 0.0;
    return glm::length(q - (a + s * ab));
}

// The polygon a plane is bounded by in its own X/Y: its hull, else its extent rectangle; empty
// for an unbounded plane.
std::vector<glm::dvec2> boundary(const Plane& plane)
{
    if (plane.polygon.size() >= 3)
        return plane.polygon;
    if (plane.extent.x > 0.0 && plane.extent.y > 0.0) {
        const glm::dvec2 h = plane.extent * 0.5;
        return {{-h.x, -h.y}, {h.x, -h.y}, {h.x, h.y}, {-h.x, h.y}};
    }
    return {};
}

// Inside a counter-clockwise convex polygon (a small tolerance so points on an edge count).
bool insidePolygon(const std::vector<glm::dvec2>& polygon, const glm::dvec2& q)
{
    for (std::size_t k = 0; k < polygon.size(); ++k) {
        const glm::dvec2& a = polygon[k];
        const glm::dvec2& b = polygon[(k + 1) % polygon.size()];
        if (cross2(b - a, q - a) < -1e-9)
            return false;
    }
    return true;
}

} // namespace

bool insidePlane(const Plane& plane, const glm::dvec3& point)
{
    const std::vector<glm::dvec2> polygon = boundary(plane);
    return polygon.empty() || insidePolygon(polygon, planeCoordinates(plane, point));
}

double distanceToPlane(const Plane& plane, const glm::dvec3& point)
{
    const double normal_distance = std::abs(glm::dot(plane.normal, point) - plane.offset);
    const std::vector<glm::dvec2> polygon = boundary(plane);
    const glm::dvec2 q = planeCoordinates(plane, point);
    if (polygon.empty() || insidePolygon(polygon, q))
        return normal_distance;
    double in_plane = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < polygon.size(); ++k)
        in_plane = std::min(in_plane, segmentDistance(q, polygon[k], polygon[(k + 1) % polygon.size()]));
    return std::hypot(normal_distance, in_plane);
}

std::optional<RayHit> raycastPlanes(const glm::dvec3& origin, const glm::dvec3& direction,
                                    const std::vector<TrackedPlane>& planes, bool infinite)
{
    const double length = glm::length(direction);
    if (!(length > 0.0))
        return std::nullopt;
    const glm::dvec3 d = direction / length;
    std::optional<RayHit> best;
    for (const TrackedPlane& tracked : planes) {
        const Plane& p = tracked.plane;
        const double nd = glm::dot(p.normal, d);
        if (std::abs(nd) < kParallel)
            continue;
        const double t = (p.offset - glm::dot(p.normal, origin)) / nd;
        if (!(t >= 0.0) || (best && t >= best->distance))
            continue;
        const glm::dvec3 point = origin + t * d;
        if (!infinite && !insidePlane(p, point))
            continue;
        best = RayHit{point, nd < 0.0 ? p.normal : -p.normal, t, tracked.id};
    }
    return best;
}

std::optional<RayHit> raycastMesh(const glm::dvec3& origin, const glm::dvec3& direction, const RealMesh& real)
{
    const double length = glm::length(direction);
    if (real.empty() || !(length > 0.0))
        return std::nullopt;
    const glm::dvec3 d = direction / length;
    // The bounds first: most rays of a small scene miss it.
    if (!rayAabbDistance(origin, d, Aabb{real.lower, real.upper}))
        return std::nullopt;
    std::optional<RayHit> best;
    const auto& v = real.mesh.vertices;
    for (const auto& tri : real.mesh.triangles) {
        const glm::dvec3 a = v[static_cast<std::size_t>(tri[0])];
        const glm::dvec3 b = v[static_cast<std::size_t>(tri[1])];
        const glm::dvec3 c = v[static_cast<std::size_t>(tri[2])];
        const std::optional<double> t = rayTriangleDistance(origin, d, a, b, c);
        if (!t || (best && *t >= best->distance))
            continue;
        glm::dvec3 n = glm::normalize(glm::cross(b - a, c - a));
        if (glm::dot(n, d) > 0.0)
            n = -n;
        best = RayHit{origin + *t * d, n, *t, 0};
    }
    return best;
}

bool cameraRay(const PinholeCamera& camera, double x, double y, glm::dvec3& origin, glm::dvec3& direction)
{
    if (!(camera.fx > 0.0) || !(camera.fy > 0.0))
        return false;
    const glm::dmat3 rt = glm::transpose(camera.rotation);
    origin = -(rt * camera.translation);
    direction = glm::normalize(rt * glm::dvec3((x - camera.cx) / camera.fx, (y - camera.cy) / camera.fy, 1.0));
    return true;
}

} // namespace lumis::lua_detail
