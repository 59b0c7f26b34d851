#pragma once
// Positions for lights the scene gives depth to (docs/lights.md, "Positions"): each light's ray
// from the 360° camera's position along its direction is cast against the detected planes and the
// real-scene mesh; the nearest hit within the limits places the light there. A pinned distance
// (LightPin::distance_m, applied first) wins over any hit; a ray that meets nothing leaves the
// light directional.
#include <lumis/core/geometry/mesh.hpp>
#include <lumis/core/geometry/plane_detection.hpp>
#include <lumis/core/lights/light_estimate.hpp>

#include <glm/vec3.hpp>

#include <optional>
#include <vector>

namespace lumis {

struct LightPlacementOptions {
    double min_distance_m = 0.3;            // nearer hits are the camera's own rig or a bad ray
    double max_distance_m = 20.0;           // farther hits are not a room's surface; (min, kMaxLightDistance]
    std::vector<PlaneRole> plane_roles{PlaneRole::Ceiling}; // planes a lamp may hang on
    // A hit counts only when the light's disc, seen at that distance, is a lamp this large at
    // most (radius = distance · tan(angular radius)): a broad glow on a far wall is not a lamp
    // there. 0 turns the check off.
    double max_lamp_radius_m = 0.5;
};

// Throws lumis::Error naming the field when a limit is not finite or out of order.
void validate(const LightPlacementOptions& options);

struct LightRayHit {
    double distance_m = 0.0;
    LightPlacement found_on = LightPlacement::None; // Plane or Mesh
};

// The nearest hit of origin + t · direction (direction unit) on a plane of an allowed role
// (inside its polygon) or a triangle of `mesh`, with t in [min_distance_m, max_distance_m].
std::optional<LightRayHit> castLightRay(const glm::dvec3& origin, const glm::dvec3& direction,
                                        const std::vector<Plane>& planes, const Mesh* mesh,
                                        const LightPlacementOptions& options = {});

// Places every light that is not Pinned: at its nearest plausible hit (placement Plane or Mesh),
// or directional (None) when its ray meets nothing. Pinned lights keep their position.
void placeLights(LightEstimate& estimate, const glm::dvec3& panorama_position, const std::vector<Plane>& planes,
                 const Mesh* mesh, const LightPlacementOptions& options = {});

} // namespace lumis
