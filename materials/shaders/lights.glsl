// The estimated (and virtual) lights as the materials see them, at a point of the world.
// The per-light uniforms come from LightRig (shader_interface.hpp). Every material asks for a
// light through these two functions, so how a light is modelled (a direction, a position) is
// decided here alone.
//
// Two kinds, told apart by u_light_position[k].w:
// - w = 0, directional: a distant light; u_light_direction[k] and u_light_irradiance[k] (E, as
//   at the panorama) hold everywhere.
// - w = 1, positioned: a lamp at u_light_position[k].xyz; u_light_irradiance[k] is its intensity
//   I (the irradiance at 1 m, I = E_panorama · d²), so E(p) = I / |x − p|², from the lamp's
//   direction at p. Nearer than LUMIS_MIN_LIGHT_DISTANCE_MM the distance is clamped (E at most
//   I / 0.1²): a surface passing through a lamp is bright, not infinite.
uniform int u_light_count;
uniform vec3 u_light_direction[LUMIS_MAX_LIGHTS];    // world, from the panorama (or the lit centre) towards the light
uniform vec3 u_light_irradiance[LUMIS_MAX_LIGHTS];   // colour × irradiance (∫ L dω); a positioned light: I
uniform vec4 u_light_position[LUMIS_MAX_LIGHTS];     // world: w = 1 a light at xyz, w = 0 directional
uniform float u_light_angular_radius[LUMIS_MAX_LIGHTS]; // radians, as seen from the panorama (the shadows' penumbra)

bool lightPositioned(int k) { return u_light_position[k].w > 0.5; }

// Unit vector from the world point p towards light k.
vec3 lightDirectionAt(int k, vec3 p)
{
    if (!lightPositioned(k))
        return u_light_direction[k];
    vec3 to_light = u_light_position[k].xyz - p;
    float d = length(to_light);
    return d > 0.0 ? to_light / d : u_light_direction[k]; // at the lamp itself: its panorama direction
}

// Colour × irradiance light k brings to a surface at p that faces it.
vec3 lightIrradianceAt(int k, vec3 p)
{
    if (!lightPositioned(k))
        return u_light_irradiance[k];
    vec3 to_light = u_light_position[k].xyz - p;
    float near = float(LUMIS_MIN_LIGHT_DISTANCE_MM) * 0.001;
    return u_light_irradiance[k] / max(dot(to_light, to_light), near * near);
}
