#pragma once
// Whether a point lies inside a convex polygon (either winding; on an edge counts as inside).
#include <glm/vec2.hpp>

#include <cstddef>
#include <vector>

namespace lumis::editor::detail {

inline bool insideConvex(const glm::dvec2& p, const std::vector<glm::dvec2>& polygon)
{
    if (polygon.size() < 3)
        return false;
    double sign = 0.0;
    for (std::size_t i = 0; i < polygon.size(); ++i) {
        const glm::dvec2 a = polygon[i], b = polygon[(i + 1) % polygon.size()];
        const double cross = (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
        if (cross == 0.0)
            continue;
        if (sign == 0.0)
            sign = cross;
        else if ((cross > 0.0) != (sign > 0.0))
            return false;
    }
    return true;
}

} // namespace lumis::editor::detail
