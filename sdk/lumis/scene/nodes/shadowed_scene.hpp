#pragma once
// Shadows from the light rig's main (strongest) light: an osgShadow::ShadowedScene with a
// ViewDependentShadowMap set up for the material library's SHADOWS variant
// (materials/shaders/common.glsl): no osgShadow shaders (ShadowSettings::NO_SHADERS), the light's
// projection as eye-linear TexGen planes on texture unit kShadowTextureUnit (surface.vert rebuilds
// the coordinates from gl_EyePlane*[LUMIS_SHADOW_TEXTURE_UNIT]) and the depth map bound there as
// kShadowMapSampler (a sampler2DShadow). Needs the compatibility GL dialect (gl_EyePlane*).
//
// Which nodes take part is chosen by node masks: a node casts when its mask has
// kCastsShadowMask, receives when it has kReceivesShadowMask (OSG's default mask ~0 has both).
// A ground plane that only catches shadows should get kReceivesShadowMask alone: it then never
// shadows itself (no acne on it).
#include <lumis/scene/materials/shader_interface.hpp>
#include <lumis/scene/nodes/light_rig.hpp>

#include <osgShadow/ShadowedScene>

namespace lumis {

inline constexpr unsigned kCastsShadowMask = 0x1;
inline constexpr unsigned kReceivesShadowMask = 0x2;
inline constexpr unsigned kShadowTextureUnit = kShadowMapTextureUnit; // LUMIS_SHADOW_TEXTURE_UNIT in common.glsl

// A ShadowedScene whose only child is `rig` (add the objects under the rig, so that they see its
// uniforms). The shadow map is map_size × map_size texels. The shadow-casting light follows
// rig->mainSlot(): an update callback on the returned node sets ShadowSettings::setLightNum to the
// main slot after the rig applied its latest estimate (−1 while the rig has no light: VDSM then
// uses whichever light it finds, and there is none). If you drive the scene without an update
// traversal, call ShadowSettings::setLightNum(rig->mainSlot()) yourself.
osg::ref_ptr<osgShadow::ShadowedScene> makeShadowedScene(LightRig* rig, int map_size = 2048);

} // namespace lumis
