#include "support/synthetic_panorama.hpp"

#include <lumis/core/error.hpp>
#include <lumis/core/image/color.hpp>
#include <lumis/core/sphere/equirect.hpp>

#include <glm/geometric.hpp>
#include <opencv2/core.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace lumis::test {

namespace {

using equirect::kPi;

// Portable uniform number in (0, 1) from a 32-bit generator (std::uniform_real_distribution is not
// specified bit-exactly across standard libraries; this is).
double uniform01(std::mt19937& gen) { return (static_cast<double>(gen()) + 0.5) / 4294967296.0; }

glm::dvec3 randomUnitVector(std::mt19937& gen)
{
    const double z = 2.0 * uniform01(gen) - 1.0;
    const double phi = 2.0 * kPi * uniform01(gen);
    const double s = std::sqrt(std::max(0.0, 1.0 - z * z));
    return {s * std::cos(phi), s * std::sin(phi), z};
}

// ---------------------------------------------------------------------------------------------
// Textured background: a smooth scalar field defined on the sphere (never in pixel space), so it
// is continuous across the seam and at the poles.

// A smooth lobe with compact support: a·(1 − t)³ for t = (1 − d·c)/h < 1, else 0 (C² at the edge,
// cheap: no transcendental per pixel). Its angular radius is acos(1 − h).
struct Blob {
    glm::dvec3 centre;
    double elevation; // of the centre, for culling whole rows
    double inv_h;
    double h;
    double amplitude;
};

struct Stripe {
    glm::dvec3 axis;
    double frequency; // radians of phase per unit of d·axis
    double phase;
    double amplitude;
};

struct TextureField {
    std::vector<Blob> blobs;
    std::vector<Stripe> stripes;

    explicit TextureField(std::uint32_t seed)
    {
        std::mt19937 gen(seed);
        constexpr int kBlobs = 40;
        constexpr int kStripes = 4;
        blobs.reserve(kBlobs);
        for (int b = 0; b < kBlobs; ++b) {
            Blob blob;
            blob.centre = randomUnitVector(gen);
            blob.elevation = equirect::elevationOf(blob.centre);
            const double radius = equirect::radians(20.0 + 60.0 * uniform01(gen)); // 20° .. 80°
            blob.h = 1.0 - std::cos(radius);
            blob.inv_h = 1.0 / blob.h;
            blob.amplitude = 2.0 * uniform01(gen) - 1.0;
            blobs.push_back(blob);
        }
        stripes.reserve(kStripes);
        for (int s = 0; s < kStripes; ++s) {
            Stripe stripe;
            stripe.axis = randomUnitVector(gen);
            stripe.frequency = 4.0 + 10.0 * uniform01(gen);
            stripe.phase = 2.0 * kPi * uniform01(gen);
            stripe.amplitude = 0.1 + 0.2 * uniform01(gen);
            stripes.push_back(stripe);
        }
    }

    // Blobs whose support meets the parallel at `elevation` (the largest d·c on it is cos(el − el_c)).
    void blobsNear(double elevation, std::vector<const Blob*>& out) const
    {
        out.clear();
        for (const Blob& b : blobs)
            if (1.0 - std::cos(elevation - b.elevation) < b.h)
                out.push_back(&b);
    }

