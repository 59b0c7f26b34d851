#include <lumis/scene/nodes/detail/shadow_fit.hpp>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace lumis::detail {
namespace {

std::array<glm::dvec3, 8> corners(const WorldBox& b)
{
    std::array<glm::dvec3, 8> c;
    for (int i = 0; i < 8; ++i)
        c[static_cast<std::size_t>(i)] = {(i & 1) ? b.max.x : b.min.x, (i & 2) ? b.max.y : b.min.y, (i & 4) ? b.max.z : b.min.z};
    return c;
}

void checkCasters(const WorldBox& casters)
{
    if (!casters.valid)
        throw std::invalid_argument("shadow fit: the casters' box is empty (no shadow casters)");
    for (int i = 0; i < 3; ++i)
        if (!std::isfinite(casters.min[i]) || !std::isfinite(casters.max[i]) || casters.min[i] > casters.max[i])
            throw std::invalid_argument("shadow fit: the casters' box is not finite or has min > max");
}

// Where the ray origin + s·dir (s ≥ 0) has left the box through one of its far faces: the
// smallest exit parameter over the axes (a ray that never enters ends at its first far face,
// which is no later than its true exit). Infinite when dir is zero.
double exitParameter(const WorldBox& box, const glm::dvec3& origin, const glm::dvec3& dir)
{
    double exit = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 3; ++i) {
        if (std::abs(dir[i]) < 1e-12)
            continue;
        exit = std::min(exit, ((dir[i] > 0.0 ? box.max[i] : box.min[i]) - origin[i]) / dir[i]);
    }
    return exit;
}

// The half width (or tangent) grown so that two texels of the tile lie beyond it on each side.
double withTwoTexels(double half, int tile_texels)
{
    const double tile = std::max(tile_texels, 16);
    return half / (1.0 - 4.0 / tile);
}

glm::dvec3 upFor(const glm::dvec3& axis)
{
    return std::abs(axis.z) < 0.99 ? glm::dvec3(0.0, 0.0, 1.0) : glm::dvec3(0.0, 1.0, 0.0);
}

} // namespace

ShadowFit fitDirectional(const WorldBox& casters, const WorldBox& receivers, const ShadowLight& light, int tile_texels)
{
    checkCasters(casters);
    const glm::dvec3 l = light.direction;
    if (!(std::abs(glm::length(l) - 1.0) < 1e-3))
        throw std::invalid_argument("shadow fit: the light direction is not a unit vector (length " +
                                    std::to_string(glm::length(l)) + ")");
    // The light frame: x, y across the light, l towards it (eye z).
    const glm::dvec3 x = glm::normalize(glm::cross(upFor(l), l));
    const glm::dvec3 y = glm::cross(l, x);
    const glm::dvec3 c = 0.5 * (casters.min + casters.max);
    glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
    double deepest = std::numeric_limits<double>::infinity(); // lowest z (along l) a shadow reaches
    for (const glm::dvec3& p : corners(casters)) {
        const glm::dvec3 q(glm::dot(x, p - c), glm::dot(y, p - c), glm::dot(l, p - c));
        lo = glm::min(lo, q);
        hi = glm::max(hi, q);
        double reach = 0.0;
        if (receivers.valid)
            reach = std::max(0.0, exitParameter(receivers, p, -l));
        if (!std::isfinite(reach))
            reach = 0.0;
        deepest = std::min(deepest, q.z - reach);
    }
    const double top = hi.z;
    const double h = top - deepest; // from the casters' top to the deepest receiver within reach
    const double tan_theta = std::tan(std::clamp(light.angular_radius, 0.0, 1.2));
    ShadowFit fit;
    fit.perspective = false;
    fit.source = tan_theta;
    fit.penumbra_margin = h * tan_theta;
    const double half = withTwoTexels(std::max({0.5 * (hi.x - lo.x), 0.5 * (hi.y - lo.y), 1e-3}) + fit.penumbra_margin,
                                      tile_texels);
    fit.half_extent = half;
    const double pad = std::max(0.01, 0.01 * h);
    const glm::dvec3 eye = c + x * (0.5 * (lo.x + hi.x)) + y * (0.5 * (lo.y + hi.y)) + l * (top + pad);
    fit.view = glm::lookAt(eye, eye - l, y);
    fit.near_m = 0.0;
    fit.far_m = pad + h + pad;
    fit.projection = glm::ortho(-half, half, -half, half, fit.near_m, fit.far_m);
    return fit;
}

ShadowFit fitPositioned(const WorldBox& casters, const WorldBox& receivers, const ShadowLight& light, int tile_texels)
{
    checkCasters(casters);
    const glm::dvec3 x0 = light.position;
    const glm::dvec3 c = 0.5 * (casters.min + casters.max);
    const double distance = glm::length(c - x0);
    const glm::dvec3 axis = distance > 1e-6 ? (c - x0) / distance : glm::dvec3(0.0, 0.0, -1.0);
    ShadowFit fit;
    fit.perspective = true;
    fit.view = glm::lookAt(x0, x0 + axis, upFor(axis));
    double widest = 0.0, nearest = std::numeric_limits<double>::infinity(), farthest = 0.0;
    bool behind = false;
    for (const glm::dvec3& p : corners(casters)) {
        const glm::dvec3 q = glm::dvec3(fit.view * glm::dvec4(p, 1.0));
        const double depth = -q.z;
        if (depth < 1e-3) {
            behind = true;
            continue;
        }
        widest = std::max(widest, std::atan(std::hypot(q.x, q.y) / depth));
        nearest = std::min(nearest, depth);
        // Rays from the light through the corner end where they leave the receivers' box.
        double reach = 1.0;
        if (receivers.valid) {
            const double s = exitParameter(receivers, x0, p - x0);
            if (std::isfinite(s))
                reach = std::max(reach, s);
        }
        farthest = std::max(farthest, depth * reach);
    }
    fit.near_m = behind || !std::isfinite(nearest) ? 0.01 : std::max(0.9 * nearest, 0.01);
    const double tan_theta = std::tan(std::clamp(light.angular_radius, 0.0, 1.2));
    fit.source = (light.distance > 0.0 ? light.distance : std::max(distance, fit.near_m)) * tan_theta;
    fit.penumbra_margin = std::atan(fit.source / fit.near_m);
    const double half_angle = behind ? kMaxPerspectiveHalfAngle
                                     : std::min(widest + fit.penumbra_margin, kMaxPerspectiveHalfAngle);
    fit.half_extent = withTwoTexels(std::tan(half_angle), tile_texels);
    // Depth precision falls with far/near: 10⁴ keeps a 24-bit map's steps under 1 ‰ of the depth.
    fit.far_m = std::clamp(1.01 * std::max(farthest, fit.near_m * 1.01), fit.near_m * 1.02, fit.near_m * 1e4);
    fit.projection = glm::perspective(2.0 * std::atan(fit.half_extent), 1.0, fit.near_m, fit.far_m);
    return fit;
}

ShadowFit fitShadow(const WorldBox& casters, const WorldBox& receivers, const ShadowLight& light, int tile_texels)
{
    return light.positioned ? fitPositioned(casters, receivers, light, tile_texels)
                            : fitDirectional(casters, receivers, light, tile_texels);
}

} // namespace lumis::detail
