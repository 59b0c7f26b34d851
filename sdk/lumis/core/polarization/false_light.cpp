#include <lumis/core/polarization/false_light.hpp>

#include <lumis/core/error.hpp>
#include <lumis/core/image/color.hpp>
#include <lumis/core/sphere/equirect.hpp>
#include <lumis/core/sphere/detail/spherical_cap.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace lumis {
namespace {

void require(bool ok, const char* option, const char* what)
{
    if (!ok)
        throw Error(std::string("FalseLightOptions.") + option + ": " + what);
}

struct RegionSums {
    double s0 = 0, s1 = 0, s2 = 0;   // Σ w S (w = pixel solid angle)
    double residual = 0;             // Σ w² σ²_residual
    double model = 0;                // Σ w² σ²_model
    bool saturated = false;
    long long pixels = 0;
};

RegionSums sumRegion(const StokesImage& stokes, const EquirectGrid& grid, const glm::dvec3& centre, double radius,
                     const CaptureNoise& noise, std::vector<RowSpan>& spans)
{
    RegionSums r;
    sphericalCapSpans(grid, centre, radius, spans);
    const bool has_residual = !stokes.residual_var.empty();
    forEachPixel(spans, grid.width(), [&](int i, int j) {
        const cv::Vec3f& rgb = stokes.s0.at<cv::Vec3f>(j, i);
        const double y = color::luminance(rgb[0], rgb[1], rgb[2]);
        const double s1 = stokes.s1.at<float>(j, i), s2 = stokes.s2.at<float>(j, i);
        if (!std::isfinite(y) || !std::isfinite(s1) || !std::isfinite(s2))
            return;
        const double w = grid.solidAngle(j);
        r.s0 += w * y;
        r.s1 += w * s1;
        r.s2 += w * s2;
        // A capture sees about half the intensity (S0 / 2) whatever its angle.
        r.model += w * w * (noise.read_sigma * noise.read_sigma + noise.shot_gain * std::max(0.0, 0.5 * y));
        if (has_residual) {
            const double v = stokes.residual_var.at<float>(j, i);
            if (std::isfinite(v))
                r.residual += w * w * v;
        }
        if (!stokes.saturated.empty() && stokes.saturated.at<unsigned char>(j, i))
            r.saturated = true;
        ++r.pixels;
    });
    return r;
}

// Fills `light.polarization` from its region; returns whether it is clearly polarized.
bool measure(Light& light, const StokesImage& stokes, const EquirectGrid& grid, const glm::dvec3& factors,
             const FalseLightOptions& o, std::vector<RowSpan>& spans)
{
    // At least two pixels across, so a point-like light still has a region.
    const double pixel = 2.0 * equirect::kPi / grid.width();
    const double radius = std::max(o.region_scale * equirect::radians(light.angular_radius_deg), 2.0 * pixel);
    const RegionSums r = sumRegion(stokes, grid, light.direction, radius, o.noise, spans);
    LightPolarization& p = light.polarization;
    p = {};
    if (r.pixels == 0 || !(r.s0 > 0.0))
        return false;
    p.measured = true;
    const double polarized = std::hypot(r.s1, r.s2);
    p.dolp = std::min(1.0, polarized / r.s0);
    double aolp = 0.5 * equirect::degrees(std::atan2(r.s2, r.s1));
    if (aolp < 0.0)
        aolp += 180.0;
    p.aolp_deg = aolp >= 180.0 ? 0.0 : aolp;
    // σ of the summed S1 (and S2): the capture variance, empirical or modelled, through the fit.
    const double variance = std::max(r.residual, r.model) * std::max(factors.y, factors.z);
    p.dolp_threshold = std::max(o.min_dolp, o.noise_sigmas * std::sqrt(variance) / r.s0);
    p.uncertain = r.saturated;
    return !p.uncertain && p.dolp > p.dolp_threshold;
}

std::string describeChain(const FilterChain& chain)
{
    std::string text;
    for (double a : chain.angles_deg) {
        char item[32];
        std::snprintf(item, sizeof item, "%s%g°", text.empty() ? "" : ", ", a);
        text += item;
    }
    return text.empty() ? "(none)" : text;
}

} // namespace

void validate(const FalseLightOptions& o)
{
    require(std::isfinite(o.min_dolp) && o.min_dolp >= 0.0 && o.min_dolp < 1.0, "min_dolp", "must be in [0, 1)");
    require(std::isfinite(o.noise_sigmas) && o.noise_sigmas >= 0.0, "noise_sigmas", "must be >= 0");
    require(std::isfinite(o.region_scale) && o.region_scale >= 1.0, "region_scale", "must be >= 1");
    require(std::isfinite(o.noise.read_sigma) && o.noise.read_sigma >= 0.0, "noise.read_sigma", "must be >= 0");
    require(std::isfinite(o.noise.shot_gain) && o.noise.shot_gain >= 0.0, "noise.shot_gain", "must be >= 0");
}