    double operator()(const glm::dvec3& d, const std::vector<const Blob*>& active) const
    {
        double f = 0.0;
        for (const Blob* b : active) {
            const double t = (1.0 - glm::dot(d, b->centre)) * b->inv_h;
            if (t < 1.0) {
                const double w = 1.0 - t;
                f += b->amplitude * w * w * w;
            }
        }
        for (const Stripe& s : stripes)
            f += s.amplitude * std::sin(s.frequency * glm::dot(d, s.axis) + s.phase);
        return f;
    }
};

void renderTextured(cv::Mat& image, const SyntheticScene& scene)
{
    const int width = image.cols;
    const int height = image.rows;
    const TextureField field(scene.seed);

    std::vector<double> sin_az(width), cos_az(width);
    for (int i = 0; i < width; ++i) {
        const double az = 2.0 * kPi * ((i + 0.5) / width - 0.5);
        sin_az[i] = std::sin(az);
        cos_az[i] = std::cos(az);
    }
    cv::Mat values(height, width, CV_64FC1);
    cv::parallel_for_(cv::Range(0, height), [&](const cv::Range& rows) {
        std::vector<const Blob*> active;
        for (int j = rows.start; j < rows.end; ++j) {
            const double el = kPi * (0.5 - (j + 0.5) / height);
            field.blobsNear(el, active);
            const double ce = std::cos(el);
            const double se = std::sin(el);
            auto* row = values.ptr<double>(j);
            for (int i = 0; i < width; ++i)
                row[i] = field(glm::dvec3(sin_az[i] * ce, cos_az[i] * ce, se), active);
        }
    });

    double fmin = 0.0;
    double fmax = 0.0;
    cv::minMaxLoc(values, &fmin, &fmax);
    const double log_contrast = std::log(std::max(scene.texture_contrast, 1.0));
    const double span = fmax - fmin;
    const double scale = span > 0.0 ? log_contrast / span : 0.0;

    // texture t in [1, contrast]; then scale so the solid-angle-weighted mean is `background`.
    double weighted_sum = 0.0;
    double total_weight = 0.0;
    for (int j = 0; j < height; ++j) {
        auto* row = values.ptr<double>(j);
        double row_sum = 0.0;
        for (int i = 0; i < width; ++i) {
            row[i] = std::exp(scale * (row[i] - fmin));
            row_sum += row[i];
        }
        const double omega = equirect::pixelSolidAngle(j, width, height);
        weighted_sum += omega * row_sum;
        total_weight += omega * width;
    }
    const double mean = weighted_sum / total_weight;
    const glm::dvec3 gain = scene.background / mean;

    for (int j = 0; j < height; ++j) {
        const auto* src = values.ptr<double>(j);
        auto* dst = image.ptr<cv::Vec3f>(j);
        for (int i = 0; i < width; ++i) {
            dst[i] = cv::Vec3f(static_cast<float>(gain.x * src[i]),
                               static_cast<float>(gain.y * src[i]),
                               static_cast<float>(gain.z * src[i]));
        }
    }
}

void renderNoisy(cv::Mat& image, const SyntheticScene& scene)
{
    std::mt19937 gen(scene.seed);
    for (int j = 0; j < image.rows; ++j) {
        auto* dst = image.ptr<cv::Vec3f>(j);
        for (int i = 0; i < image.cols; ++i) {
            const double n = 1.0 + scene.noise_amplitude * (2.0 * uniform01(gen) - 1.0);
            dst[i] = cv::Vec3f(static_cast<float>(scene.background.x * n),
                               static_cast<float>(scene.background.y * n),
                               static_cast<float>(scene.background.z * n));
        }
    }
}

// Sky: 0.5× at the horizon rising smoothly to 2× at the zenith; ground 0.3×; a smoothstep band
// just below the horizon joins the two continuously.
double skyFactor(double elevation)
{
    constexpr double kBand = 5.0 * kPi / 180.0;
    if (elevation >= 0.0)
        return 0.5 + 1.5 * std::sin(elevation);
    if (elevation <= -kBand)
        return 0.3;
    const double t = (elevation + kBand) / kBand; // 0 at −band, 1 at the horizon
    return 0.3 + 0.2 * t * t * (3.0 - 2.0 * t);
}

void renderSkyGradient(cv::Mat& image, const SyntheticScene& scene)
{
    for (int j = 0; j < image.rows; ++j) {
        const double el = kPi * (0.5 - (j + 0.5) / image.rows);
        const double f = skyFactor(el);
        const cv::Vec3f value(static_cast<float>(scene.background.x * f),
                              static_cast<float>(scene.background.y * f),
                              static_cast<float>(scene.background.z * f));
        auto* dst = image.ptr<cv::Vec3f>(j);
        for (int i = 0; i < image.cols; ++i)
            dst[i] = value;
    }
}

// ---------------------------------------------------------------------------------------------
// Disc lights.

struct PreparedLight {
    glm::dvec3 centre;
    double radius;      // r, radians
    double cos_radius;  // sample inside iff d·c ≥ cos r
    double cos_touch;   // pixel may touch iff centre·c ≥ cos(r + half_diag)
    double cos_inside;  // pixel entirely inside iff centre·c ≥ cos(r − half_diag) (> 1: never)
    double touch_angle; // r + half_diag, radians (may exceed π)
    glm::dvec3 radiance;
};

struct Interval {
    double lo;
    double hi;
};

// Solid-angle weight per unit azimuth of an elevation interval.
double weightOf(const Interval& e) { return e.hi > e.lo ? std::sin(e.hi) - std::sin(e.lo) : 0.0; }

Interval intersect(const Interval& a, const Interval& b)
{
    return {std::max(a.lo, b.lo), std::min(a.hi, b.hi)};
}

// Adds `piece` to a union of disjoint intervals, merging where they overlap.
void addToUnion(std::vector<Interval>& set, Interval piece)
{
    std::vector<Interval> merged;
    merged.reserve(set.size() + 1);
    for (const Interval& e : set) {
        if (e.hi < piece.lo || e.lo > piece.hi) {
            merged.push_back(e);
        } else {
            piece.lo = std::min(piece.lo, e.lo);
            piece.hi = std::max(piece.hi, e.hi);
        }
    }
    merged.push_back(piece);
    set.swap(merged);
}

// Elevations in [el_bottom, el_top] on the meridian of azimuth (sin_az, cos_az) that lie inside
// the disc. On that meridian d·c = A cos e + B sin e = ρ cos(e − φ); inside iff ρ cos(e − φ) ≥ cos r.
void meridianCoverage(const PreparedLight& light, double sin_az, double cos_az, double el_bottom,
                      double el_top, std::vector<Interval>& out)
{
    const double a = sin_az * light.centre.x + cos_az * light.centre.y;
    const double b = light.centre.z;
    const double rho = std::sqrt(a * a + b * b);
    const Interval range{el_bottom, el_top};
    if (light.cos_radius <= -rho) { // the whole meridian is inside
        out.push_back(range);
        return;
    }
    if (light.cos_radius >= rho) // (also covers ρ = 0 with r < 90°)
        return;
    const double phi = std::atan2(b, a);
    const double alpha = std::acos(light.cos_radius / rho);
    for (int n = -1; n <= 1; ++n) {
        const double shift = 2.0 * kPi * n;
        const Interval piece = intersect({phi - alpha + shift, phi + alpha + shift}, range);
        if (piece.hi > piece.lo)
            out.push_back(piece);
    }
}

void renderDiscs(cv::Mat& image, const SyntheticScene& scene)
{
    const int width = image.cols;
    const int height = image.rows;
    const int s = scene.supersampling;

    // Conservative bound on the angle from a pixel's centre to any point of its footprint:
    // half the pixel height along the meridian plus at most half its width along the parallel
    // (whose arc length is (π/W)·cos el ≤ π/W).
    const double half_diag = kPi / (2.0 * height) + kPi / width;

    std::vector<PreparedLight> lights;
    lights.reserve(scene.lights.size());
    for (const DiscLight& light : scene.lights) {
        const double r = equirect::radians(light.angular_radius_deg);
        if (!(r > 0.0))
            continue;
        const double len = glm::length(light.direction);
        if (!(len > 0.0) || !std::isfinite(len))
            throw Error("synthetic panorama: disc light direction must be a non-zero vector");
        PreparedLight p;
        p.centre = light.direction / len;
        p.radius = r;
        p.cos_radius = std::cos(std::min(r, kPi));
        p.touch_angle = r + half_diag;
        p.cos_touch = p.touch_angle >= kPi ? -2.0 : std::cos(p.touch_angle);
        p.cos_inside = r > half_diag ? std::cos(std::min(r - half_diag, kPi)) : 2.0;
        p.radiance = light.radiance;
        lights.push_back(p);
    }
    if (lights.empty())
        return;

    // Candidate pixels: union over lights, deduplicated with a mask.
    std::vector<unsigned char> marked(static_cast<std::size_t>(width) * height, 0);
    std::vector<int> candidates;
    const auto consider = [&](int i, int j) {
        const std::size_t idx = static_cast<std::size_t>(j) * width + i;
        if (!marked[idx]) {
            marked[idx] = 1;
            candidates.push_back(static_cast<int>(idx));
        }
    };

    for (const PreparedLight& light : lights) {
        const double el_c = equirect::elevationOf(light.centre);
        const double az_c = equirect::azimuthOf(light.centre);
        const double el_max = el_c + light.touch_angle;
        const double el_min = el_c - light.touch_angle;
        // Row centres el_j = π(0.5 − (j + 0.5)/H)  ⇔  j = (0.5 − el/π) H − 0.5.
        const int j_lo = el_max >= kPi / 2
                             ? 0
                             : std::max(0, static_cast<int>(std::floor((0.5 - el_max / kPi) * height - 0.5)) - 1);
        const int j_hi = el_min <= -kPi / 2
                             ? height - 1
                             : std::min(height - 1,
                                        static_cast<int>(std::ceil((0.5 - el_min / kPi) * height - 0.5)) + 1);
        const double sin_c = std::sin(el_c);
        const double cos_c = std::cos(el_c);
        for (int j = j_lo; j <= j_hi; ++j) {
            const double el = kPi * (0.5 - (j + 0.5) / height);
            const double denom = std::cos(el) * cos_c;
            bool full_row = false;
            double delta = 0.0;
            if (denom < 1e-12) {
                full_row = true;
            } else {
                // Pixel centres on this parallel at azimuth offset Δ from the light have
                // cos(angle) = sin el sin el_c + cos el cos el_c cos Δ (monotonic in |Δ|).
                const double cos_delta = (light.cos_touch - std::sin(el) * sin_c) / denom;
                if (cos_delta > 1.0)
                    continue;
                if (cos_delta <= -1.0)
                    full_row = true;
                else
                    delta = std::acos(cos_delta);
            }
            int i_lo = 0;
            int i_hi = width - 1;
            if (!full_row) {
                // Column centres az_i = 2π((i + 0.5)/W − 0.5)  ⇔  i = (az/2π + 0.5) W − 0.5.
                i_lo = static_cast<int>(std::floor(((az_c - delta) / (2.0 * kPi) + 0.5) * width - 0.5)) - 1;
                i_hi = static_cast<int>(std::ceil(((az_c + delta) / (2.0 * kPi) + 0.5) * width - 0.5)) + 1;
                if (i_hi - i_lo + 1 >= width) {
                    i_lo = 0;
                    i_hi = width - 1;
                }
            }
            for (int i = i_lo; i <= i_hi; ++i) {
                const int col = ((i % width) + width) % width;
                const glm::dvec3 p = equirect::directionFromPixel(col, j, width, height);
                if (glm::dot(p, light.centre) >= light.cos_touch)
                    consider(col, j);
            }
        }
    }

    // Shade candidates. Later lights win per sample.
    const auto shade = [&](const cv::Range& range) {
        std::vector<int> touching;
        std::vector<Interval> pieces;
        std::vector<Interval> covered_union;
        std::vector<double> coverage(lights.size());
        for (int c = range.start; c < range.end; ++c) {
            const int idx = candidates[c];
            const int j = idx / width;
            const int i = idx % width;
            const glm::dvec3 p = equirect::directionFromPixel(i, j, width, height);
            touching.clear();
            for (int k = 0; k < static_cast<int>(lights.size()); ++k)
                if (glm::dot(p, lights[k].centre) >= lights[k].cos_touch)
                    touching.push_back(k);
            if (touching.empty())
                continue;
            auto& px = image.at<cv::Vec3f>(j, i);
            const PreparedLight& last = lights[touching.back()];
            if (glm::dot(p, last.centre) >= last.cos_inside) {
                px = cv::Vec3f(static_cast<float>(last.radiance.x), static_cast<float>(last.radiance.y),
                               static_cast<float>(last.radiance.z));
                continue;
            }
            // Stratified in azimuth (s samples across the pixel), exact in elevation: along a
            // meridian the disc covers elevation intervals, whose solid-angle weight is
            // ∫cos el d el = sin hi − sin lo. This is the s_v → ∞ limit of a cos-weighted grid, and
            // stays exact where a disc's edge runs along a pixel row (discs around a pole).
            const double el_top = kPi * (0.5 - static_cast<double>(j) / height);
            const double el_bottom = kPi * (0.5 - static_cast<double>(j + 1) / height);
            // At least `supersampling` azimuth samples, and enough that ~16 fall across the width
            // of the narrowest touching disc (sub-pixel discs such as a distant sun).
            const double pixel_arc =
                (2.0 * kPi / width) * std::max(std::cos(el_top), std::cos(el_bottom));
            int samples = s;
            for (int k : touching) {
                const double needed = std::ceil(16.0 * pixel_arc / (2.0 * lights[k].radius));
                samples = std::max(samples, static_cast<int>(std::min(needed, 1024.0)));
            }
            std::fill(coverage.begin(), coverage.end(), 0.0);
            for (int a = 0; a < samples; ++a) {
                const double u = (i + (a + 0.5) / samples) / width;
                const double az = 2.0 * kPi * (u - 0.5);
                const double sin_az = std::sin(az);
                const double cos_az = std::cos(az);
                covered_union.clear();
                for (auto it = touching.rbegin(); it != touching.rend(); ++it) {
                    pieces.clear();
                    meridianCoverage(lights[*it], sin_az, cos_az, el_bottom, el_top, pieces);
                    for (const Interval& piece : pieces) {
                        double visible = weightOf(piece);
                        for (const Interval& done : covered_union)
                            visible -= weightOf(intersect(piece, done));
                        coverage[*it] += std::max(0.0, visible);
                    }
                    for (const Interval& piece : pieces)
                        addToUnion(covered_union, piece);
                }
            }
            const double total = samples * (std::sin(el_top) - std::sin(el_bottom));
            if (!(total > 0.0))
                continue;
            const glm::dvec3 bg(px[0], px[1], px[2]);
            glm::dvec3 value(0.0);
            double covered = 0.0;
            for (int k : touching) {
                const double frac = coverage[k] / total;
                covered += frac;
                value += frac * lights[k].radiance;
            }
            value += (1.0 - covered) * bg;
            px = cv::Vec3f(static_cast<float>(value.x), static_cast<float>(value.y),
                           static_cast<float>(value.z));
        }
    };
    cv::parallel_for_(cv::Range(0, static_cast<int>(candidates.size())), shade);
}

} // namespace

