#include <lumis/core/spatial/ray_intersection.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace lumis {

std::optional<double> rayAabbDistance(const glm::dvec3& origin, const glm::dvec3& direction, const Aabb& box)
{
    double t_near = 0.0, t_far = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 3; ++i) {
        const double o = origin[i], d = direction[i];
        if (std::abs(d) < 1e-300) {
            if (o < box.min[i] || o > box.max[i])
                return std::nullopt;
            continue;
        }
        double t0 = (box.min[i] - o) / d, t1 = (box.max[i] - o) / d;
        if (t0 > t1)
            std::swap(t0, t1);
        t_near = std::max(t_near, t0);
        t_far = std::min(t_far, t1);
        if (t_near > t_far)
            return std::nullopt;
    }
    return t_near;
}

std::optional<double> rayTriangleDistance(const glm::dvec3& origin, const glm::dvec3& direction, const glm::dvec3& a,
                                          const glm::dvec3& b, const glm::dvec3& c)
{
    const glm::dvec3 e1 = b - a, e2 = c - a;
    const glm::dvec3 p = glm::cross(direction, e2);
    const double det = glm::dot(e1, p);
    const double scale = glm::length(e1) * glm::length(e2);
    if (!(std::abs(det) > 1e-12 * scale))
        return std::nullopt; // parallel to the plane, or a degenerate triangle
    const double inv = 1.0 / det;
    const glm::dvec3 s = origin - a;
    const double u = glm::dot(s, p) * inv;
    if (u < 0.0 || u > 1.0)
        return std::nullopt;
    const glm::dvec3 q = glm::cross(s, e1);
    const double v = glm::dot(direction, q) * inv;
    if (v < 0.0 || u + v > 1.0)
        return std::nullopt;
    const double t = glm::dot(e2, q) * inv;
    if (t < 0.0)
        return std::nullopt;
    return t;
}

} // namespace lumis
