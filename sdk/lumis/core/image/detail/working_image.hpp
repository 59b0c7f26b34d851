#pragma once
// The one pass over every source pixel: block averages at the working resolution, the block
// peaks (so a 1-pixel light survives downsampling) and the NaN/Inf count.
#include <opencv2/core/mat.hpp>

namespace lumis {

struct WorkingImage {
    cv::Mat mean_rgb;       // CV_32FC3 solid-angle-weighted block means of the finite pixels (0 if none)
    cv::Mat mean_luminance; // CV_32F luminance of mean_rgb
    cv::Mat peak_luminance; // CV_32F luminance of the per-channel maxima of each block (the
                            // brightest pixel's luminance when one pixel holds all three)
    int scale = 1;          // source pixels per working pixel along each axis
    long long nonfinite = 0;       // pixels with a NaN/Inf channel: dropped from their block
    long long negative_pixels = 0; // pixels with a negative channel: averaged in (block means clamp at 0)
    long long saturated = 0;       // luminances beyond FLT_MAX (finite channels all near it): stored as FLT_MAX
    float max_luminance = 0.0f;
};

// Smallest integer scale ≥ width / working_width that divides the height (so the working image
// is itself an exact equirectangular grid). working_width ≤ 0 means full resolution.
int workingScale(int width, int height, int working_width);

// Fills `out` (its buffers are reused when the size is unchanged). Negative values average in,
// and block means and peaks are clamped at 0.
void buildWorkingImage(const cv::Mat& rgb, int scale, WorkingImage& out);

} // namespace lumis