Panorama renderSyntheticPanorama(const SyntheticScene& scene)
{
    if (scene.width < 2 || scene.width % 2 != 0)
        throw Error("synthetic panorama: width must be a positive even number, got " +
                    std::to_string(scene.width));
    if (scene.supersampling < 1)
        throw Error("synthetic panorama: supersampling must be at least 1, got " +
                    std::to_string(scene.supersampling));
    const int width = scene.width;
    const int height = width / 2;
    cv::Mat image(height, width, CV_32FC3);

    switch (scene.background_kind) {
    case Background::Uniform:
        image.setTo(cv::Scalar(scene.background.x, scene.background.y, scene.background.z));
        break;
    case Background::Noisy:
        renderNoisy(image, scene);
        break;
    case Background::Textured:
        renderTextured(image, scene);
        break;
    case Background::SkyGradient:
        renderSkyGradient(image, scene);
        break;
    }

    renderDiscs(image, scene);
    return makePanorama(std::move(image), "synthetic panorama");
}

Panorama toLowDynamicRange(const Panorama& hdr, double exposure)
{
    if (hdr.rgb.empty() || hdr.rgb.type() != CV_32FC3)
        throw Error("toLowDynamicRange: panorama '" + hdr.source + "' must be non-empty CV_32FC3");
    std::array<float, 256> decode{};
    for (int q = 0; q < 256; ++q)
        decode[static_cast<std::size_t>(q)] = color::srgbToLinear(static_cast<float>(q) / 255.0f);

    cv::Mat out(hdr.rgb.rows, hdr.rgb.cols, CV_32FC3);
    for (int j = 0; j < hdr.rgb.rows; ++j) {
        const auto* src = hdr.rgb.ptr<cv::Vec3f>(j);
        auto* dst = out.ptr<cv::Vec3f>(j);
        for (int i = 0; i < hdr.rgb.cols; ++i) {
            for (int c = 0; c < 3; ++c) {
                double x = static_cast<double>(src[i][c]) * exposure;
                if (!(x > 0.0))
                    x = 0.0; // also maps NaN to 0
                if (x > 1.0)
                    x = 1.0;
                const float encoded = color::linearToSrgb(static_cast<float>(x));
                const long q = std::lround(static_cast<double>(encoded) * 255.0);
                dst[i][c] = decode[static_cast<std::size_t>(std::clamp(q, 0L, 255L))];
            }
        }
    }
    return makePanorama(std::move(out), "synthetic LDR", 1.0f);
}

