// Uniforms and functions every lumis material shares: the estimated lights, the SH ambient, the
// environment cube map, shadows and exposure. World frame: Z up (docs/conventions.md).
// The names, types and array sizes of what the SDK sets are in
// lumis/scene/materials/shader_interface.hpp; its limits arrive as #defines that material_program
// prepends (LUMIS_MAX_LIGHTS, LUMIS_SH_COEFFICIENTS, LUMIS_SHADOW_TEXTURE_UNIT), never repeated here.
#define PI 3.14159265358979

uniform mat4 osg_ViewMatrixInverse;

uniform vec3 u_sh[LUMIS_SH_COEFFICIENTS];    // ambient radiance SH, the documented order
uniform float u_ambient_strength;
uniform float u_exposure;

uniform samplerCube u_environment;           // radiance cube + prefiltered mips (kEnvironmentTextureUnit)
uniform float u_environment_max_lod;
uniform sampler2D u_local_sample;            // the AR image around the object (IBL_LOCAL, kLocalSampleTextureUnit)

// World direction → cube-map lookup vector: cube = (x, z, −y)_world.
vec3 worldToCube(vec3 d) { return vec3(d.x, d.z, -d.y); }

// Ramamoorthi–Hanrahan irradiance from radiance SH: E(n) = Σ Â_l L_lm Y_lm(n).
vec3 shIrradiance(vec3 n)
{
    const float a0 = PI, a1 = 2.0 * PI / 3.0, a2 = PI / 4.0;
    vec3 e = a0 * 0.282095 * u_sh[0];
    e += a1 * 0.488603 * (u_sh[1] * n.y + u_sh[2] * n.z + u_sh[3] * n.x);
    e += a2 * (1.092548 * (u_sh[4] * n.x * n.y + u_sh[5] * n.y * n.z + u_sh[7] * n.x * n.z) +
               0.315392 * u_sh[6] * (3.0 * n.z * n.z - 1.0) + 0.546274 * u_sh[8] * (n.x * n.x - n.y * n.y));
    return max(e, vec3(0.0));
}

// Radiance from SH in direction d: L(d) = Σ L_lm Y_lm(d).
vec3 shRadiance(vec3 d)
{
    vec3 l = 0.282095 * u_sh[0];
    l += 0.488603 * (u_sh[1] * d.y + u_sh[2] * d.z + u_sh[3] * d.x);
    l += 1.092548 * (u_sh[4] * d.x * d.y + u_sh[5] * d.y * d.z + u_sh[7] * d.x * d.z) +
         0.315392 * u_sh[6] * (3.0 * d.z * d.z - 1.0) + 0.546274 * u_sh[8] * (d.x * d.x - d.y * d.y);
    return l;
}

#include "lights.glsl"
#include "shadows.glsl"
#include "occlusion.glsl"

// Diffuse light arriving at a surface at p, in two parts so that per-vertex lighting can still
// take shadows per fragment: what the lights with a shadow map bring, and everything else (the
// other lights and the SH ambient, occluded).
void diffuseLight(vec3 n, vec3 p, out vec3 shadowed, out vec3 unshadowed)
{
    shadowed = vec3(0.0);
    unshadowed = u_ambient_strength * ambientIrradiance(p, n);
    for (int k = 0; k < LUMIS_MAX_LIGHTS; ++k) {
        if (k >= u_light_count)
            break;
        vec3 e = lightIrradianceAt(k, p) * max(dot(n, lightDirectionAt(k, p)), 0.0);
        if (u_light_shadow[k] > 0.5)
            shadowed += e;
        else
            unshadowed += e;
    }
}

#ifdef LUMIS_FRAGMENT
uniform sampler2D u_normal_map;             // kNormalMapTextureUnit (a flat normal when the model has none)
uniform float u_normal_map_strength;
uniform float u_ibl_strength;
uniform vec3 u_camera_position;
varying vec3 v_world_position;
varying vec3 v_world_normal;
varying vec4 v_world_tangent;
varying vec2 v_uv;
#ifdef PER_VERTEX_LIGHTING
varying vec3 v_light_shadowed;
varying vec3 v_light_unshadowed;
#endif

// The shading normal: the interpolated normal, bent by the normal map in the object's tangent
// frame (turned to world space by the vertex shader), facing the viewer on back faces.
vec3 surfaceNormal()
{
    vec3 n = normalize(v_world_normal);
    if (!gl_FrontFacing)
        n = -n;
#ifdef NORMAL_MAP
    vec3 t = normalize(v_world_tangent.xyz - n * dot(n, v_world_tangent.xyz));
    vec3 b = cross(n, t) * v_world_tangent.w;
    vec3 m = texture2D(u_normal_map, v_uv).xyz * 2.0 - 1.0;
    m.xy *= u_normal_map_strength;
    n = normalize(mat3(t, b, n) * m);
#endif
    return n;
}

