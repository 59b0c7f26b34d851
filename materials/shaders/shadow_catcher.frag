// Shadow catcher: the real surface under the virtual objects, seen only through what they change.
//
// Default: invisible except for the shadows, black with the shadow's opacity as alpha, so that
// blending darkens the video behind it (on-screen overlays).
//
// COMPOSITE (the one-pass AR frame, ArCompositor, docs/rendering.md): drawn over the camera frame
// already in the colour buffer, blended, alpha kept. It outputs the change the objects make to the
// light the real surface receives, from every light with its visibility and the SH ambient with
// the objects' occlusion:
//   E_un = Σ E_k(p)·max(n·l_k,0) + E_sh,   E_oc = Σ E_k(p)·max(n·l_k,0)·vis_k + E_sh,occluded.
// - ratio (Debevec's differential rendering in ratio form), multiplied in: E_oc / E_un. The
//   surface's albedo and the camera's exposure cancel; the ambient share of the model is kept.
// - differential, added: −ρ/π · (E_un − E_oc), the camera's radiance less what the surface of
//   albedo ρ no longer reflects (right when ρ and the exposure are known, and when the
//   panorama's ambient is not what the floor receives). ArCompositor clamps the sum at 0.
#include "common.glsl"

uniform float u_shadow_opacity;
#ifdef COMPOSITE
uniform vec3 u_albedo;
uniform bool u_differential;
#endif

void main()
{
#ifdef COMPOSITE
    vec3 p = v_world_position;
    vec3 n = normalize(v_world_normal);
    if (!gl_FrontFacing)
        n = -n;
    vec3 e_un = u_ambient_strength * shIrradiance(n);
    vec3 e_oc = u_ambient_strength * ambientIrradiance(p, n);
    for (int k = 0; k < LUMIS_MAX_LIGHTS; ++k) {
        if (k >= u_light_count)
            break;
        float nl = max(dot(n, lightDirectionAt(k, p)), 0.0);
        if (nl <= 0.0)
            continue;
        vec3 e = lightIrradianceAt(k, p) * nl;
        e_un += e;
        e_oc += e * lightVisibility(k, p);
    }
    vec3 change = u_shadow_opacity * max(e_un - e_oc, vec3(0.0)); // exactly 0 where nothing is in the way
    if (u_differential)
        gl_FragColor = vec4(-u_albedo / PI * change, 1.0);
    else
        gl_FragColor = vec4(vec3(1.0) - change / max(e_un, vec3(1e-12)), 1.0);
#else
    gl_FragColor = vec4(0.0, 0.0, 0.0, u_shadow_opacity * (1.0 - mappedLightsVisibility(v_world_position)));
#endif
}