void rejectFalseLights(LightEstimate& estimate, const StokesImage& stokes, const FalseLightOptions& options)
{
    validate(options);
    if (stokes.s0.cols != estimate.width || stokes.s0.rows != estimate.height)
        throw Error("rejectFalseLights: the Stokes image is " + std::to_string(stokes.s0.cols) + "x" + std::to_string(stokes.s0.rows) +
                    " but the lights were found in a " + std::to_string(estimate.width) + "x" + std::to_string(estimate.height) +
                    " panorama");
    const EquirectGrid grid(stokes.s0.cols, stokes.s0.rows);
    if (stokes.analyser_deg.size() < 3)
        throw Error("rejectFalseLights: the Stokes image does not list the 3 or more analyser angles it was fitted from");
    // The least-squares noise gains: var(S_i) per unit capture variance (4 equal steps: 1, 2, 2).
    const std::array<double, 3> gains = stokesLeastSquares(stokes.analyser_deg).noise_gain;
    const glm::dvec3 factors(gains[0], gains[1], gains[2]);
    std::vector<RowSpan> spans;

    for (RejectedLight& r : estimate.rejected)
        measure(r.light, stokes, grid, factors, options, spans);
    std::vector<Light> kept;
    for (Light& light : estimate.lights) {
        const bool reflection = measure(light, stokes, grid, factors, options, spans);
        const LightPolarization& p = light.polarization;
        char detail[160];
        if (reflection) {
            std::snprintf(detail, sizeof detail, "DoLP %.3f > %.3f (AoLP %.0f°)", p.dolp, p.dolp_threshold, p.aolp_deg);
            // Its light still reaches the scene from there: back into the ambient.
            if (light.solid_angle_sr > 0.0)
                addToSh(estimate.ambient_sh, light.direction, light.irradiance_rgb / light.solid_angle_sr, light.solid_angle_sr);
            estimate.rejected.push_back({light, RejectionReason::Reflection, detail});
        } else if (p.uncertain && options.reject_uncertain) {
            std::snprintf(detail, sizeof detail, "saturated in a capture: DoLP %.3f not judged", p.dolp);
            if (light.solid_angle_sr > 0.0)
                addToSh(estimate.ambient_sh, light.direction, light.irradiance_rgb / light.solid_angle_sr, light.solid_angle_sr);
            estimate.rejected.push_back({light, RejectionReason::Uncertain, detail});
        } else {
            kept.push_back(light);
        }
    }
    estimate.lights = std::move(kept);
}

FilterChainDetection adaptToFilterChain(const LightDetectionOptions& options, const FilterChain& chain, float clip_level)
{
    FilterChainDetection d;
    d.transmission = chain.transmissionUnpolarized();
    d.max_transmission = chain.transmissionRange().max;
    if (!(d.transmission > 1e-9))
        throw Error("filter chain " + describeChain(chain) + " blocks unpolarized light (transmission " + std::to_string(d.transmission) +
                    "): no light can be seen through it");
    d.options = options;
    if (std::isfinite(clip_level)) {
        d.static_threshold = static_cast<double>(clip_level) * d.max_transmission;
        // Thesis mode thresholds 8-bit levels of the filtered image.
        d.options.thesis_static_threshold = 255.0 * color::linearToSrgb(static_cast<float>(std::min(1.0, d.static_threshold / clip_level)));
    }
    return d;
}

LightEstimate detectThroughFilterChain(const Panorama& filtered, const FilterChain& chain, const LightDetectionOptions& options)
{
    const FilterChainDetection d = adaptToFilterChain(options, chain, filtered.clip_level);
    // In scene units: unpolarized light scaled back by 1 / T (and the clip level and the static
    // threshold with it), so the lights' photometry is the room's.
    LightDetectionOptions o = d.options;
    if (o.mode == LightDetectionMode::Thesis)
        return detectIncidentLights(filtered, o); // the thesis thresholds the filtered 8-bit image itself
    const double scale = 1.0 / d.transmission;
    Panorama scene = filtered;
    scene.rgb = filtered.rgb * scale;
    scene.clip_level = static_cast<float>(filtered.clip_level * scale);
    o.min_radiance = std::max(o.min_radiance, d.static_threshold * scale);
    return detectIncidentLights(scene, o);
}

} // namespace lumis