#ifdef BASE_COLOR_MAP
uniform sampler2D u_base_color_map;         // kBaseColorTextureUnit: sRGB texels, linear when sampled (white when unset)
#endif

// The surface's diffuse colour: the material's albedo, times the base colour map's texel with
// BASE_COLOR_MAP (a node's texture slot, or the glTF model's own base colour texture).
vec3 baseColor(vec3 albedo)
{
#ifdef BASE_COLOR_MAP
    return albedo * texture2D(u_base_color_map, v_uv).rgb;
#else
    return albedo;
#endif
}

vec3 viewDirection() { return normalize(u_camera_position - v_world_position); }

// The visibility of the lights that cast shadows, weighted by their strength (1 without any): what
// a sum over them (per-vertex lighting, the shadow catcher) is multiplied by.
float mappedLightsVisibility(vec3 p)
{
    float weight = 0.0, visible = 0.0;
    for (int k = 0; k < LUMIS_MAX_LIGHTS; ++k) {
        if (k >= u_light_count)
            break;
        if (u_light_shadow[k] < 0.5)
            continue;
        float w = dot(lightIrradianceAt(k, p), vec3(0.2126, 0.7152, 0.0722));
        weight += w;
        visible += w * lightVisibility(k, p);
    }
    return weight > 0.0 ? visible / weight : 1.0;
}

// Diffuse irradiance at this fragment (per vertex or per fragment), shadows applied.
vec3 fragmentDiffuseLight(vec3 n)
{
    vec3 p = v_world_position;
#ifdef PER_VERTEX_LIGHTING
    return v_light_unshadowed + v_light_shadowed * mappedLightsVisibility(p);
#else
    vec3 e = u_ambient_strength * ambientIrradiance(p, n);
    for (int k = 0; k < LUMIS_MAX_LIGHTS; ++k) {
        if (k >= u_light_count)
            break;
        float nl = max(dot(n, lightDirectionAt(k, p)), 0.0);
        if (nl > 0.0)
            e += lightIrradianceAt(k, p) * nl * lightVisibility(k, p);
    }
    return e;
#endif
}

// Environment radiance arriving from world direction d, blurred to roughness (0 … 1).
vec3 environment(vec3 d, float roughness)
{
#ifdef IBL_LOCAL
    // The local sample is the AR image around the object: looked up as a sphere map of the
    // directions in front of the camera (an approximation, as in the thesis' local IBL).
    return texture2D(u_local_sample, vec2(0.5 + 0.5 * d.x, 0.5 - 0.5 * d.z)).rgb;
#else
    return textureCubeLod(u_environment, worldToCube(d), roughness * u_environment_max_lod).rgb;
#endif
}

float schlick(float f0, float cos_theta) { return f0 + (1.0 - f0) * pow(1.0 - clamp(cos_theta, 0.0, 1.0), 5.0); }

// The image-based term a material adds for the IBL mode it was built with.
vec3 imageBasedLight(vec3 n, vec3 v, float ior, float roughness)
{
    vec3 r = reflect(-v, n);
    float f0 = pow((ior - 1.0) / (ior + 1.0), 2.0);
#if defined(IBL_FRESNEL)
    vec3 t = refract(-v, n, 1.0 / ior);
    vec3 refracted = dot(t, t) > 0.0 ? environment(t, roughness) : environment(r, roughness);
    return u_ibl_strength * mix(refracted, environment(r, roughness), schlick(f0, dot(n, v)));
#elif defined(IBL_REFRACTION)
    vec3 t = refract(-v, n, 1.0 / ior);
    return u_ibl_strength * (dot(t, t) > 0.0 ? environment(t, roughness) : environment(r, roughness));
#elif defined(IBL_REFLECTION)
    return u_ibl_strength * schlick(f0, dot(n, v)) * environment(r, roughness);
#else
    return vec3(0.0);
#endif
}
#endif

// Linear radiance → what the framebuffer stores: exposed and sRGB-encoded for 8-bit targets, or
// exposed linear radiance (unclamped) when u_linear_output is set (float targets, the compositor).
uniform bool u_linear_output;

vec4 outputColor(vec3 radiance, float alpha)
{
    if (u_linear_output)
        return vec4(max(radiance * u_exposure, vec3(0.0)), alpha);
    vec3 c = clamp(radiance * u_exposure, 0.0, 1.0);
    vec3 srgb = mix(12.92 * c, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
    return vec4(srgb, alpha);
}
