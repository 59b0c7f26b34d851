// Ambient occlusion by the virtual objects, each stood in for by its bounding sphere (LiveArScene
// sets them: u_occluder = centre, radius; u_occluder_albedo = its mean albedo). A sphere of
// radius r whose centre is at distance D from p, at angle θ from the normal, covers the
// cosine-weighted fraction F = (r/D)² cosθ of the hemisphere while it is wholly above the
// horizon (cosθ ≥ r/D); across the horizon F falls smoothly to 0 at cosθ = −r/D (value and slope
// match at the join). What it hides is the SH radiance from its direction, and what it sends
// back is its own ambient-lit radiance (a Lambertian sphere of its albedo).
// A sphere that contains p is the surface's own object: it does not occlude itself.
uniform int u_occluder_count;
uniform vec4 u_occluder[LUMIS_MAX_OCCLUDERS];
uniform float u_occluder_albedo[LUMIS_MAX_OCCLUDERS];

float sphereFormFactor(vec3 p, vec3 n, vec3 centre, float radius)
{
    vec3 d = centre - p;
    float dist = length(d);
    float s = radius / dist;
    float c = dot(n, d) / dist;
    if (c >= s)
        return s * s * c;
    if (c <= -s)
        return 0.0;
    return s * s * (c + s) * (c + s) / (4.0 * s);
}

// The SH ambient irradiance at p (normal n) less what the occluders hide, plus what they reflect.
vec3 ambientIrradiance(vec3 p, vec3 n)
{
    vec3 e = shIrradiance(n);
    float covered = 0.0;
    for (int i = 0; i < LUMIS_MAX_OCCLUDERS; ++i) {
        if (i >= u_occluder_count)
            break;
        vec3 centre = u_occluder[i].xyz;
        float radius = u_occluder[i].w;
        vec3 d = centre - p;
        if (dot(d, d) <= radius * radius * 1.0004)
            continue; // p is on or in this sphere: its own object
        float f = min(sphereFormFactor(p, n, centre, radius), 1.0 - covered);
        if (f <= 0.0)
            continue;
        covered += f;
        vec3 towards = normalize(d);
        vec3 reflected = u_occluder_albedo[i] / PI * shIrradiance(-towards);
        e -= PI * f * (shRadiance(towards) - reflected);
    }
    return max(e, vec3(0.0));
}
