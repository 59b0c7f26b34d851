#include <lumis/core/pipeline/light_placement.hpp>

#include <lumis/core/error.hpp>
#include <lumis/core/spatial/ray_intersection.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <string>

namespace lumis {
namespace {

// Inside (or on) the plane's convex polygon, counter-clockwise in its local X/Y.
bool insidePolygon(const Plane& plane, const glm::dvec3& point)
{
    const std::vector<glm::dvec2>& poly = plane.polygon;
    if (poly.size() < 3)
        return false;
    const glm::dvec3 rel = point - plane.centre;
    const glm::dvec2 local(glm::dot(rel, plane.orientation[0]), glm::dot(rel, plane.orientation[1]));
    for (std::size_t i = 0; i < poly.size(); ++i) {
        const glm::dvec2 a = poly[i], b = poly[(i + 1) % poly.size()];
        const double cross = (b.x - a.x) * (local.y - a.y) - (b.y - a.y) * (local.x - a.x);
        if (cross < -1e-9 * std::max(1.0, glm::length(b - a)))
            return false;
    }
    return true;
}

std::optional<double> rayPlaneDistance(const glm::dvec3& origin, const glm::dvec3& direction, const Plane& plane)
{
    const double facing = glm::dot(plane.normal, direction);
    if (std::abs(facing) < 1e-12)
        return std::nullopt; // parallel to the plane
    const double t = (plane.offset - glm::dot(plane.normal, origin)) / facing;
    if (!(t >= 0.0) || !insidePolygon(plane, origin + t * direction))
        return std::nullopt;
    return t;
}

bool plausible(const Light& light, double distance_m, const LightPlacementOptions& options)
{
    if (options.max_lamp_radius_m <= 0.0)
        return true;
    const double radius_m = distance_m * std::tan(light.angular_radius_deg * std::numbers::pi / 180.0);
    return radius_m <= options.max_lamp_radius_m;
}

} // namespace

void validate(const LightPlacementOptions& options)
{
    const std::string where = "light placement";
    if (!std::isfinite(options.min_distance_m) || options.min_distance_m < 0.0)
        throw Error(where + ".min_distance_m: expected a finite value >= 0, not " + std::to_string(options.min_distance_m));
    if (!std::isfinite(options.max_distance_m) || options.max_distance_m <= options.min_distance_m ||
        options.max_distance_m > kMaxLightDistance)
        throw Error(where + ".max_distance_m: expected a finite value in (min_distance_m, 1000], not " +
                    std::to_string(options.max_distance_m));
    if (!std::isfinite(options.max_lamp_radius_m) || options.max_lamp_radius_m < 0.0)
        throw Error(where + ".max_lamp_radius_m: expected a finite value >= 0 (0 = no check), not " +
                    std::to_string(options.max_lamp_radius_m));
}

std::optional<LightRayHit> castLightRay(const glm::dvec3& origin, const glm::dvec3& direction,
                                        const std::vector<Plane>& planes, const Mesh* mesh,
                                        const LightPlacementOptions& options)
{
    std::optional<LightRayHit> best;
    const auto consider = [&](std::optional<double> t, LightPlacement found_on) {
        if (!t || *t < options.min_distance_m || *t > options.max_distance_m)
            return;
        if (!best || *t < best->distance_m)
            best = LightRayHit{*t, found_on};
    };
    for (const Plane& plane : planes)
        if (std::find(options.plane_roles.begin(), options.plane_roles.end(), plane.role) != options.plane_roles.end())
            consider(rayPlaneDistance(origin, direction, plane), LightPlacement::Plane);
    if (mesh) {
        const auto n = static_cast<int>(mesh->vertices.size());
        for (const std::array<int, 3>& tri : mesh->triangles) {
            if (tri[0] < 0 || tri[1] < 0 || tri[2] < 0 || tri[0] >= n || tri[1] >= n || tri[2] >= n)
                continue; // a malformed triangle has no place to hit
            consider(rayTriangleDistance(origin, direction, mesh->vertices[static_cast<std::size_t>(tri[0])],
                                         mesh->vertices[static_cast<std::size_t>(tri[1])],
                                         mesh->vertices[static_cast<std::size_t>(tri[2])]),
                     LightPlacement::Mesh);
        }
    }
    return best;
}

void placeLights(LightEstimate& estimate, const glm::dvec3& panorama_position, const std::vector<Plane>& planes,
                 const Mesh* mesh, const LightPlacementOptions& options)
{
    validate(options);
    for (Light& light : estimate.lights) {
        if (light.placement == LightPlacement::Pinned)
            continue; // the user's distance wins
        light.placement = LightPlacement::None;
        light.distance_m = 0.0;
        light.position = glm::dvec3(0.0);
        const double length = glm::length(light.direction);
        if (!(length > 0.0) || !std::isfinite(length))
            continue;
        const glm::dvec3 direction = light.direction / length;
        const std::optional<LightRayHit> hit = castLightRay(panorama_position, direction, planes, mesh, options);
        if (!hit || !plausible(light, hit->distance_m, options))
            continue;
        light.placement = hit->found_on;
        light.distance_m = hit->distance_m;
        light.position = panorama_position + hit->distance_m * direction;
    }
}

} // namespace lumis