double angleBetweenDeg(const glm::dvec3& a, const glm::dvec3& b)
{
    const double la = glm::length(a);
    const double lb = glm::length(b);
    const glm::dvec3 na = la > 0.0 ? a / la : a;
    const glm::dvec3 nb = lb > 0.0 ? b / lb : b;
    return equirect::degrees(std::atan2(glm::length(glm::cross(na, nb)), glm::dot(na, nb)));
}

glm::dvec3 directionFromDegrees(double azimuth_deg, double elevation_deg)
{
    return equirect::directionFromAngles(equirect::radians(azimuth_deg), equirect::radians(elevation_deg));
}

Light makeLight(const glm::dvec3& direction, double irradiance)
{
    Light l;
    l.direction = direction;
    l.irradiance_rgb = glm::dvec3(irradiance);
    l.irradiance = irradiance;
    return l;
}

Frame noisyRoomFrame(const std::vector<DiscLight>& lights, std::uint32_t seed, int width)
{
    SyntheticScene scene;
    scene.width = width;
    scene.background_kind = Background::Noisy;
    scene.background = {0.05, 0.05, 0.05};
    scene.noise_amplitude = 0.05;
    scene.seed = seed;
    scene.lights = lights;
    Frame frame;
    frame.data = renderSyntheticPanorama(scene).rgb;
    frame.format = PixelFormat::RgbFloat;
    frame.width = frame.data.cols;
    frame.height = frame.data.rows;
    frame.sequence = seed;
    return frame;
}

} // namespace lumis::test
