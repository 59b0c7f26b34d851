// Sphere mode: regions found on the sphere at the working resolution, each light measured at
// full resolution, then the rules that keep only real, distinct, significant lights.
#include <lumis/core/image/color.hpp>
#include <lumis/core/lights/detail/detectors.hpp>
#include <lumis/core/lights/detail/light_properties.hpp>
#include <lumis/core/sphere/equirect.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <limits>
#include <unordered_map>
#include <utility>
#include <cstdio>
#include <string>
#include <cmath>

namespace lumis::detail {
namespace {

// What removing a light takes out of the map: its excess SH, and its aperture's full-resolution
// pixels with the background that replaces them (merged lights keep both sets).
struct LightRemoval {
    SphericalHarmonics sh;
    std::vector<std::pair<int, glm::vec3>> pixels; // (row · width + column, replacement)

    LightRemoval& operator+=(const LightRemoval& o)
    {
        sh += o.sh;
        pixels.insert(pixels.end(), o.pixels.begin(), o.pixels.end());
        return *this;
    }
};

// The SH of the working image with the removed lights' pixels replaced by their backgrounds.
// Each block a light touches is recomputed from the source in double (as buildWorkingImage weighs
// it), never by subtracting: a 1e30 pixel and a background of 1 do not both fit in one float.
// The blocks are replaced in the working image for the projection and restored after it.
SphericalHarmonics ambientSh(const Panorama& pano, const std::vector<LightRemoval>& removals, DetectionBuffers& b)
{
    cv::Mat& map = b.work.mean_rgb;
    const int s = b.work.scale, w = pano.width(), ww = map.cols;
    std::unordered_map<int, glm::vec3> replaced;
    std::vector<int> blocks;
    for (const LightRemoval& r : removals) {
        for (const auto& [pixel, background] : r.pixels) {
            replaced[pixel] = background;
            blocks.push_back((pixel / w / s) * ww + (pixel % w) / s);
        }
    }
    std::sort(blocks.begin(), blocks.end());
    blocks.erase(std::unique(blocks.begin(), blocks.end()), blocks.end());
    std::vector<cv::Vec3f> kept(blocks.size());
    for (std::size_t k = 0; k < blocks.size(); ++k) {
        const int block = blocks[k];
        const int bx = block % ww, by = block / ww;
        glm::dvec3 sum(0.0);
        double weight = 0.0;
        for (int j = by * s; j < (by + 1) * s; ++j) {
            const double omega = b.full_grid.solidAngle(j);
            for (int i = bx * s; i < (bx + 1) * s; ++i) {
                const auto found = replaced.find(j * w + i);
                glm::dvec3 v;
                if (found != replaced.end()) {
                    v = glm::dvec3(found->second);
                } else {
                    const float* p = pano.rgb.ptr<float>(j) + 3 * i;
                    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
                        continue; // dropped, as in the working image
                    v = glm::dvec3(p[0], p[1], p[2]);
                }
                sum += omega * v;
                weight += omega;
            }
        }
        const glm::dvec3 mean = weight > 0.0 ? sum / weight : glm::dvec3(0.0);
        cv::Vec3f& out = map.at<cv::Vec3f>(by, bx);
        kept[k] = out;
        for (int c = 0; c < 3; ++c)
            out[c] = static_cast<float>(std::clamp(mean[c], 0.0, static_cast<double>(std::numeric_limits<float>::max())));
    }
    const SphericalHarmonics sh = projectToSh(map, ShProjectionOptions{256});
    for (std::size_t k = 0; k < blocks.size(); ++k)
        map.at<cv::Vec3f>(blocks[k] / ww, blocks[k] % ww) = kept[k];
    return sh;
}

constexpr int kUnresolvedCorePixels = 4;
// A clipped region of one or two pixels cannot be told from clipped sensor or render noise.
constexpr int kMinSaturatedCorePixels = 3;

double angleBetween(const glm::dvec3& a, const glm::dvec3& b)
{
    return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

// Lights whose discs are closer than `merge_angle` become one light: irradiance and area add,
// the direction is the irradiance-weighted mean.
void mergeCloseLights(std::vector<Light>& lights, std::vector<LightRemoval>& excess_sh, double merge_angle)
{
    bool merged = true;
    while (merged) {
        merged = false;
        for (std::size_t a = 0; a < lights.size() && !merged; ++a) {
            for (std::size_t c = a + 1; c < lights.size() && !merged; ++c) {
                Light& x = lights[a];
                const Light& y = lights[c];
                const double gap = angleBetween(x.direction, y.direction) -
                                   equirect::radians(x.angular_radius_deg + y.angular_radius_deg);
                if (gap >= merge_angle)
                    continue;
                const double area = x.solid_angle_sr + y.solid_angle_sr;
                x.direction = x.direction * x.irradiance + y.direction * y.irradiance;
                x.intensity = area > 0.0 ? (x.intensity * x.solid_angle_sr + y.intensity * y.solid_angle_sr) / area : 0.0;
                x.irradiance_rgb += y.irradiance_rgb;
                x.solid_angle_sr = area;
                x.saturated = x.saturated || y.saturated;
                completeLight(x);
                excess_sh[a] += excess_sh[c];
                lights.erase(lights.begin() + static_cast<std::ptrdiff_t>(c));
                excess_sh.erase(excess_sh.begin() + static_cast<std::ptrdiff_t>(c));
                merged = true;
            }
        }
    }
}

// Sorts the lights (and their SH, kept alongside) strongest first.
void sortByIrradiance(std::vector<Light>& lights, std::vector<LightRemoval>& excess_sh)
{
    std::vector<std::size_t> order(lights.size());
    for (std::size_t k = 0; k < order.size(); ++k)
        order[k] = k;
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return lights[a].irradiance > lights[b].irradiance; });
    std::vector<Light> sorted_lights;
    std::vector<LightRemoval> sorted_sh;
    for (const std::size_t k : order) {
        sorted_lights.push_back(lights[k]);
        sorted_sh.push_back(excess_sh[k]);
    }
    lights = std::move(sorted_lights);
    excess_sh = std::move(sorted_sh);
}

} // namespace

