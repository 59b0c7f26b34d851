#pragma once
// The one description of what the SDK and the GLSL of materials/shaders/ share: vertex attribute
// locations, texture units with their sampler names, the name of every uniform the SDK sets, and
// the limits the shaders size their arrays by. The limits and the shadow unit reach the shaders
// as #defines that material_program prepends (kShaderConstants), so no shader repeats a number;
// tests/scene/test_shader_interface.cpp checks every shader against this file.
// Plain constants only, no OSG: anything may include it.
namespace lumis {

// ---- Limits (GLSL: the LUMIS_* name of kShaderConstants below)
inline constexpr int kMaxLights = 8;            // LUMIS_MAX_LIGHTS: the u_light_* arrays, LightRig's slots
inline constexpr int kShCoefficientCount = 9;   // LUMIS_SH_COEFFICIENTS: u_sh, order-2 SH (docs/environment.md order)
inline constexpr int kMaxShadowMaps = 4;        // LUMIS_MAX_SHADOWS: the u_shadow_* arrays, ShadowMaps' tiles
// LUMIS_MIN_LIGHT_DISTANCE_MM: lights.glsl's near clamp, in millimetres (the #defines are integers):
// a point nearer a positioned light than this is lit as if at this distance, so 1/d² stays finite
// as a surface passes through a lamp.
inline constexpr int kMinLightDistanceMm = 100;
inline constexpr int kMaxOccluders = 16;        // LUMIS_MAX_OCCLUDERS: the u_occluder* arrays (ambient occlusion spheres)

// ---- Vertex attributes OSG has no fixed slot for (position, normal, colour and uv have theirs)
inline constexpr unsigned kTangentAttribute = 6;                  // vec4: xyz tangent, w handedness (±1)
inline constexpr const char* kTangentAttributeName = "a_tangent"; // bound to kTangentAttribute by buildProgram

// ---- Texture units and their samplers (docs/materials.md, "The shader interface"). No two
// samplers of one program share a unit; whoever binds a texture sets its sampler to the unit.
inline constexpr unsigned kBaseColorTextureUnit = 0;         // glTF base colour (sRGB)
inline constexpr unsigned kShadowMapTextureUnit = 1;         // ShadowMaps' depth atlas (one tile per shadowed light)
inline constexpr unsigned kNormalMapTextureUnit = 2;         // glTF tangent-space normal map (linear)
inline constexpr unsigned kMetallicRoughnessTextureUnit = 3; // glTF metallic (B) roughness (G)
inline constexpr unsigned kEnvironmentTextureUnit = 4;       // environment cube + prefiltered mips
inline constexpr unsigned kLocalSampleTextureUnit = 5;       // the object's local sample (IBL_LOCAL)
inline constexpr unsigned kVideoBackgroundTextureUnit = 0;   // the camera frame (VideoBackground's own program)

inline constexpr const char* kBaseColorSampler = "u_base_color_map";                // glTF loader; applyParameters (white)
inline constexpr const char* kShadowMapSampler = "u_shadow_atlas";                  // ShadowMaps: raw depths, compares in shadows.glsl
inline constexpr const char* kNormalMapSampler = "u_normal_map";                    // glTF loader; applyParameters (flat)
inline constexpr const char* kMetallicRoughnessSampler = "u_metallic_roughness_map"; // glTF loader
inline constexpr const char* kEnvironmentSampler = "u_environment";                 // EnvironmentProbe
inline constexpr const char* kLocalSampleSampler = "u_local_sample";                // LocalProbe
inline constexpr const char* kVideoSampler = "u_video";                             // VideoBackground

// ---- Uniforms the SDK sets (besides the samplers), with who sets them
inline constexpr const char* kLightCountUniform = "u_light_count";           // LightRig: int, lights in use
inline constexpr const char* kLightDirectionUniform = "u_light_direction";   // LightRig: vec3[kMaxLights], world, towards the light
inline constexpr const char* kLightIrradianceUniform = "u_light_irradiance"; // LightRig: vec3[kMaxLights], colour × ∫ L dω
                                                                            //   (a positioned light: its intensity I, E at 1 m)
inline constexpr const char* kLightPositionUniform = "u_light_position";     // LightRig: vec4[kMaxLights], world: w 1 a light at xyz, w 0 directional
inline constexpr const char* kLightAngularRadiusUniform = "u_light_angular_radius"; // LightRig: float[kMaxLights], radians, seen from the panorama
inline constexpr const char* kLightShadowUniform = "u_light_shadow";         // LightRig: float[kMaxLights], 1 + shadow map index, 0 none
inline constexpr const char* kShadowMatrixUniform = "u_shadow_matrix";     // ShadowMaps: mat4[kMaxShadowMaps], world → atlas (u, v, depth)
inline constexpr const char* kShadowTileUniform = "u_shadow_tile";         // ShadowMaps: vec4[kMaxShadowMaps], the tile's atlas uv rectangle
inline constexpr const char* kShadowDepthUniform = "u_shadow_depth";       // ShadowMaps: vec4[kMaxShadowMaps], near, far (m), perspective, m per uv
inline constexpr const char* kShadowSourceUniform = "u_shadow_source";     // ShadowMaps: float[kMaxShadowMaps], tanθ (ortho) or radius R (m)
inline constexpr const char* kShadowTexelUniform = "u_shadow_texel";       // ShadowMaps: float, 1 / atlas size
inline constexpr const char* kShUniform = "u_sh";                            // LightRig: vec3[kShCoefficientCount], ambient radiance
inline constexpr const char* kShadowSoftnessUniform = "u_shadow_softness";   // LightRig: float, 0 hard … 1 soft
inline constexpr const char* kEnvironmentMaxLodUniform = "u_environment_max_lod"; // EnvironmentProbe: float, last mip level
inline constexpr const char* kCameraPositionUniform = "u_camera_position";   // LiveArScene (or the caller): vec3, world
inline constexpr const char* kOccluderCountUniform = "u_occluder_count";     // LiveArScene: int, spheres in use
inline constexpr const char* kOccluderUniform = "u_occluder";                // LiveArScene: vec4[kMaxOccluders], world centre, radius
inline constexpr const char* kOccluderAlbedoUniform = "u_occluder_albedo";   // LiveArScene: float[kMaxOccluders], mean albedo
inline constexpr const char* kLinearOutputUniform = "u_linear_output";       // LiveArScene: bool, linear float output
inline constexpr const char* kBaseColorUniform = "u_base_color";             // glTF loader: vec4, linear
inline constexpr const char* kMetallicUniform = "u_metallic";                // glTF loader: float
inline constexpr const char* kRoughnessUniform = "u_roughness";              // glTF loader: float
inline constexpr const char* kViewMatrixInverseUniform = "osg_ViewMatrixInverse"; // OSG itself: mat4
// A material parameter `name` (materials/*.json) is the uniform kParameterUniformPrefix + name.
inline constexpr const char* kParameterUniformPrefix = "u_";

// ---- The same, as tables (for material_program, the checks and tools)

// A #define every material shader gets: `#define glsl_name value`. A limit is a count shaders
// size arrays and loops by, which no shader may write as a number.
struct ShaderConstant {
    const char* glsl_name;
    int value;
    bool limit;
};
inline constexpr ShaderConstant kShaderConstants[] = {
    {"LUMIS_MAX_LIGHTS", kMaxLights, true},
    {"LUMIS_SH_COEFFICIENTS", kShCoefficientCount, true},
    {"LUMIS_MAX_SHADOWS", kMaxShadowMaps, true},
    {"LUMIS_MAX_OCCLUDERS", kMaxOccluders, true},
    {"LUMIS_SHADOW_TEXTURE_UNIT", static_cast<int>(kShadowMapTextureUnit), false},
    {"LUMIS_MIN_LIGHT_DISTANCE_MM", kMinLightDistanceMm, false},
};

struct ShaderAttribute {
    const char* name;
    unsigned location;
    const char* glsl_type;
};
inline constexpr ShaderAttribute kShaderAttributes[] = {
    {kTangentAttributeName, kTangentAttribute, "vec4"},
};

struct ShaderSampler {
    const char* name;
    unsigned unit;
    const char* glsl_type;
};
inline constexpr ShaderSampler kShaderSamplers[] = {
    {kBaseColorSampler, kBaseColorTextureUnit, "sampler2D"},
    {kShadowMapSampler, kShadowMapTextureUnit, "sampler2D"},
    {kNormalMapSampler, kNormalMapTextureUnit, "sampler2D"},
    {kMetallicRoughnessSampler, kMetallicRoughnessTextureUnit, "sampler2D"},
    {kEnvironmentSampler, kEnvironmentTextureUnit, "samplerCube"},
    {kLocalSampleSampler, kLocalSampleTextureUnit, "sampler2D"},
    {kVideoSampler, kVideoBackgroundTextureUnit, "sampler2D"},
};

// The samplers a material's texture slot may name (materials/*.json "textures"): the surface
// maps. The others belong to the SDK (shadow, environment, local sample, video).
inline constexpr const char* kMaterialTextureSamplers[] = {kBaseColorSampler, kNormalMapSampler,
                                                           kMetallicRoughnessSampler};

// array_size: the glsl_name of the kShaderConstants entry a shader must size the array by, or
// nullptr for a single value.
struct ShaderUniform {
    const char* name;
    const char* glsl_type;
    const char* array_size;
};
inline constexpr ShaderUniform kShaderUniforms[] = {
    {kLightCountUniform, "int", nullptr},
    {kLightDirectionUniform, "vec3", "LUMIS_MAX_LIGHTS"},
    {kLightIrradianceUniform, "vec3", "LUMIS_MAX_LIGHTS"},
    {kLightPositionUniform, "vec4", "LUMIS_MAX_LIGHTS"},
    {kLightAngularRadiusUniform, "float", "LUMIS_MAX_LIGHTS"},
    {kLightShadowUniform, "float", "LUMIS_MAX_LIGHTS"},
    {kShadowMatrixUniform, "mat4", "LUMIS_MAX_SHADOWS"},
    {kShadowTileUniform, "vec4", "LUMIS_MAX_SHADOWS"},
    {kShadowDepthUniform, "vec4", "LUMIS_MAX_SHADOWS"},
    {kShadowSourceUniform, "float", "LUMIS_MAX_SHADOWS"},
    {kShadowTexelUniform, "float", nullptr},
    {kShUniform, "vec3", "LUMIS_SH_COEFFICIENTS"},
    {kShadowSoftnessUniform, "float", nullptr},
    {kEnvironmentMaxLodUniform, "float", nullptr},
    {kCameraPositionUniform, "vec3", nullptr},
    {kOccluderCountUniform, "int", nullptr},
    {kOccluderUniform, "vec4", "LUMIS_MAX_OCCLUDERS"},
    {kOccluderAlbedoUniform, "float", "LUMIS_MAX_OCCLUDERS"},
    {kLinearOutputUniform, "bool", nullptr},
    {kBaseColorUniform, "vec4", nullptr},
    {kMetallicUniform, "float", nullptr},
    {kRoughnessUniform, "float", nullptr},
    {kViewMatrixInverseUniform, "mat4", nullptr},
};

} // namespace lumis
