// How much of light k reaches a point past the virtual objects: 1 lit … 0 in its umbra.
// u_light_shadow[k] is 1 + the index of light k's shadow map, 0 when it casts none (0 is also
// what an unset uniform reads, so a program nobody gives shadows draws none).
uniform float u_light_shadow[LUMIS_MAX_LIGHTS];

#ifdef SHADOWS
uniform sampler2DShadow shadowTexture0;      // kShadowMapTextureUnit
uniform float u_shadow_softness;  // 0 hard … 1 soft: widens the PCF kernel
varying vec4 v_shadow_coordinates;

#ifdef LUMIS_VERTEX
void computeShadowCoordinates(vec4 eye)
{
    // VDSM (NO_SHADERS) sets the light's projection as eye-linear texgen planes on its base
    // texture unit, kShadowMapTextureUnit (lumis/scene/materials/shader_interface.hpp), defined here by
    // material_program as LUMIS_SHADOW_TEXTURE_UNIT.
    v_shadow_coordinates = vec4(dot(eye, gl_EyePlaneS[LUMIS_SHADOW_TEXTURE_UNIT]),
                                dot(eye, gl_EyePlaneT[LUMIS_SHADOW_TEXTURE_UNIT]),
                                dot(eye, gl_EyePlaneR[LUMIS_SHADOW_TEXTURE_UNIT]),
                                dot(eye, gl_EyePlaneQ[LUMIS_SHADOW_TEXTURE_UNIT]));
}
#endif

#ifdef LUMIS_FRAGMENT
// Percentage-closer filtering; the kernel grows with the light's angular size.
float shadowFactor()
{
    vec4 c = v_shadow_coordinates;
    if (c.w <= 0.0)
        return 1.0;
    c.z -= 0.0015 * c.w; // depth bias: no self-shadowing acne on lit curved surfaces
    float radius = mix(0.5, 4.0, clamp(u_shadow_softness, 0.0, 1.0)) / 2048.0 * c.w;
    float lit = 0.0;
    for (int i = -2; i <= 2; ++i)
        for (int j = -2; j <= 2; ++j)
            lit += shadow2DProj(shadowTexture0, c + vec4(float(i) * radius, float(j) * radius, 0.0, 0.0)).r;
    return lit / 25.0;
}

float lightVisibility(int k, vec3 p) { return u_light_shadow[k] > 0.5 ? shadowFactor() : 1.0; }
#endif
#else
#ifdef LUMIS_FRAGMENT
float lightVisibility(int k, vec3 p) { return 1.0; }
#endif
#endif
