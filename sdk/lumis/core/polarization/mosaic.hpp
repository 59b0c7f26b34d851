#pragma once
// Polarization-mosaic sensors (e.g. Sony IMX250MZR): an on-chip analyser per pixel, in 2×2
// super-pixels
//     row 0:  90°   45°
//     row 1: 135°    0°
// (x = column, y = row, from the top-left pixel). Demosaicing gives the four angle images that
// computeStokes fits; makeMosaic is the forward model (tests, simulations).
#include <lumis/core/polarization/stokes.hpp>

#include <opencv2/core/mat.hpp>

#include <array>
#include <limits>
#include <string>
#include <vector>

namespace lumis {

// The order of every four-image array here: 0°, 45°, 90°, 135°.
inline constexpr std::array<double, 4> kMosaicAnglesDeg = {0.0, 45.0, 90.0, 135.0};
using MosaicImages = std::array<cv::Mat, 4>;

// The analyser angle of mosaic pixel (x, y), and the position of angle index a (0..3) in a super-pixel.
double mosaicAngleDeg(int x, int y);
struct MosaicOffset {
    int x = 0, y = 0;
};
MosaicOffset mosaicOffset(int angle_index);

enum class DemosaicMode {
    // One pixel per super-pixel: W×H → W/2 × H/2, every value measured, none interpolated; the
    // four samples of an output pixel lie half an output pixel apart (a 2:1 panorama stays 2:1).
    HalfResolution,
    // Full resolution: each angle bilinearly interpolated from its own samples (exact where it
    // was measured). Columns wrap around the panorama's seam; rows are mirrored at the poles.
    Bilinear,
};

// Input CV_32FC1 / CV_32FC3 (linear) or CV_8UC1 / CV_8UC3 (sRGB-encoded, decoded to linear);
// output CV_32F with the input's channels, in `out` (buffers reused when the size is unchanged).
// `wrap_columns = false` (an image that is not a 360° panorama) mirrors the columns as well.
// Throws lumis::Error for an empty image, odd width or height, or another type.
void demosaicPolarization(const cv::Mat& mosaic, DemosaicMode mode, MosaicImages& out, bool wrap_columns = true);
MosaicImages demosaicPolarization(const cv::Mat& mosaic, DemosaicMode mode, bool wrap_columns = true);

// The four images (0°, 45°, 90°, 135°; one size, even, one type CV_32FC1 or CV_32FC3) sampled as
// the sensor does: each pixel of the result is its angle's image at that pixel.
cv::Mat makeMosaic(const MosaicImages& images);

// Demosaics a panorama's mosaic into the captures computeStokes takes (grey is replicated to
// RGB). 8-bit input gets clip level 1, float input `clip_level`. Throws as demosaicPolarization,
// and when the result is not 2:1.
std::vector<PolarizedCapture> demosaicToCaptures(const cv::Mat& mosaic, DemosaicMode mode, const std::string& source,
                                                 float clip_level = std::numeric_limits<float>::infinity());

} // namespace lumis
