#pragma once
// Where a ray (origin + t · direction, t ≥ 0) first meets a box or a triangle: the closed forms the
// editor's picking and the scripts' mesh ray cast share.
#include <lumis/core/spatial/aabb.hpp>

#include <glm/vec3.hpp>

#include <optional>

namespace lumis {

// Slabs. The entry distance (0 when the origin is inside), or none; a direction component of 0
// is inside its slab or misses it.
std::optional<double> rayAabbDistance(const glm::dvec3& origin, const glm::dvec3& direction, const Aabb& box);

// Möller–Trumbore, both faces. The hit distance, or none for a miss, a ray in the triangle's
// plane or a degenerate triangle (relative to its edges' lengths, so any scale works).
std::optional<double> rayTriangleDistance(const glm::dvec3& origin, const glm::dvec3& direction, const glm::dvec3& a,
                                          const glm::dvec3& b, const glm::dvec3& c);

} // namespace lumis
