// The estimated (and virtual) lights as the materials see them, at a point of the world.
// The per-light uniforms come from LightRig (shader_interface.hpp). Every material asks for a
// light through these two functions, so how a light is modelled (a direction, a position) is
// decided here alone.
uniform int u_light_count;
uniform vec3 u_light_direction[LUMIS_MAX_LIGHTS]; // world, from the scene towards the light
uniform vec3 u_light_irradiance[LUMIS_MAX_LIGHTS]; // colour × irradiance (∫ L dω)

// Unit vector from the world point p towards light k.
vec3 lightDirectionAt(int k, vec3 p) { return u_light_direction[k]; }

// Colour × irradiance light k brings to a surface at p that faces it.
vec3 lightIrradianceAt(int k, vec3 p) { return u_light_irradiance[k]; }
