#pragma once
// An equirectangular 360° radiance map in linear RGB (see docs/conventions.md for the mapping).
#include <opencv2/core/mat.hpp>

#include <limits>
#include <string>

namespace lumis {

struct Panorama {
    cv::Mat rgb;   // CV_32FC3, channels in R, G, B order, linear; width == 2 * height
    // Value at which the source clipped: 1.0 for 8/16-bit (LDR) input, +inf for HDR input.
    // Detection flags lights whose pixels reach it, because their intensity is then a lower bound.
    float clip_level = std::numeric_limits<float>::infinity();
    std::string source; // file name or a description, used in error messages

    int width() const { return rgb.cols; }
    int height() const { return rgb.rows; }
    bool isLowDynamicRange() const { return clip_level < std::numeric_limits<float>::infinity(); }
};

// Wraps an image as a panorama after checking it: not empty, CV_32FC3, 2:1.
// Throws lumis::Error naming `source` and what was wrong.
Panorama makePanorama(cv::Mat rgb, std::string source,
                      float clip_level = std::numeric_limits<float>::infinity());

} // namespace lumis
