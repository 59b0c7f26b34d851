// How much of light k reaches a point past the virtual objects: 1 lit … 0 in its umbra.
// u_light_shadow[k] is 1 + the index of light k's shadow map, 0 when it casts none (0 is also
// what an unset uniform reads, so a program nobody gives shadows draws none).
//
// The maps are tiles of one depth atlas (ShadowMaps, lumis/scene/nodes/shadow_maps.hpp): GLSL 1.20
// indexes sampler arrays by constants only, uniform arrays by anything. The atlas is read raw
// (a sampler2D, compare mode off) because PCSS needs the blockers' depths, and compare mode is
// the texture's state: one texture cannot be both. The compares are done here, 2×2 bilinear.
uniform float u_light_shadow[LUMIS_MAX_LIGHTS];

#if defined(SHADOWS) && defined(LUMIS_FRAGMENT)
uniform sampler2D u_shadow_atlas;                  // kShadowMapTextureUnit, NEAREST, depth in .r
uniform mat4 u_shadow_matrix[LUMIS_MAX_SHADOWS];   // world → atlas (u, v, window depth, w)
uniform vec4 u_shadow_tile[LUMIS_MAX_SHADOWS];     // the map's atlas uv rectangle (u0, v0, u1, v1)
uniform vec4 u_shadow_depth[LUMIS_MAX_SHADOWS];    // near, far (m along the axis), 1 perspective / 0 ortho,
                                                   // metres per atlas uv (per metre of depth: perspective)
uniform float u_shadow_source[LUMIS_MAX_SHADOWS];  // tanθ (ortho) or the light's radius R in m (perspective)
uniform float u_shadow_texel;                      // 1 / the atlas' side in texels

const int kShadowSearchTaps = 8;  // the blocker search
const int kShadowFilterTaps = 16; // the filter, each a 2×2 bilinear compare

// Point i of a count-point Vogel spiral: spread evenly over the unit disc, at radius √((i + ½)/n).
// Computed, not a constant array: llvmpipe reads a constant array indexed in a loop slowly (a
// frame with one map took 290–400 ms against 215 ms computed, 1280×720).
vec2 shadowDiscTap(int i, float count)
{
    float t = float(i) + 0.5;
    float a = t * 2.39996323; // the golden angle
    return sqrt(t / count) * vec2(cos(a), sin(a));
}

// Metres along the light's axis of a window depth z.
float shadowDistance(vec4 depth, float z)
{
    if (depth.z < 0.5)
        return mix(depth.x, depth.y, z);
    float ndc = 2.0 * z - 1.0;
    return 2.0 * depth.x * depth.y / (depth.y + depth.x - ndc * (depth.y - depth.x));
}

// dz/dd: window depth per metre at distance d (ortho 1/(f − n); perspective n·f/(d²(f − n))).
// The compares shift the receiver's depth by a few millimetres: linear in d is close enough, and
// no tap converts what it reads.
float shadowDepthPerMetre(vec4 depth, float d)
{
    return depth.z < 0.5 ? 1.0 / (depth.y - depth.x) : depth.x * depth.y / (d * d * (depth.y - depth.x));
}

// The penumbra half-width (m, on the receiver at distance d_r) behind a blocker at d_b.
float shadowPenumbra(vec4 depth, float source, float d_r, float d_b)
{
    return depth.z < 0.5 ? (d_r - d_b) * source : source * (d_r - d_b) / max(d_b, 1e-4);
}

// Fraction of the 2×2 texels around uv that are no nearer to the light than z (window depth),
// bilinearly weighted: a compare of what the hardware does for sampler2DShadow.
float shadowLitBilinear(vec2 uv, float z)
{
    vec2 t = uv / u_shadow_texel - 0.5;
    vec2 f = fract(t);
    vec2 base = (floor(t) + 0.5) * u_shadow_texel;
    float a = step(z, texture2D(u_shadow_atlas, base).r);
    float b = step(z, texture2D(u_shadow_atlas, base + vec2(u_shadow_texel, 0.0)).r);
    float c = step(z, texture2D(u_shadow_atlas, base + vec2(0.0, u_shadow_texel)).r);
    float d = step(z, texture2D(u_shadow_atlas, base + vec2(u_shadow_texel, u_shadow_texel)).r);
    return mix(mix(a, b, f.x), mix(c, d, f.x), f.y);
}

// PCSS: find the blockers within the footprint the light's disc gives, their mean distance gives
// the penumbra's width, filter the compares over it (at least one texel, inside the tile).
float lightVisibility(int k, vec3 p)
{
    int m = int(u_light_shadow[k] + 0.5) - 1;
    if (m < 0)
        return 1.0;
    vec4 c = u_shadow_matrix[m] * vec4(p, 1.0);
    if (c.w <= 0.0)
        return 1.0;
    c.xyz /= c.w;
    vec4 tile = u_shadow_tile[m];
    // Outside the tile, or nearer to the light than every caster: no caster can shadow it.
    if (c.x < tile.x || c.y < tile.y || c.x > tile.z || c.y > tile.w || c.z <= 0.0)
        return 1.0;
    vec4 depth = u_shadow_depth[m];
    float source = u_shadow_source[m];
    float z_r = min(c.z, 1.0);
    float d_r = shadowDistance(depth, z_r);
    float metres_per_uv = depth.z < 0.5 ? depth.w : depth.w * d_r; // at the receiver
    float z_per_metre = shadowDepthPerMetre(depth, d_r);
    // Receiver bias: two texels, plus a 45° slope across each tap's offset (a caster's own lit
    // side must not shadow itself; a receiver that casts nothing is never in the map).
    float bias = 2.0 * u_shadow_texel * metres_per_uv;
    vec2 lo = tile.xy + 1.5 * u_shadow_texel, hi = tile.zw - 1.5 * u_shadow_texel;
    float max_radius = 0.5 * (tile.z - tile.x);

    // 1. Blockers: nearer than the receiver, within the cone from p to the light's disc.
    float search = clamp(shadowPenumbra(depth, source, d_r, depth.x) / metres_per_uv, u_shadow_texel, max_radius);
    float blockers = 0.0, blocker_z = 0.0;
    for (int i = 0; i < kShadowSearchTaps; ++i) {
        vec2 o = shadowDiscTap(i, float(kShadowSearchTaps)) * search;
        float stored = texture2D(u_shadow_atlas, clamp(c.xy + o, lo, hi)).r;
        float b = step(stored, z_r - z_per_metre * (bias + length(o) * metres_per_uv));
        blockers += b;
        blocker_z += b * stored;
    }
    if (blockers < 0.5)
        return 1.0; // most pixels: nothing between them and the light

    // 2. The penumbra from the mean blocker; 3. the filtered compares over it.
    float width = shadowPenumbra(depth, source, d_r, shadowDistance(depth, blocker_z / blockers));
    float radius = clamp(width / metres_per_uv, u_shadow_texel, max_radius);
    float lit = 0.0;
    for (int i = 0; i < kShadowFilterTaps; ++i) {
        vec2 o = shadowDiscTap(i, float(kShadowFilterTaps)) * radius;
        lit += shadowLitBilinear(clamp(c.xy + o, lo, hi), z_r - z_per_metre * (bias + length(o) * metres_per_uv));
    }
    return lit / float(kShadowFilterTaps);
}
#elif defined(LUMIS_FRAGMENT)
float lightVisibility(int k, vec3 p) { return 1.0; }
#endif
