#include <lumis/core/lights/detect_incident_lights.hpp>

#include <lumis/core/error.hpp>
#include <lumis/core/lights/detail/detectors.hpp>

#include <chrono>
#include <cmath>
#include <string>

namespace lumis {
namespace {

void require(bool ok, const char* option, const std::string& rule)
{
    if (!ok)
        throw Error(std::string("light detection option '") + option + "' " + rule);
}

} // namespace

void validate(const LightDetectionOptions& o)
{
    require(o.working_width >= 0, "working_width", "must be >= 0 (0 = full resolution)");
    require(o.working_width == 0 || o.working_width >= 16, "working_width", "must be at least 16 pixels");
    require(std::isfinite(o.min_power_fraction) && o.min_power_fraction >= 0.0 && o.min_power_fraction < 1.0,
            "min_power_fraction", "must be in [0, 1)");
    require(std::isfinite(o.merge_angle_deg) && o.merge_angle_deg >= 0.0 && o.merge_angle_deg <= 180.0,
            "merge_angle_deg", "must be in [0, 180]");
    require(o.max_lights >= 0, "max_lights", "must be >= 0");
    require(std::isfinite(o.detection_ratio) && o.detection_ratio > 1.0, "detection_ratio", "must be > 1");
    require(std::isfinite(o.min_radiance) && o.min_radiance >= 0.0, "min_radiance", "must be finite and >= 0");
    require(std::isfinite(o.min_contrast) && o.min_contrast >= 1.0, "min_contrast", "must be >= 1");
    require(std::isfinite(o.min_contrast_saturated) && o.min_contrast_saturated >= 1.0,
            "min_contrast_saturated", "must be >= 1");
    require(std::isfinite(o.min_flatness) && o.min_flatness >= 0.0 && o.min_flatness <= 1.0, "min_flatness",
            "must be in [0, 1]");
    require(std::isfinite(o.strong_contrast) && o.strong_contrast >= 1.0, "strong_contrast", "must be >= 1");
    require(o.max_candidates >= 1, "max_candidates", "must be >= 1");
    require(o.thesis_static_threshold <= 255.0, "thesis_static_threshold", "must be <= 255 (or < 0 for automatic)");
    require(std::isfinite(o.thesis_median_sigma) && o.thesis_median_sigma >= 0.0, "thesis_median_sigma", "must be >= 0");
    require(o.thesis_erode_size >= 1 && o.thesis_erode_size <= 31, "thesis_erode_size", "must be in [1, 31]");
    require(std::isfinite(o.thesis_blur_sigma) && o.thesis_blur_sigma > 0.0, "thesis_blur_sigma", "must be > 0");
}

namespace detail {

LuminanceStatistics beginEstimate(const Panorama& pano, const LightDetectionOptions& opt, DetectionBuffers& b,
                                  LightEstimate& est)
{
    est.width = pano.width();
    est.height = pano.height();
    buildWorkingImage(pano.rgb, workingScale(pano.width(), pano.height(), opt.working_width), b.work);
    est.working_width = b.work.mean_rgb.cols;
    est.nonfinite_pixels = b.work.nonfinite;
    est.negative_pixels = b.work.negative_pixels;
    b.work_grid.resize(b.work.mean_rgb.cols, b.work.mean_rgb.rows);
    const LuminanceStatistics stats = luminanceStatistics(b.work.mean_luminance, b.work_grid, b.histogram);
    est.background_luminance = stats.median;
    est.total_irradiance = stats.total_irradiance;
    // Order-2 harmonics need little resolution: the working image, reduced further.
    ShProjectionCounts sh_counts;
    est.sh = projectToSh(b.work.mean_rgb, ShProjectionOptions{256}, sh_counts);
    est.saturated_values = b.work.saturated + sh_counts.saturated;
    est.ambient_sh = est.sh;
    return stats;
}

} // namespace detail

struct LightDetector::Buffers : detail::DetectionBuffers {};

LightDetector::LightDetector() : buffers_(std::make_unique<Buffers>()) {}
LightDetector::~LightDetector() = default;
LightDetector::LightDetector(LightDetector&&) noexcept = default;
LightDetector& LightDetector::operator=(LightDetector&&) noexcept = default;

LightEstimate LightDetector::detect(const Panorama& panorama, const LightDetectionOptions& options)
{
    validate(options);
    if (panorama.rgb.empty() || panorama.rgb.type() != CV_32FC3 || panorama.width() != 2 * panorama.height())
        throw Error("light detection needs a 2:1 CV_32FC3 panorama; '" + panorama.source +
                    "' is not one (build it with makePanorama or loadPanorama)");
    const auto start = std::chrono::steady_clock::now();
    LightEstimate est = options.mode == LightDetectionMode::Thesis
        ? detail::detectAsThesis(panorama, options, *buffers_)
        : detail::detectOnSphere(panorama, options, *buffers_);
    est.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return est;
}

LightEstimate detectIncidentLights(const Panorama& panorama, const LightDetectionOptions& options)
{
    LightDetector detector;
    return detector.detect(panorama, options);
}

} // namespace lumis
