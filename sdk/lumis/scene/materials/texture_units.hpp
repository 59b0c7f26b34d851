#pragma once
// The one table of texture units (docs/materials.md, "Texture units"): the glTF loader binds its
// textures here, the nodes bind theirs, material_program sets every sampler uniform of the
// material shaders to these values, and the shaders get the shadow unit as a #define
// (LUMIS_SHADOW_TEXTURE_UNIT). No two samplers of one program share a unit.
namespace lumis {

inline constexpr unsigned kBaseColorTextureUnit = 0;         // glTF base colour (sRGB), u_base_color_map
inline constexpr unsigned kShadowMapTextureUnit = 1;         // the main light's depth map, shadowTexture0
inline constexpr unsigned kNormalMapTextureUnit = 2;         // glTF tangent-space normal map, u_normal_map
inline constexpr unsigned kMetallicRoughnessTextureUnit = 3; // glTF metallic (B) roughness (G), u_metallic_roughness_map
inline constexpr unsigned kEnvironmentTextureUnit = 4;       // environment cube + prefiltered mips, u_environment
inline constexpr unsigned kLocalSampleTextureUnit = 5;       // the object's local sample (IBL_LOCAL), u_local_sample
inline constexpr unsigned kVideoBackgroundTextureUnit = 0;   // the camera frame (its own program), u_video

} // namespace lumis
