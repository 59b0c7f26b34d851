// Sphere mode, step 2: measuring one light at full resolution, like aperture photometry in
// astronomy: the background comes from the median of a ring around the light and is
// subtracted inside the aperture, so the light's irradiance does not depend on where its region
// is cut, and a lit wall next to a lamp does not pull its centre.
#include <lumis/core/image/color.hpp>
#include <lumis/core/lights/detail/detectors.hpp>
#include <lumis/core/lights/detail/light_properties.hpp>
#include <lumis/core/sphere/equirect.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace lumis::detail {
namespace {

float median(std::vector<float>& v)
{
    if (v.empty())
        return 0.0f;
    auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
    std::nth_element(v.begin(), mid, v.end());
    return *mid;
}

} // namespace

Light measureCandidate(const Panorama& pano, const LightCandidate& c, DetectionBuffers& b,
                       CandidateShape& shape, SphericalHarmonics& excess_sh)
{
    const WorkingImage& work = b.work;
    const int ww = work.mean_rgb.cols;
    const int s = work.scale;
    const int* owner = b.owner.ptr<int>(0);

    // Background: per-channel median of the working pixels in a ring just outside the aperture.
    const double pixel = equirect::kPi / work.mean_rgb.rows;
    const double ring_outer = c.aperture + std::max(c.aperture, 3.0 * pixel);
    const double cos_aperture = std::cos(c.aperture);
    b.ring_r.clear();
    b.ring_g.clear();
    b.ring_b.clear();
    sphericalCapSpans(b.work_grid, c.centre, ring_outer, b.spans);
    forEachPixel(b.spans, ww, [&](int i, int j) {
        if (glm::dot(b.work_grid.direction(i, j), c.centre) >= cos_aperture)
            return;
        const cv::Vec3f& m = work.mean_rgb.at<cv::Vec3f>(j, i);
        b.ring_r.push_back(m[0]);
        b.ring_g.push_back(m[1]);
        b.ring_b.push_back(m[2]);
    });
    const glm::dvec3 bg(median(b.ring_r), median(b.ring_g), median(b.ring_b));
    const double bg_y = color::luminance(static_cast<float>(bg.r), static_cast<float>(bg.g),
                                         static_cast<float>(bg.b));

    // Aperture, full resolution: pixels not owned by another candidate.
    excess_sh = {};
    const int w = pano.width();
    sphericalCapSpans(b.full_grid, c.centre, c.aperture, b.spans);
    b.aperture_index.clear();
    b.aperture_luminance.clear();
    glm::dvec3 excess(0.0);
    float peak = 0.0f;
    forEachPixel(b.spans, w, [&](int i, int j) {
        const int o = owner[(j / s) * ww + i / s];
        if (o != 0 && o != c.owner)
            return;
        const float* p = pano.rgb.ptr<float>(j) + 3 * i;
        if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
            return; // NaN/Inf: ignored (counted by the working pass); a finite 3e38 is a value
        const float r = std::max(p[0], 0.0f), g = std::max(p[1], 0.0f), bl = std::max(p[2], 0.0f);
        // In double: three channels near FLT_MAX must not sum past it.
        const auto y = static_cast<float>(std::min(static_cast<double>(color::kLumaR) * r + static_cast<double>(color::kLumaG) * g +
                                                       static_cast<double>(color::kLumaB) * bl,
                                                   static_cast<double>(std::numeric_limits<float>::max())));
        const glm::dvec3 pixel_excess = glm::dvec3(r, g, bl) - bg;
        excess += pixel_excess * b.full_grid.solidAngle(j);
        addToSh(excess_sh, b.full_grid.direction(i, j), pixel_excess, b.full_grid.solidAngle(j));
        peak = std::max(peak, y);
        b.aperture_index.push_back(j * w + i);
        b.aperture_luminance.push_back(y);
    });

    // Core: the pixels above half the peak over the background. For a uniform disc that is the
    // disc itself (edge pixels more than half covered), so its centre is unbiased. The plateau
    // (pixels above 90 % of the peak) gives the disc's radiance.
    const double level = bg_y + 0.5 * (peak - bg_y);
    const double plateau_level = bg_y + 0.9 * (peak - bg_y);
    double plateau_sum = 0.0;
    int plateau_pixels = 0;
    const float clip = 0.999f * pano.clip_level;
    glm::dvec3 centre_sum(0.0);
    double area = 0.0, radiance_sum = 0.0;
    int core_pixels = 0;
    bool saturated = false;
    for (std::size_t k = 0; k < b.aperture_index.size(); ++k) {
        const double y = b.aperture_luminance[k];
        if (y < level)
            continue;
        const int i = b.aperture_index[k] % w;
        const int j = b.aperture_index[k] / w;
        const double d_omega = b.full_grid.solidAngle(j);
        area += d_omega;
        ++core_pixels;
        radiance_sum += y * d_omega;
        centre_sum += (y - bg_y) * d_omega * b.full_grid.direction(i, j);
        if (y >= plateau_level) {
            plateau_sum += y - bg_y;
            ++plateau_pixels;
        }
        if (!saturated && pano.isLowDynamicRange()) {
            const float* p = pano.rgb.ptr<float>(j) + 3 * i;
            saturated = std::max({p[0], p[1], p[2]}) >= clip;
        }
    }

    // Area of the flat disc that delivers the measured excess at the plateau radiance: exact for
    // a uniform disc whatever the pixel grid (the half-maximum area is quantised in whole rows
    // at the poles), and the equivalent disc of a light with a soft profile.
    const double plateau = plateau_pixels > 0 ? plateau_sum / plateau_pixels : 0.0;
    const double excess_y = color::kLumaR * excess.r + color::kLumaG * excess.g + color::kLumaB * excess.b;
    const double solid_angle = plateau > 0.0 && excess_y > 0.0 ? excess_y / plateau : area;
    const double core_mean = area > 0.0 ? radiance_sum / area : 0.0;

    Light light;
    light.direction = glm::length(centre_sum) > 0.0 ? centre_sum : c.centre;
    light.solid_angle_sr = solid_angle;
    light.intensity = bg_y + plateau;
    // The excess over the background, plus the background the light's disc hides: L·Ω for a disc.
    light.irradiance_rgb = excess + bg * solid_angle;
    light.saturated = saturated;
    completeLight(light);
    shape.contrast = bg_y > 0.0 ? core_mean / bg_y : std::numeric_limits<double>::infinity();
    shape.flatness = peak > bg_y ? (core_mean - bg_y) / (peak - bg_y) : 0.0;
    shape.core_pixels = core_pixels;
    shape.background = bg;
    return light;
}

} // namespace lumis::detail
