#pragma once
// A document's virtual lights (VirtualLightComponent: the lamp the room does not have) as lights
// of the light rig (docs/rendering.md, "The scene view"). A directional light shines along its
// node's −Z. A point or spot light is a positioned rig light at its node's origin (placement
// Pinned: the user put it there): the shaders light every fragment by intensity / |x − p|² from
// the lamp's direction at p (lights.glsl). What the rig has no uniform for is taken at the centre
// of the lit objects and folded into that intensity: the range window (1 − (d/r)⁴)², and a spot's
// cone. So a spot lights all or nothing of the objects, by where their centre is, and a lamp
// fades out by its distance to that centre. The Light's direction, irradiance_rgb and distance_m
// are as seen from the lit centre (E there = intensity · window · cone / d²), which is what
// orders the lights and what LightRig carries back to I = E · d². Merged into the estimate's
// lights, strongest first, the strongest of all casts the shadow (LightRig, ShadowMaps).
#include <lumis/core/lights/light_estimate.hpp>
#include <lumis/scene/document/scene_document.hpp>
#include <lumis/scene/materials/shader_interface.hpp>

#include <glm/vec3.hpp>

#include <optional>
#include <vector>

namespace lumis {

// Virtual lights' rig ids: kVirtualLightIdBase + the node id, so a lamp keeps its rig slot while
// it moves. The LightTracker's ids count up from 1 and stay far below.
inline constexpr int kVirtualLightIdBase = 1 << 30;
// Closer than this to the lit centre a point or spot light is taken at this distance (1/d² would
// otherwise blow up as a lamp passes through the objects): the shaders' near clamp
// (kMinLightDistanceMm), so the centre's irradiance is what the fragments there receive.
inline constexpr double kMinVirtualLightDistance = kMinLightDistanceMm / 1000.0; // metres

// Where a virtual light is, in the world: the node's origin and its −Z axis (unit).
struct VirtualLightPose {
    glm::dvec3 position{0.0};
    glm::dvec3 forward{0.0, 0.0, -1.0};
};

// The rig light for `light` at `pose`, as the objects around `lit_centre` receive it; nullopt
// when it gives them nothing (switched off, black, out of range, or the centre outside its cone).
std::optional<Light> rigLight(const VirtualLightComponent& light, const VirtualLightPose& pose, const glm::dvec3& lit_centre,
                              NodeId node);

// `real` (the estimate's lights) and `virtual_lights`, each strongest (by irradiance) first, into
// `merged`, strongest first; of equal ones the estimate's comes first. `merged` keeps its capacity.
void mergeLights(const std::vector<Light>& real, const std::vector<Light>& virtual_lights, std::vector<Light>& merged);

} // namespace lumis
