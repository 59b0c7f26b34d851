// Ashikhmin–Shirley (2000) anisotropic BRDF: exponent nu along the tangent, nv along the
// bitangent, Schlick Fresnel on the specular and the matching coupled diffuse term.
#include "common.glsl"

uniform vec3 u_albedo;   // Rd
uniform vec3 u_specular; // Rs
uniform float u_nu;
uniform float u_nv;

void main()
{
    vec3 n = surfaceNormal();
    vec3 albedo = baseColor(u_albedo);
    vec3 v = viewDirection();
    vec3 t = normalize(v_world_tangent.xyz - n * dot(n, v_world_tangent.xyz));
    vec3 b = cross(n, t) * v_world_tangent.w;
    float nv = max(dot(n, v), 1e-4);
    vec3 radiance = u_ambient_strength * albedo / PI * shIrradiance(n);
    for (int k = 0; k < LUMIS_MAX_LIGHTS; ++k) {
        if (k >= u_light_count)
            break;
        vec3 l = lightDirectionAt(k, v_world_position);
        float nl = dot(n, l);
        if (nl <= 0.0)
            continue;
        vec3 h = normalize(l + v);
        float nh = max(dot(n, h), 1e-4);
        float hk = max(dot(h, v), 1e-4);
        float ht = dot(h, t), hb = dot(h, b);
        float exponent = (u_nu * ht * ht + u_nv * hb * hb) / max(1.0 - nh * nh, 1e-6);
        vec3 fresnel = u_specular + (1.0 - u_specular) * pow(1.0 - hk, 5.0);
        vec3 specular = sqrt((u_nu + 1.0) * (u_nv + 1.0)) / (8.0 * PI) * pow(nh, exponent) /
                        (hk * max(nl, nv)) * fresnel;
        vec3 diffuse = 28.0 * albedo / (23.0 * PI) * (1.0 - u_specular) * (1.0 - pow(1.0 - 0.5 * nl, 5.0)) *
                       (1.0 - pow(1.0 - 0.5 * nv, 5.0));
        radiance += (diffuse + specular) * lightIrradianceAt(k, v_world_position) * nl * lightVisibility(k, v_world_position);
    }
    radiance += imageBasedLight(n, v, 1.5, pow(2.0 / (sqrt(u_nu * u_nv) + 2.0), 0.25));
    gl_FragColor = outputColor(radiance, 1.0);
}
