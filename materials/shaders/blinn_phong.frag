// Blinn-Phong: Lambertian diffuse plus the energy-normalised lobe (s + 8)/(8π) (n·h)^s per light.
#include "common.glsl"

uniform vec3 u_albedo;
uniform vec3 u_specular;
uniform float u_shininess;

void main()
{
    vec3 n = surfaceNormal();
    vec3 albedo = baseColor(u_albedo);
    vec3 v = viewDirection();
    vec3 radiance = albedo / PI * fragmentDiffuseLight(n);
    for (int k = 0; k < LUMIS_MAX_LIGHTS; ++k) {
        if (k >= u_light_count)
            break;
        vec3 l = lightDirectionAt(k, v_world_position);
        float nl = max(dot(n, l), 0.0);
        vec3 h = normalize(l + v);
        float lobe = (u_shininess + 8.0) / (8.0 * PI) * pow(max(dot(n, h), 0.0), u_shininess);
        radiance += u_specular * lobe * lightIrradianceAt(k, v_world_position) * nl * lightVisibility(k, v_world_position);
    }
    // The glossy environment: the prefiltered level whose GGX lobe matches the exponent
    // (docs/environment.md: r = (2 / (s + 2))^(1/4)).
    float roughness = pow(2.0 / (u_shininess + 2.0), 0.25);
    radiance += imageBasedLight(n, v, 1.5, roughness);
    gl_FragColor = outputColor(radiance, 1.0);
}