LightEstimate detectOnSphere(const Panorama& pano, const LightDetectionOptions& opt,
                             DetectionBuffers& b)
{
    LightEstimate est;
    const LuminanceStatistics stats = beginEstimate(pano, opt, b, est);
    b.full_grid.resize(pano.width(), pano.height());
    if (!(b.work.max_luminance > 0.0f))
        return est; // all black (or all invalid): no light

    // Candidates stand out from the room: ratio × its median, with a floor for maps that are
    // mostly black. An LDR source clips, so there the candidates are the near-clipped pixels.
    const double background = std::max(stats.median, 1e-3 * stats.mean);
    double threshold = opt.detection_ratio * background;
    if (pano.isLowDynamicRange())
        threshold = std::min(threshold, 0.75 * pano.clip_level);
    threshold = std::max(threshold, opt.min_radiance);
    est.threshold = threshold;

    // The power rule, applied early and loosely (the region at the working resolution misses the
    // light's blur), spares measuring specks of noise; it is applied exactly after measuring.
    const double min_power = opt.min_power_fraction * stats.total_irradiance;
    const float clip = 0.999f * pano.clip_level;
    findCandidateRegions(threshold, background, 0.25 * min_power, clip, opt.max_candidates, b);
    est.candidates = static_cast<int>(std::count_if(b.candidates.begin(), b.candidates.end(),
                                                    [](const LightCandidate& c) { return !c.skirt; }));

    std::vector<Light> lights;
    std::vector<LightRemoval> excess_sh;
    for (const LightCandidate& c : b.candidates) {
        if (c.skirt)
            continue;
        CandidateShape shape;
        SphericalHarmonics sh;
        Light light = measureCandidate(pano, c, b, shape, sh);
        const double needed = light.saturated ? opt.min_contrast_saturated : opt.min_contrast;
        // An unresolved light (a few pixels) has no measurable profile: contrast alone decides.
        const bool resolved = shape.core_pixels > kUnresolvedCorePixels;
        // A lit surface is never many times brighter than the room (its radiance is bounded by
        // the light falling on it), so a very strong contrast needs no sharp edge: a glaring sun
        // in a photographed sky is a soft blob.
        const bool sharp = !resolved || light.saturated || shape.flatness >= opt.min_flatness ||
                           shape.contrast >= opt.strong_contrast;
        const bool big_enough = !light.saturated || shape.core_pixels >= kMinSaturatedCorePixels;
        if (light.solid_angle_sr > 0.0 && shape.contrast >= needed && sharp && big_enough) {
            lights.push_back(light);
            LightRemoval removal{sh, {}};
            const glm::vec3 ring_background(shape.background);
            removal.pixels.reserve(b.aperture_index.size());
            for (const int pixel : b.aperture_index)
                removal.pixels.emplace_back(pixel, ring_background);
            excess_sh.push_back(std::move(removal));
        } else if (light.solid_angle_sr > 0.0) {
            char detail[160];
            if (shape.contrast < needed)
                std::snprintf(detail, sizeof detail, "contrast %.2f < %.2f", shape.contrast, needed);
            else if (!sharp)
                std::snprintf(detail, sizeof detail, "soft edges: flatness %.2f < %.2f", shape.flatness, opt.min_flatness);
            else
                std::snprintf(detail, sizeof detail, "clipped core of %d px (a glint)", shape.core_pixels);
            est.rejected.push_back({light, RejectionReason::Glare, detail});
        }
    }
    sortByIrradiance(lights, excess_sh);
    mergeCloseLights(lights, excess_sh, equirect::radians(opt.merge_angle_deg));

    // A clipped light's power is unknown (its radiance is a lower bound), so the power rule
    // cannot judge it: clipped lights are kept (docs/lights.md discusses what that costs in LDR).
    for (std::size_t k = lights.size(); k-- > 0;) {
        if (!lights[k].saturated && lights[k].irradiance < min_power) {
            char detail[160];
            std::snprintf(detail, sizeof detail, "%.2g%% of the map's irradiance < %.2g%%",
                          100.0 * lights[k].irradiance / std::max(stats.total_irradiance, 1e-300), 100.0 * opt.min_power_fraction);
            est.rejected.push_back({lights[k], RejectionReason::Weak, detail});
            lights.erase(lights.begin() + static_cast<std::ptrdiff_t>(k));
            excess_sh.erase(excess_sh.begin() + static_cast<std::ptrdiff_t>(k));
        }
    }
    sortByIrradiance(lights, excess_sh);
    if (static_cast<int>(lights.size()) > opt.max_lights) {
        for (std::size_t k = static_cast<std::size_t>(opt.max_lights); k < lights.size(); ++k)
            est.rejected.push_back({lights[k], RejectionReason::TooMany, "beyond max_lights = " + std::to_string(opt.max_lights)});
        lights.resize(static_cast<std::size_t>(opt.max_lights));
        excess_sh.resize(static_cast<std::size_t>(opt.max_lights));
    }
    for (Light& l : lights)
        l.relative_intensity = stats.mean > 0.0 ? l.intensity / stats.mean : 0.0;
    // The ambient: the map without the lights that are reported (the others stay in it).
    if (!excess_sh.empty())
        est.ambient_sh = ambientSh(pano, excess_sh, b); // else it stays the whole map's
    est.lights = std::move(lights);
    return est;
}

} // namespace lumis::detail
