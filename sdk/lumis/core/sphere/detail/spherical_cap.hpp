#pragma once
// The pixels of an equirectangular grid whose centres lie inside a spherical cap, as row spans
// that wrap across the seam and cover whole rows around a pole. Used to gather a light's
// aperture and background ring without scanning the whole image.
#include <lumis/core/sphere/detail/equirect_grid.hpp>

#include <glm/vec3.hpp>

#include <vector>

namespace lumis {

struct RowSpan {
    int row;
    int first; // first column; the span continues through first + count − 1, modulo width
    int count;
};

// Appends to `spans` (cleared first) the pixels within `radius` radians of unit vector `centre`.
// A non-finite or zero centre, or a negative or NaN radius, gives no spans.
void sphericalCapSpans(const EquirectGrid& grid, const glm::dvec3& centre, double radius,
                       std::vector<RowSpan>& spans);

template <typename Fn>
void forEachPixel(const std::vector<RowSpan>& spans, int width, Fn&& fn)
{
    for (const RowSpan& s : spans) {
        int i = s.first;
        for (int k = 0; k < s.count; ++k) {
            fn(i, s.row);
            if (++i == width)
                i = 0;
        }
    }
}

} // namespace lumis
