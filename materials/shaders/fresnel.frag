// Dielectric with Schlick's Fresnel: the reflected environment weighted by F, the diffuse by 1 − F.
#include "common.glsl"

uniform vec3 u_albedo;
uniform float u_ior;
uniform float u_roughness;

void main()
{
    vec3 n = surfaceNormal();
    vec3 albedo = baseColor(u_albedo);
    vec3 v = viewDirection();
    float f0 = pow((u_ior - 1.0) / (u_ior + 1.0), 2.0);
    float f = schlick(f0, dot(n, v));
    vec3 reflected = environment(reflect(-v, n), u_roughness);
    vec3 radiance = (1.0 - f) * albedo / PI * fragmentDiffuseLight(n) + f * reflected;
    gl_FragColor = outputColor(radiance, 1.0);
}
