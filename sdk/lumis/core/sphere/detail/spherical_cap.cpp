#include <lumis/core/sphere/detail/spherical_cap.hpp>

#include <lumis/core/sphere/equirect.hpp>

#include <algorithm>
#include <cmath>

namespace lumis {

void sphericalCapSpans(const EquirectGrid& grid, const glm::dvec3& centre, double radius,
                       std::vector<RowSpan>& spans)
{
    spans.clear();
    const int w = grid.width();
    const int h = grid.height();
    if (w <= 0 || h <= 0 || !(radius >= 0.0))
        return;
    // A centre with a NaN or infinite component, or the zero vector, has no direction (and a NaN
    // would reach the float-to-int conversions below, which is undefined behaviour).
    if (!std::isfinite(centre.x) || !std::isfinite(centre.y) || !std::isfinite(centre.z) ||
        (centre.x == 0.0 && centre.y == 0.0 && centre.z == 0.0))
        return;
    if (radius >= equirect::kPi) {
        for (int j = 0; j < h; ++j)
            spans.push_back({j, 0, w});
        return;
    }
    const double el0 = equirect::elevationOf(centre);
    const double az0 = equirect::azimuthOf(centre);
    const double sin_el0 = std::sin(el0);
    const double cos_el0 = std::cos(el0);
    const double cos_r = std::cos(radius);

    // Rows whose centre elevation lies in [el0 − r, el0 + r].
    const double j_lo = h * (0.5 - (el0 + radius) / equirect::kPi) - 0.5;
    const double j_hi = h * (0.5 - (el0 - radius) / equirect::kPi) - 0.5;
    const int first_row = std::max(0, static_cast<int>(std::ceil(j_lo)));
    const int last_row = std::min(h - 1, static_cast<int>(std::floor(j_hi)));

    for (int j = first_row; j <= last_row; ++j) {
        const double se = grid.sinElevation(j);
        const double ce = grid.cosElevation(j);
        const double den = ce * cos_el0;
        // Angular distance to a pixel at azimuth offset Δ: cos d = se·sin_el0 + den·cos Δ.
        if (den <= 1e-15) {
            if (se * sin_el0 >= cos_r)
                spans.push_back({j, 0, w});
            continue;
        }
        const double rhs = (cos_r - se * sin_el0) / den;
        if (rhs <= -1.0) {
            spans.push_back({j, 0, w});
            continue;
        }
        if (rhs > 1.0)
            continue;
        const double half = std::acos(rhs);
        const double lo = w * ((az0 - half) / (2.0 * equirect::kPi) + 0.5) - 0.5;
        const double hi = w * ((az0 + half) / (2.0 * equirect::kPi) + 0.5) - 0.5;
        const int i_first = static_cast<int>(std::ceil(lo));
        const int i_last = static_cast<int>(std::floor(hi));
        const int count = i_last - i_first + 1;
        if (count <= 0)
            continue;
        if (count >= w) {
            spans.push_back({j, 0, w});
            continue;
        }
        spans.push_back({j, ((i_first % w) + w) % w, count});
    }
}

} // namespace lumis
