#pragma once
// Where one light's shadow map looks: an orthographic box (a directional light) or a perspective
// frustum (a light with a position) fitted to the shadow casters' world box, not to the receivers
// (a catcher plane is metres wide; the casters are centimetres). Plain math, no GL: ShadowMaps
// turns the result into an osg::Camera and the shader uniforms.
//
// Light frame: OpenGL eye coordinates (the light looks along −z). Depths are metres along the
// light's axis from the eye: d = −z_eye.
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

namespace lumis::detail {

struct WorldBox {
    glm::dvec3 min{0.0}, max{0.0};
    bool valid = false;
};

struct ShadowLight {
    glm::dvec3 direction{0.0, 0.0, 1.0}; // unit, from the scene towards the light (a directional light)
    bool positioned = false;
    glm::dvec3 position{0.0};            // world (a positioned light)
    double angular_radius = 0.0;         // radians, the light's disc as seen from the scene
    // Positioned: the distance angular_radius was seen from (LightRig::slotDistance), so the
    // light's radius is distance·tanθ; 0 takes the distance to the casters' centre.
    double distance = 0.0;
};

struct ShadowFit {
    glm::dmat4 view{1.0};       // world → light eye
    glm::dmat4 projection{1.0}; // light eye → clip (OpenGL, NDC z in [−1, 1])
    bool perspective = false;
    double near_m = 0.0, far_m = 1.0; // the depth range along the axis
    // Ortho: the box's half width (m; the box is square). Perspective: tan of the half angle.
    double half_extent = 1.0;
    // What PCSS needs: ortho tanθ; perspective the light's radius R = distance·tanθ (m; by default
    // the distance to the casters' centre). The penumbra half-width on a receiver at depth d_r behind a blocker at d_b
    // is (d_r − d_b)·tanθ, or R·(d_r − d_b)/d_b.
    double source = 0.0;
    // The margin the box was widened by on each side (ortho, m) or the half angle by (perspective,
    // radians): the widest penumbra half-width a receiver within reach can have.
    double penumbra_margin = 0.0;
};

// Both fits reach the deepest point a shadow can fall on: rays from the casters' corners away from
// the light end where they leave the receivers' box (its floor, for the usual Z-up scene).
// Receivers deeper than that, or outside the map, cannot be shadowed by these casters.

// A directional light: the box's axes are the light frame's, it contains every caster corner, is
// widened by the penumbra a receiver down to the receivers' floor can have (h·tanθ each side, h the
// depth from the casters' top to the deepest receiver within reach) and two texels, and reaches
// that deepest receiver. `receivers` may be invalid (then the box ends below the casters).
// Throws std::invalid_argument for an invalid caster box or a direction that is not unit length.
ShadowFit fitDirectional(const WorldBox& casters, const WorldBox& receivers, const ShadowLight& light, int tile_texels);

// A positioned light: a square frustum from its position, its axis through the casters' centre,
// its half angle the widest caster corner's plus the penumbra's (atan(R/d_near)) and two texels,
// capped at kMaxPerspectiveHalfAngle (a light inside or just beside the casters: what is beyond
// the cap gets no shadow). Throws std::invalid_argument for an invalid caster box.
inline constexpr double kMaxPerspectiveHalfAngle = 1.3; // radians, ≈ 74.5°
ShadowFit fitPositioned(const WorldBox& casters, const WorldBox& receivers, const ShadowLight& light, int tile_texels);

ShadowFit fitShadow(const WorldBox& casters, const WorldBox& receivers, const ShadowLight& light, int tile_texels);

} // namespace lumis::detail
