// Thesis mode: the pipeline of Alhakamy (2020), as a baseline. It works on the 8-bit picture
// an LDR 360° camera gives, in pixel space: so a light on the seam becomes two lights, a light
// around a pole is smeared along the top rows, and centroids and areas are in pixels (converted
// to directions and steradians at the end only so that both modes report the same fields).
#include <lumis/core/image/color.hpp>
#include <lumis/core/lights/detail/detectors.hpp>
#include <lumis/core/lights/detail/light_properties.hpp>
#include <lumis/core/sphere/equirect.hpp>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace lumis::detail {
namespace {

// 8-bit display grey level of linear RGB, as the camera's JPEG would hold it.
void toDisplayGray(const cv::Mat& linear_rgb, cv::Mat& gray)
{
    gray.create(linear_rgb.size(), CV_8U);
    for (int j = 0; j < linear_rgb.rows; ++j) {
        const auto* p = linear_rgb.ptr<cv::Vec3f>(j);
        auto* g = gray.ptr<std::uint8_t>(j);
        for (int i = 0; i < linear_rgb.cols; ++i) {
            const float r = color::linearToSrgb(std::clamp(p[i][0], 0.0f, 1.0f));
            const float gr = color::linearToSrgb(std::clamp(p[i][1], 0.0f, 1.0f));
            const float bl = color::linearToSrgb(std::clamp(p[i][2], 0.0f, 1.0f));
            g[i] = static_cast<std::uint8_t>(std::lround(255.0f * (0.299f * r + 0.587f * gr + 0.114f * bl)));
        }
    }
}

// The grey level below which half of the pixels lie (pixel count, as the thesis' histogram).
int histogramMedian(const cv::Mat& gray)
{
    int hist[256] = {};
    for (int j = 0; j < gray.rows; ++j) {
        const auto* g = gray.ptr<std::uint8_t>(j);
        for (int i = 0; i < gray.cols; ++i)
            ++hist[g[i]];
    }
    const long long half = (static_cast<long long>(gray.total()) + 1) / 2;
    long long cumulative = 0;
    for (int v = 0; v < 256; ++v) {
        cumulative += hist[v];
        if (cumulative >= half)
            return v;
    }
    return 255;
}

} // namespace

LightEstimate detectAsThesis(const Panorama& pano, const LightDetectionOptions& opt,
                             DetectionBuffers& b)
{
    LightEstimate est;
    const LuminanceStatistics stats = beginEstimate(pano, opt, b, est);
    const int w = b.work.mean_rgb.cols;
    const int h = b.work.mean_rgb.rows;

    toDisplayGray(b.work.mean_rgb, b.thesis_gray);
    cv::GaussianBlur(b.thesis_gray, b.thesis_blur, cv::Size(0, 0), opt.thesis_blur_sigma);
    const double threshold = opt.thesis_static_threshold >= 0.0
        ? opt.thesis_static_threshold
        : std::min(254.0, (1.0 + opt.thesis_median_sigma) * histogramMedian(b.thesis_blur));
    est.threshold = threshold; // an 8-bit display level in this mode
    cv::threshold(b.thesis_blur, b.thesis_mask, threshold, 255, cv::THRESH_BINARY);
    const int k = opt.thesis_erode_size;
    cv::erode(b.thesis_mask, b.thesis_mask, cv::getStructuringElement(cv::MORPH_RECT, {k, k}));
    cv::dilate(b.thesis_mask, b.thesis_mask, cv::getStructuringElement(cv::MORPH_RECT, {3 * k, 3 * k}));

    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(b.thesis_mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    est.candidates = static_cast<int>(contours.size());

    struct Region {
        double area;
        Light light;
    };
    std::vector<Region> regions;
    regions.reserve(contours.size());
    for (const auto& contour : contours) {
        const cv::Rect box = cv::boundingRect(contour);
        b.thesis_region.create(box.size(), CV_8U);
        b.thesis_region.setTo(0);
        cv::drawContours(b.thesis_region, std::vector<std::vector<cv::Point>>{contour}, 0, 255, cv::FILLED,
                         cv::LINE_8, cv::noArray(), 0, -box.tl());
        const cv::Moments m = cv::moments(b.thesis_region, true);
        if (m.m00 <= 0.0)
            continue;
        const double cx = box.x + m.m10 / m.m00;
        const double cy = box.y + m.m01 / m.m00;
        const cv::Scalar mean_rgb = cv::mean(b.work.mean_rgb(box), b.thesis_region);
        const cv::Scalar mean_y = cv::mean(b.work.mean_luminance(box), b.thesis_region);

        Light light;
        light.direction = equirect::directionFromPixel(cx, cy, w, h);
        // Pixel area times the solid angle of a pixel at the centroid's row.
        const int row = std::clamp(static_cast<int>(cy), 0, h - 1);
        light.solid_angle_sr = m.m00 * b.work_grid.solidAngle(row);
        light.intensity = mean_y[0];
        light.irradiance_rgb = glm::dvec3(mean_rgb[0], mean_rgb[1], mean_rgb[2]) * light.solid_angle_sr;
        if (pano.isLowDynamicRange()) {
            double max_value = 0.0;
            cv::minMaxLoc(b.work.peak_luminance(box), nullptr, &max_value, nullptr, nullptr, b.thesis_region);
            light.saturated = max_value >= 0.999 * pano.clip_level;
        }
        completeLight(light);
        // The thesis sets shadow strength from the light type: a compact (point-like) region
        // casts hard shadows, a large (area) one soft shadows.
        light.shadow_softness = m.m00 < 0.001 * w * h ? 0.2 : 0.8;
        light.relative_intensity = stats.mean > 0.0 ? light.intensity / stats.mean : 0.0;
        regions.push_back({m.m00, light});
    }
    // Main light first: the largest region.
    std::stable_sort(regions.begin(), regions.end(), [](const Region& a, const Region& c) { return a.area > c.area; });
    for (const Region& r : regions) {
        if (static_cast<int>(est.lights.size()) >= opt.max_lights)
            break;
        est.lights.push_back(r.light);
    }
    return est;
}

} // namespace lumis::detail
