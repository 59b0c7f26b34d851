// Transparent dielectric: Snell's law into the object (one interface), total internal reflection
// where refract() has no solution, Schlick's Fresnel between the refracted and reflected light.
#include "common.glsl"

uniform float u_ior;
uniform vec3 u_tint;

void main()
{
    vec3 n = surfaceNormal();
    vec3 v = viewDirection();
    // Entering (front face): η = 1/ior; leaving (back face, normal flipped): η = ior.
    float eta = gl_FrontFacing ? 1.0 / u_ior : u_ior;
    vec3 r = reflect(-v, n);
    vec3 t = refract(-v, n, eta);
    float f0 = pow((u_ior - 1.0) / (u_ior + 1.0), 2.0);
    float f = dot(t, t) > 0.0 ? schlick(f0, dot(n, v)) : 1.0; // total internal reflection
    vec3 refracted = dot(t, t) > 0.0 ? u_tint * environment(t, 0.0) : vec3(0.0);
    vec3 radiance = (1.0 - f) * refracted + f * environment(r, 0.0);
    gl_FragColor = outputColor(radiance, 1.0);
}
