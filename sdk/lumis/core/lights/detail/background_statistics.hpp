#pragma once
// Robust, solid-angle-weighted luminance statistics of a panorama: what "the room" looks like
// without its lights. A log histogram keeps it O(pixels) and independent of dynamic range.
#include <lumis/core/sphere/detail/equirect_grid.hpp>

#include <opencv2/core/mat.hpp>

#include <vector>

namespace lumis {

struct LuminanceStatistics {
    double median = 0; // solid-angle-weighted median
    double q25 = 0, q75 = 0;
    double mean = 0;   // solid-angle-weighted mean (= total irradiance / 4π)
    double total_irradiance = 0; // ∫ Y dω
};

// `luminance` is CV_32F on the grid's size. `histogram` is a reusable buffer.
LuminanceStatistics luminanceStatistics(const cv::Mat& luminance, const EquirectGrid& grid,
                                        std::vector<double>& histogram);

} // namespace lumis
