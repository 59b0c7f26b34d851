#pragma once
// Rays against the real scene for the bindings: detected planes (inside their polygons, or the
// infinite planes) and the real-scene mesh (every triangle, after a bounding-box test), and the
// distance from a point to a plane's polygon (planes.nearest).
#include <lumis/lua/detail/bind_context.hpp>

#include <optional>

namespace lumis::lua_detail {

struct RayHit {
    glm::dvec3 point{0.0};
    glm::dvec3 normal{0.0, 0.0, 1.0}; // of the surface, facing the ray's origin
    double distance = 0.0;            // along the (unit) direction
    int plane_id = 0;                 // the TrackedPlane hit; 0 for the mesh
};

// `direction` need not be unit; hits at distance 0 or more count. With `infinite`, a plane's
// polygon does not bound it.
std::optional<RayHit> raycastPlanes(const glm::dvec3& origin, const glm::dvec3& direction,
                                    const std::vector<TrackedPlane>& planes, bool infinite);
std::optional<RayHit> raycastMesh(const glm::dvec3& origin, const glm::dvec3& direction, const RealMesh& mesh);

// Whether the point (on the plane) lies inside its polygon — or its extent rectangle when the
// polygon is empty; a plane with neither is unbounded.
bool insidePlane(const Plane& plane, const glm::dvec3& point);
// From the point to the nearest point of the plane's polygon (of the plane itself when unbounded).
double distanceToPlane(const Plane& plane, const glm::dvec3& point);

// The world ray through the point (x, y) of the camera's image, in its pixel coordinates (OpenCV's:
// the first pixel's centre is (0, 0)); false when the camera has no intrinsics.
bool cameraRay(const PinholeCamera& camera, double x, double y, glm::dvec3& origin, glm::dvec3& direction);

} // namespace lumis::lua_detail
