#pragma once
// How an AR composite is held against a path-traced reference (issue 15): the shadow region's IoU,
// the floor's shadow ratio and its umbra, the object's luminance error, the 10–90 % penumbra width
// along a floor line, and the shadow's direction in the image. Luminance is Rec.709 Y of linear RGB.
#include <opencv2/core.hpp>

#include <vector>

namespace lumis::test {

// Rec.709 luminance of a linear CV_32FC3 RGB image, as CV_32F.
cv::Mat luminance(const cv::Mat& rgb);

// Intersection over union of two 8-bit masks (non-zero = inside); 0 when both are empty.
double maskIou(const cv::Mat& a, const cv::Mat& b);

// The floor's shadow ratio: Y(composite) ÷ Y(camera frame), each a box mean over box_size² pixels
// first (so a ratio is not one noisy pixel). Both images linear RGB of one size.
cv::Mat shadowRatio(const cv::Mat& composite_rgb, const cv::Mat& camera_rgb, int box_size = 5);

// The shadow region of a ratio image: darker than the camera frame by more than (1 − below).
// Pixels inside exclude (an object's mask) are left out.
cv::Mat shadowRegion(const cv::Mat& ratio, float below = 0.8f, const cv::Mat& exclude = cv::Mat());

// The umbra: the mean of `ratio` over the reference's umbra core, where reference_ratio < core_below,
// leaving out the pixels inside exclude (the objects: a ratio there is not the floor's). Throws
// when the core has no pixel.
double umbraRatio(const cv::Mat& ratio, const cv::Mat& reference_ratio, const cv::Mat& exclude = cv::Mat(),
                  double core_below = 0.5);

// Luminance error over a mask, relative to the reference's mean luminance there: signed (a bias:
// positive when ours is brighter) and absolute (mean |ΔY|). Throws on an empty mask.
struct LuminanceError {
    double signed_relative = 0.0;
    double absolute_relative = 0.0;
};
LuminanceError luminanceError(const cv::Mat& ours_rgb, const cv::Mat& reference_rgb, const cv::Mat& mask);

// `samples` bilinear samples of a CV_32F image along the segment from → to (both ends included).
std::vector<double> sampleLine(const cv::Mat& image, cv::Point2d from, cv::Point2d to, int samples);

// The 10–90 % width of the dark-to-light (or light-to-dark) edge in a profile: going from its
// darkest sample towards its lightest, the distance between the first crossings of min + 10 % and
// min + 90 % of (max − min), linearly interpolated, times `spacing` (e.g. metres between samples).
// Throws on a flat profile.
double penumbraWidth(const std::vector<double>& profile, double spacing);

// The shadow's offset in the image: from the object's centroid to the shadow's (pixels). Use one
// object's mask and one light's shadow region for the direction per object and per light.
// Throws when either mask is empty.
cv::Point2d shadowOffset(const cv::Mat& object_mask, const cv::Mat& shadow_mask);

// The unsigned angle between two image directions, in degrees (0–180).
double angleBetweenDeg(cv::Point2d a, cv::Point2d b);

} // namespace lumis::test
