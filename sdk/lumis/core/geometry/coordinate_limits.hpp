#pragma once
// The range of coordinates lumis' geometry works with (docs/geometry.md). Points with a coordinate
// beyond ±10⁹ m — a million kilometres, far above any georeferenced (UTM) coordinate — are dropped
// at load and counted, and every geometry algorithm ignores them like NaN, so squares, products
// and grid indices of the points it uses stay far inside double and 64-bit integer range.
#include <glm/vec3.hpp>

#include <cmath>

namespace lumis {

inline constexpr double kMaxPointCoordinate = 1.0e9;

// Finite and within ±kMaxPointCoordinate on every axis.
inline bool usablePoint(const glm::dvec3& p)
{
    return std::abs(p.x) <= kMaxPointCoordinate && std::abs(p.y) <= kMaxPointCoordinate &&
           std::abs(p.z) <= kMaxPointCoordinate; // false for NaN too
}

} // namespace lumis
