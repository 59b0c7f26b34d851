#include <editor/core/overlay_projection.hpp>

#include <glm/vec4.hpp>

#include <cmath>

namespace lumis::editor {

namespace {

constexpr int kClipPlanes = 5; // near, left, right, bottom, top (no far plane: overlays reach the horizon)

// Signed distance of a clip-space point to clip plane k (>= 0 inside), OpenGL's clip volume
// (−w ≤ x, y, z ≤ w) with the sides widened by the guard band.
double inside(const glm::dvec4& c, int k)
{
    const double side = 1.0 + 2.0 * kOverlayGuardBand;
    switch (k) {
    case 0: return c.z + c.w;
    case 1: return side * c.w + c.x;
    case 2: return side * c.w - c.x;
    case 3: return side * c.w + c.y;
    default: return side * c.w - c.y;
    }
}

glm::dvec4 toClip(const ViewCamera& camera, const glm::dvec3& world)
{
    return camera.projection * camera.view * glm::dvec4(world, 1.0);
}

std::optional<glm::dvec2> toPixel(const ViewCamera& camera, const glm::dvec4& c)
{
    if (!(c.w > 0.0))
        return std::nullopt;
    const glm::dvec2 pixel((c.x / c.w + 1.0) * 0.5 * camera.width, (1.0 - c.y / c.w) * 0.5 * camera.height);
    if (!std::isfinite(pixel.x) || !std::isfinite(pixel.y))
        return std::nullopt;
    return pixel;
}

} // namespace

std::optional<std::array<glm::dvec2, 2>> projectSegment(const ViewCamera& camera, const glm::dvec3& a, const glm::dvec3& b)
{
    const glm::dvec4 ca = toClip(camera, a), cb = toClip(camera, b);
    // Liang–Barsky in homogeneous coordinates: the part t ∈ [t0, t1] of a + t (b − a) inside every plane.
    double t0 = 0.0, t1 = 1.0;
    for (int k = 0; k < kClipPlanes; ++k) {
        const double da = inside(ca, k), db = inside(cb, k);
        if (!std::isfinite(da) || !std::isfinite(db))
            return std::nullopt;
        if (da < 0.0 && db < 0.0)
            return std::nullopt;
        if (da < 0.0)
            t0 = std::max(t0, da / (da - db));
        else if (db < 0.0)
            t1 = std::min(t1, da / (da - db));
        if (t0 > t1)
            return std::nullopt;
    }
    const auto p0 = toPixel(camera, ca + t0 * (cb - ca)), p1 = toPixel(camera, ca + t1 * (cb - ca));
    if (!p0 || !p1)
        return std::nullopt;
    return std::array<glm::dvec2, 2>{*p0, *p1};
}

std::vector<glm::dvec2> projectConvexPolygon(const ViewCamera& camera, const std::vector<glm::dvec3>& polygon)
{
    std::vector<glm::dvec4> clip;
    clip.reserve(polygon.size());
    for (const glm::dvec3& p : polygon)
        clip.push_back(toClip(camera, p));
    // Sutherland–Hodgman, one plane after another.
    for (int k = 0; k < kClipPlanes && !clip.empty(); ++k) {
        std::vector<glm::dvec4> kept;
        for (std::size_t i = 0; i < clip.size(); ++i) {
            const glm::dvec4& p = clip[i];
            const glm::dvec4& q = clip[(i + 1) % clip.size()];
            const double dp = inside(p, k), dq = inside(q, k);
            if (!std::isfinite(dp) || !std::isfinite(dq))
                return {};
            if (dp >= 0.0)
                kept.push_back(p);
            if ((dp >= 0.0) != (dq >= 0.0))
                kept.push_back(p + (dp / (dp - dq)) * (q - p));
        }
        clip = std::move(kept);
    }
    std::vector<glm::dvec2> pixels;
    if (clip.size() < 3)
        return pixels;
    pixels.reserve(clip.size());
    for (const glm::dvec4& c : clip) {
        const auto p = toPixel(camera, c);
        if (!p)
            return {};
        pixels.push_back(*p);
    }
    return pixels;
}

} // namespace lumis::editor
