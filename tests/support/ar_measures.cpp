#include "support/ar_measures.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace lumis::test {

cv::Mat luminance(const cv::Mat& rgb)
{
    if (rgb.type() != CV_32FC3)
        throw std::invalid_argument("luminance: expected a linear CV_32FC3 RGB image");
    cv::Mat y;
    cv::transform(rgb, y, cv::Matx13f(0.2126f, 0.7152f, 0.0722f));
    return y;
}

double maskIou(const cv::Mat& a, const cv::Mat& b)
{
    if (a.size() != b.size() || a.type() != CV_8U || b.type() != CV_8U)
        throw std::invalid_argument("maskIou: expected two CV_8U masks of one size");
    const double both = cv::countNonZero(a & b), either = cv::countNonZero(a | b);
    return either > 0 ? both / either : 0.0;
}

cv::Mat shadowRatio(const cv::Mat& composite_rgb, const cv::Mat& camera_rgb, int box_size)
{
    if (composite_rgb.size() != camera_rgb.size())
        throw std::invalid_argument("shadowRatio: the composite and the camera frame differ in size");
    if (box_size < 1)
        throw std::invalid_argument("shadowRatio: box_size must be at least 1, got " + std::to_string(box_size));
    cv::Mat y_comp = luminance(composite_rgb), y_cam = luminance(camera_rgb), ratio;
    cv::blur(y_comp, y_comp, cv::Size(box_size, box_size));
    cv::blur(y_cam, y_cam, cv::Size(box_size, box_size));
    cv::divide(y_comp, y_cam + 1e-6f, ratio); // the epsilon keeps black camera pixels finite
    return ratio;
}

cv::Mat shadowRegion(const cv::Mat& ratio, float below, const cv::Mat& exclude)
{
    cv::Mat region = ratio < below;
    if (!exclude.empty())
        region &= ~exclude;
    return region;
}

double umbraRatio(const cv::Mat& ratio, const cv::Mat& reference_ratio, const cv::Mat& exclude, double core_below)
{
    if (ratio.size() != reference_ratio.size())
        throw std::invalid_argument("umbraRatio: the ratio and the reference ratio differ in size");
    const cv::Mat core = shadowRegion(reference_ratio, static_cast<float>(core_below), exclude);
    if (cv::countNonZero(core) == 0)
        throw std::invalid_argument("umbraRatio: the reference has no pixel outside the excluded mask with a ratio below " + std::to_string(core_below));
    return cv::mean(ratio, core)[0];
}

LuminanceError luminanceError(const cv::Mat& ours_rgb, const cv::Mat& reference_rgb, const cv::Mat& mask)
{
    if (ours_rgb.size() != reference_rgb.size() || mask.size() != ours_rgb.size())
        throw std::invalid_argument("luminanceError: ours, the reference and the mask differ in size");
    if (cv::countNonZero(mask) == 0)
        throw std::invalid_argument("luminanceError: the mask is empty");
    const cv::Mat y_ours = luminance(ours_rgb), y_ref = luminance(reference_rgb);
    cv::Mat diff;
    cv::absdiff(y_ours, y_ref, diff);
    const double ref_mean = cv::mean(y_ref, mask)[0];
    if (!(ref_mean > 0.0))
        throw std::invalid_argument("luminanceError: the reference is black over the mask");
    return {(cv::mean(y_ours, mask)[0] - ref_mean) / ref_mean, cv::mean(diff, mask)[0] / ref_mean};
}

std::vector<double> sampleLine(const cv::Mat& image, cv::Point2d from, cv::Point2d to, int samples)
{
    if (image.type() != CV_32F)
        throw std::invalid_argument("sampleLine: expected a CV_32F image");
    if (samples < 2)
        throw std::invalid_argument("sampleLine: samples must be at least 2, got " + std::to_string(samples));
    std::vector<double> profile;
    profile.reserve(static_cast<std::size_t>(samples));
    for (int i = 0; i < samples; ++i) {
        const cv::Point2d p = from + (to - from) * (static_cast<double>(i) / (samples - 1));
        cv::Mat pixel;
        cv::getRectSubPix(image, cv::Size(1, 1), cv::Point2f(static_cast<float>(p.x), static_cast<float>(p.y)), pixel);
        profile.push_back(pixel.at<float>(0, 0));
    }
    return profile;
}

double penumbraWidth(const std::vector<double>& profile, double spacing)
{
    if (profile.size() < 2)
        throw std::invalid_argument("penumbraWidth: the profile needs at least 2 samples");
    std::vector<double> p = profile;
    auto [lo_it, hi_it] = std::minmax_element(p.begin(), p.end());
    const double lo = *lo_it, hi = *hi_it;
    if (!(hi - lo > 1e-9))
        throw std::invalid_argument("penumbraWidth: the profile is flat (no edge)");
    if (lo_it > hi_it) { // light to dark: measure it the other way round
        std::reverse(p.begin(), p.end());
        lo_it = std::min_element(p.begin(), p.end());
    }
    // The position (in samples) where the profile first rises through `level` after the darkest sample.
    const auto crossing = [&](double level) {
        for (auto i = static_cast<std::size_t>(lo_it - p.begin()); i + 1 < p.size(); ++i)
            if (p[i] < level && p[i + 1] >= level)
                return static_cast<double>(i) + (level - p[i]) / (p[i + 1] - p[i]);
        throw std::logic_error("penumbraWidth: no crossing after the darkest sample");
    };
    return (crossing(lo + 0.9 * (hi - lo)) - crossing(lo + 0.1 * (hi - lo))) * spacing;
}

cv::Point2d shadowOffset(const cv::Mat& object_mask, const cv::Mat& shadow_mask)
{
    const auto centroid = [](const cv::Mat& m, const char* what) {
        const cv::Moments mo = cv::moments(m, true);
        if (mo.m00 <= 0.0)
            throw std::invalid_argument(std::string("shadowOffset: the ") + what + " mask is empty");
        return cv::Point2d(mo.m10 / mo.m00, mo.m01 / mo.m00);
    };
    return centroid(shadow_mask, "shadow") - centroid(object_mask, "object");
}

double angleBetweenDeg(cv::Point2d a, cv::Point2d b)
{
    return std::abs(std::atan2(a.x * b.y - a.y * b.x, a.x * b.x + a.y * b.y)) * 180.0 / CV_PI;
}

} // namespace lumis::test
