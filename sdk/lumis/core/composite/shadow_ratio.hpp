#pragma once
// The AR composite's one formula, in closed form (the shaders' CPU reference, docs/rendering.md
// "The composite"): a real surface point receives E_un from the lights and the ambient, and
// E_oc once the virtual objects are in the way; the camera pixel there is multiplied by a factor
// that takes out exactly that change.
//   ratio        (Debevec's differential rendering in ratio form): E_oc / E_un
//   differential 1 − ρ/π · (E_un − E_oc) / L_camera
// Both are 1 where nothing is in the way; they agree when the model's E_un equals the camera's
// π·L_camera/ρ. Ratio needs no albedo and ignores the camera's exposure; differential trusts the
// camera's own light level (right when the panorama's ambient is not what the floor receives).
// materials/shaders/shadow_catcher.frag (COMPOSITE) and occlusion.glsl compute the same.
#include <glm/vec3.hpp>

namespace lumis {

enum class CompositeForm { Ratio, Differential };

const char* toString(CompositeForm form);

// The factor the camera's linear radiance is multiplied by, per channel, clamped to [0, 1]. A
// channel with E_un ≤ 0 (ratio) or L_camera ≤ 0 (differential) keeps its pixel (1).
glm::dvec3 shadowFactor(CompositeForm form, const glm::dvec3& unoccluded, const glm::dvec3& occluded,
                        const glm::dvec3& catcher_albedo, const glm::dvec3& camera_radiance);

// The cosine-weighted fraction of the hemisphere over (p, n) that a sphere covers: (r/D)²·cosθ
// while it is wholly above the horizon (cosθ ≥ r/D, exact), falling smoothly to 0 at
// cosθ = −r/D (value and slope continuous). 0 for a point within kOwnSphereTolerance·r of the
// centre: the sphere stands for an object, and its own surface is not occluded by it.
inline constexpr double kOwnSphereTolerance = 1.0002;
double sphereFormFactor(const glm::dvec3& p, const glm::dvec3& n, const glm::dvec3& centre, double radius);

} // namespace lumis
