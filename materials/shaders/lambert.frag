// Lambert: ρ/π · E, with E from the estimated lights (shadowed) and the SH ambient.
#include "common.glsl"

uniform vec3 u_albedo;

void main()
{
    vec3 n = surfaceNormal();
    vec3 albedo = baseColor(u_albedo);
    vec3 radiance = albedo / PI * fragmentDiffuseLight(n) + imageBasedLight(n, viewDirection(), 1.5, 0.0);
    gl_FragColor = outputColor(radiance, 1.0);
}
