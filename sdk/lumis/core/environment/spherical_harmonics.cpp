#include <lumis/core/environment/spherical_harmonics.hpp>

#include <lumis/core/error.hpp>
#include <lumis/core/image/detail/working_image.hpp> // workingScale
#include <lumis/core/sphere/equirect.hpp>

#include <opencv2/core.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

namespace lumis {
namespace {

using equirect::kPi;

// The basis constants, exactly (the header lists them rounded to 6 digits).
constexpr double kY00 = 0.28209479177387814; // 1 / (2√π)
constexpr double kY1 = 0.48860251190291992;  // √(3 / 4π)
constexpr double kY2 = 1.09254843059207907;  // √(15 / 4π)   (xy, yz, xz)
constexpr double kY20 = 0.31539156525252005; // √(5 / 16π)   (3z² − 1)
constexpr double kY22 = 0.54627421529603953; // √(15 / 16π)  (x² − y²)

// Clamped-cosine convolution per band (Ramamoorthi & Hanrahan 2001).
constexpr double kA0 = kPi;
constexpr double kA1 = 2.0 * kPi / 3.0;
constexpr double kA2 = kPi / 4.0;

// How a pixel is integrated. A pixel is taken to hold constant radiance over its footprint
// [az_i ± δ/2] × [el_bottom, el_top], δ = 2π/W, and each basis function is integrated exactly over
// that footprint. Every basis function is g(az)·h(el) with g ∈ {1, cos az, sin az, cos 2az,
// sin 2az}, so the footprint integral is (∫g daz)(∫h cos el del):
//   ∫g over a column = δ·κ·g(az_i), κ = 1, sinc(δ/2), sinc(δ) for the bands 0, 1, 2 of g;
//   ∫h cos el del over a row has a closed form (below), and sums over rows telescope.
// A row's contribution is therefore its five azimuthal sums Σ L g(az_i) times six row weights.
struct RowWeights {
    double w0;   // δ ∫ cos el           = the exact pixel solid angle
    double wz;   // δ ∫ sin el cos el
    double w20;  // δ ∫ (3 sin² el − 1) cos el
    double wc;   // δ κ1 ∫ cos el · cos el
    double wcz;  // δ κ1 ∫ cos el sin el · cos el
    double wcc;  // δ κ2 ∫ cos² el · cos el
};

// Columns per SIMD block: a multiple of 3 (RGB interleaved), so lane m always holds channel m % 3.
constexpr int kLanes = 12;

struct ProjectionTables {
    int width = 0;
    int height = 0;
    bool quarter_fold = false; // width % 4 == 0: the fast path below applies
    // cos az, sin az, cos 2az, sin 2az. Fast path: the first quarter of the columns, each value
    // repeated for R, G, B. Other widths: every column, once, in double.
    std::array<std::vector<float>, 4> quarter;
    std::array<std::vector<double>, 4> column;
    std::vector<RowWeights> rows;

    void build(int w, int h);
};

void ProjectionTables::build(int w, int h)
{
    width = w;
    height = h;
    quarter_fold = w % 4 == 0;
    const double delta = 2.0 * kPi / w;
    const double kappa1 = std::sin(delta / 2.0) / (delta / 2.0);
    const double kappa2 = std::sin(delta) / delta;

    rows.resize(static_cast<std::size_t>(h));
    for (int j = 0; j < h; ++j) {
        const double t = kPi * (0.5 - static_cast<double>(j) / h);
        const double b = kPi * (0.5 - static_cast<double>(j + 1) / h);
        const double st = std::sin(t), sb = std::sin(b), ct = std::cos(t), cb = std::cos(b);
        RowWeights& r = rows[static_cast<std::size_t>(j)];
        r.w0 = equirect::pixelSolidAngle(j, w, h);
        r.wz = delta * 0.5 * (st * st - sb * sb);
        r.w20 = delta * ((st * st * st - st) - (sb * sb * sb - sb));
        r.wc = delta * kappa1 * ((t - b) / 2.0 + (std::sin(2.0 * t) - std::sin(2.0 * b)) / 4.0);
        r.wcz = delta * kappa1 * (cb * cb * cb - ct * ct * ct) / 3.0;
        r.wcc = delta * kappa2 * ((st - st * st * st / 3.0) - (sb - sb * sb * sb / 3.0));
    }

    const auto fill = [w](auto& tables, int columns, int repeat) {
        using T = typename std::decay_t<decltype(tables[0])>::value_type;
        const auto n = static_cast<std::size_t>(columns * repeat);
        for (auto& v : tables)
            v.resize(n);
        for (std::size_t k = 0; k < n; ++k) {
            const double az = 2.0 * kPi * ((static_cast<double>(k / static_cast<std::size_t>(repeat)) + 0.5) / w - 0.5);
            const std::array<double, 4> v = {std::cos(az), std::sin(az), std::cos(2.0 * az), std::sin(2.0 * az)};
            for (std::size_t f = 0; f < 4; ++f)
                tables[f][k] = static_cast<T>(v[f]);
        }
    };
    if (quarter_fold)
        fill(quarter, w / 4, 3);
    else
        fill(column, w, 1);
}

// Tables for a size, built once and reused by later frames. Per thread, so no locking: a few
// sizes (full resolution, a working resolution) stay cached at once.
const ProjectionTables& tablesFor(int width, int height)
{
    constexpr std::size_t kCached = 4;
    thread_local std::vector<ProjectionTables> cache(kCached);
    thread_local std::size_t next = 0;
    for (const ProjectionTables& t : cache)
        if (t.width == width && t.height == height)
            return t;
    ProjectionTables& t = cache[next];
    next = (next + 1) % kCached;
    t.build(width, height);
    return t;
}

// The five azimuthal sums of one row, per channel.
struct RowSums {
    glm::dvec3 sum, cos_az, sin_az, cos_2az, sin_2az;
};

template <typename Lanes>
glm::dvec3 channelSums(const Lanes& lanes)
{
    glm::dvec3 s(0.0);
    for (int m = 0; m < kLanes; ++m)
        s[m % 3] += static_cast<double>(lanes[m]);
    return s;
}

// Width divisible by 4. Columns i, i + W/4, i + W/2, i + 3W/4 are 90° apart in azimuth, so one
// quarter of the tables serves all four (cos(az + π/2) = −sin az, …), and folding the row first
// halves the multiplications: with s = L(i) + L(i+W/2), d = L(i) − L(i+W/2) (and s', d' for
// the column a quarter on), band 1 only sees d, d' and band 2 only t = s − s'. A constant row
// folds to exact zeros, so its higher bands are exactly 0. Plain arrays, no branches: GCC
// vectorises the lane loop; the band sums are float within a row (W/16 terms a lane), the
// total and every sum across rows are double.
RowSums rowSumsQuarterFold(const float* row, const ProjectionTables& t)
{
    const int n = 3 * (t.width / 4); // floats in a quarter row
    const float* q0 = row;
    const float* q1 = row + n;
    const float* q2 = row + 2 * n;
    const float* q3 = row + 3 * n;
    const float* ca = t.quarter[0].data();
    const float* sa = t.quarter[1].data();
    const float* c2 = t.quarter[2].data();
    const float* s2 = t.quarter[3].data();
    double sum[kLanes] = {};
    float c1a[kLanes] = {}, s1a[kLanes] = {}, c2a[kLanes] = {}, s2a[kLanes] = {};
    const auto body = [&](int k, int m) {
        const float s0 = q0[k] + q2[k], d0 = q0[k] - q2[k];
        const float s1 = q1[k] + q3[k], d1 = q1[k] - q3[k];
        const float tt = s0 - s1;
        sum[m] += static_cast<double>(s0 + s1);
        c1a[m] += d0 * ca[k] - d1 * sa[k];
        s1a[m] += d0 * sa[k] + d1 * ca[k];
        c2a[m] += tt * c2[k];
        s2a[m] += tt * s2[k];
    };
    int k0 = 0;
    for (; k0 + kLanes <= n; k0 += kLanes)
        for (int m = 0; m < kLanes; ++m)
            body(k0 + m, m);
    for (int m = 0; k0 + m < n; ++m)
        body(k0 + m, m);
    return {channelSums(sum), channelSums(c1a), channelSums(s1a), channelSums(c2a), channelSums(s2a)};
}

// Any even width (the height is odd): every column, in double.
RowSums rowSumsGeneric(const float* row, const ProjectionTables& t)
{
    RowSums r{};
    for (int i = 0; i < t.width; ++i) {
        const glm::dvec3 l(row[3 * i], row[3 * i + 1], row[3 * i + 2]);
        const auto c = static_cast<std::size_t>(i);
        r.sum += l;
        r.cos_az += l * t.column[0][c];
        r.sin_az += l * t.column[1][c];
        r.cos_2az += l * t.column[2][c];
        r.sin_2az += l * t.column[3][c];
    }
    return r;
}

bool isFinite(const glm::dvec3& v) { return std::isfinite(v.x + v.y + v.z); }

bool isFinite(const RowSums& r)
{
    return isFinite(r.sum) && isFinite(r.cos_az) && isFinite(r.sin_az) && isFinite(r.cos_2az) && isFinite(r.sin_2az);
}

// A pixel is used when all three channels are finite (a finite 3e38 is a value, not an error).
bool isFinitePixel(const float* p) { return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]); }

// The exact row sums, in double: for a row whose float sums overflowed (values near FLT_MAX, or
// ones that cancel) or that holds NaN/Inf, which are skipped and counted.
RowSums rowSumsExact(const float* row, int width, long long& nonfinite)
{
    RowSums r{};
    for (int i = 0; i < width; ++i) {
        const float* p = row + 3 * i;
        if (!isFinitePixel(p)) {
            ++nonfinite;
            continue;
        }
        const glm::dvec3 l(p[0], p[1], p[2]);
        const double az = 2.0 * kPi * ((i + 0.5) / width - 0.5);
        r.sum += l;
        r.cos_az += l * std::cos(az);
        r.sin_az += l * std::sin(az);
        r.cos_2az += l * std::cos(2.0 * az);
        r.sin_2az += l * std::sin(2.0 * az);
    }
    return r;
}

// The projection of a CV_32FC3 grid, every pixel. A row whose fast float sums are not finite
// (NaN/Inf, or float overflow; clean rows cost nothing extra) is redone exactly in double.
SphericalHarmonics projectGrid(const cv::Mat& rgb, long long& nonfinite)
{
    const ProjectionTables& t = tablesFor(rgb.cols, rgb.rows);
    const auto sums = t.quarter_fold ? rowSumsQuarterFold : rowSumsGeneric;
    std::array<glm::dvec3, 9> c{};
    for (int j = 0; j < rgb.rows; ++j) {
        const float* row = rgb.ptr<float>(j);
        RowSums r = sums(row, t);
        if (!isFinite(r))
            r = rowSumsExact(row, rgb.cols, nonfinite);
        const RowWeights& w = t.rows[static_cast<std::size_t>(j)];
        c[0] += w.w0 * r.sum;
        c[1] += w.wc * r.cos_az;         // y  = cos az cos el
        c[2] += w.wz * r.sum;            // z  = sin el
        c[3] += w.wc * r.sin_az;         // x  = sin az cos el
        c[4] += 0.5 * w.wcc * r.sin_2az; // xy = ½ sin 2az cos² el
        c[5] += w.wcz * r.cos_az;        // yz = cos az cos el sin el
        c[6] += w.w20 * r.sum;           // 3z² − 1
        c[7] += w.wcz * r.sin_az;        // xz = sin az cos el sin el
        c[8] -= w.wcc * r.cos_2az;       // x² − y² = −cos 2az cos² el
    }
    constexpr std::array<double, 9> k = {kY00, kY1, kY1, kY1, kY2, kY2, kY20, kY2, kY22};
    SphericalHarmonics sh;
    for (std::size_t i = 0; i < 9; ++i)
        sh.coefficients[i] = k[i] * c[i];
    return sh;
}

// The working copy for max_width: s × s blocks averaged with each source row weighted by its
// solid angle, so a block holds the mean radiance over its footprint and keeps the flux.
// (WorkingImage's block means weight rows equally, which near the poles, where a block's rows
// differ most in solid angle, multiplies a small light's flux by up to 2.8 at the zenith.)
// NaN/Inf pixels count as black, as at full resolution.
void blockAverage(const cv::Mat& rgb, int s, const ProjectionTables& source, cv::Mat& out, ShProjectionCounts& counts)
{
    const int n = 3 * rgb.cols;
    out.create(rgb.rows / s, rgb.cols / s, CV_32FC3);
    thread_local std::vector<float> sum;
    sum.resize(static_cast<std::size_t>(n));
    for (int by = 0; by < out.rows; ++by) {
        double total = 0.0;
        for (int dy = 0; dy < s; ++dy)
            total += source.rows[static_cast<std::size_t>(by * s + dy)].w0;
        const auto weight = [&](int dy) { return source.rows[static_cast<std::size_t>(by * s + dy)].w0 / (total * s); };
        float check = 0.0f; // 0 unless a NaN/Inf (or a float overflow) reached a block
        {
            for (int dy = 0; dy < s; ++dy) {
                const float* row = rgb.ptr<float>(by * s + dy);
                const auto w = static_cast<float>(weight(dy));
                float* acc = sum.data();
                if (dy == 0)
                    for (int k = 0; k < n; ++k)
                        acc[k] = w * row[k];
                else
                    for (int k = 0; k < n; ++k)
                        acc[k] += w * row[k];
            }
            auto* o = out.ptr<cv::Vec3f>(by);
            for (int bx = 0; bx < out.cols; ++bx) {
                cv::Vec3f v(0.0f, 0.0f, 0.0f);
                const float* b = sum.data() + 3 * bx * s;
                for (int k = 0; k < 3 * s; k += 3)
                    v += cv::Vec3f(b[k], b[k + 1], b[k + 2]);
                o[bx] = v;
                check += v[0] * 0.0f + v[1] * 0.0f + v[2] * 0.0f; // NaN for NaN/Inf, else 0
            }
        }
        if (check == 0.0f)
            continue;
        // Exactly, in double: NaN/Inf pixels count as black (and are counted); a mean beyond
        // float's range (only values within rounding of FLT_MAX) saturates at FLT_MAX, counted.
        auto* o = out.ptr<cv::Vec3f>(by);
        for (int bx = 0; bx < out.cols; ++bx) {
            double v[3] = {0.0, 0.0, 0.0};
            for (int dy = 0; dy < s; ++dy) {
                const float* p = rgb.ptr<float>(by * s + dy) + 3 * bx * s;
                const double w = weight(dy);
                for (int dx = 0; dx < s; ++dx, p += 3) {
                    if (!isFinitePixel(p)) {
                        ++counts.nonfinite;
                        continue;
                    }
                    for (int c = 0; c < 3; ++c)
                        v[c] += w * p[c];
                }
            }
            for (int c = 0; c < 3; ++c) {
                constexpr double kMax = std::numeric_limits<float>::max();
                if (std::abs(v[c]) > kMax) {
                    ++counts.saturated;
                    v[c] = std::copysign(kMax, v[c]);
                }
                o[bx][c] = static_cast<float>(v[c]);
            }
        }
    }
}

} // namespace

SphericalHarmonics& SphericalHarmonics::operator+=(const SphericalHarmonics& o)
{
    for (std::size_t i = 0; i < 9; ++i)
        coefficients[i] += o.coefficients[i];
    return *this;
}

SphericalHarmonics& SphericalHarmonics::operator-=(const SphericalHarmonics& o)
{
    for (std::size_t i = 0; i < 9; ++i)
        coefficients[i] -= o.coefficients[i];
    return *this;
}

SphericalHarmonics& SphericalHarmonics::operator*=(double s)
{
    for (glm::dvec3& c : coefficients)
        c *= s;
    return *this;
}

std::array<double, 9> shBasis(const glm::dvec3& d)
{
    return {kY00,
            kY1 * d.y,
            kY1 * d.z,
            kY1 * d.x,
            kY2 * d.x * d.y,
            kY2 * d.y * d.z,
            kY20 * (3.0 * d.z * d.z - 1.0),
            kY2 * d.x * d.z,
            kY22 * (d.x * d.x - d.y * d.y)};
}

void addToSh(SphericalHarmonics& sh, const glm::dvec3& direction, const glm::dvec3& rgb, double solid_angle)
{
    const std::array<double, 9> y = shBasis(direction);
    for (std::size_t i = 0; i < 9; ++i)
        sh.coefficients[i] += rgb * (solid_angle * y[i]);
}

SphericalHarmonics projectToSh(const cv::Mat& equirect_rgb, const ShProjectionOptions& options, long long* nonfinite)
{
    ShProjectionCounts counts;
    SphericalHarmonics sh = projectToSh(equirect_rgb, options, counts);
    if (nonfinite)
        *nonfinite = counts.nonfinite;
    return sh;
}

SphericalHarmonics projectToSh(const cv::Mat& equirect_rgb, const ShProjectionOptions& options, ShProjectionCounts& counts)
{
    counts = {};
    if (equirect_rgb.empty())
        throw Error("projectToSh: the radiance map is empty");
    if (equirect_rgb.type() != CV_32FC3)
        throw Error("projectToSh: the radiance map must be CV_32FC3 (3-channel float linear RGB), got " +
                    cv::typeToString(equirect_rgb.type()));
    if (equirect_rgb.cols != 2 * equirect_rgb.rows)
        throw Error("projectToSh: the radiance map must be an equirectangular panorama with width = 2 x height, got " +
                    std::to_string(equirect_rgb.cols) + "x" + std::to_string(equirect_rgb.rows));

    const int scale = workingScale(equirect_rgb.cols, equirect_rgb.rows, options.max_width);
    if (scale > 1) {
        thread_local cv::Mat reduced;
        blockAverage(equirect_rgb, scale, tablesFor(equirect_rgb.cols, equirect_rgb.rows), reduced, counts);
        long long none = 0; // the block means are finite
        return projectGrid(reduced, none);
    }
    return projectGrid(equirect_rgb, counts.nonfinite);
}

glm::dvec3 shIrradiance(const SphericalHarmonics& sh, const glm::dvec3& normal)
{
    constexpr std::array<double, 9> a = {kA0, kA1, kA1, kA1, kA2, kA2, kA2, kA2, kA2};
    const std::array<double, 9> y = shBasis(normal);
    glm::dvec3 e(0.0);
    for (std::size_t i = 0; i < 9; ++i)
        e += sh.coefficients[i] * (a[i] * y[i]);
    return e;
}

glm::dvec3 shRadiance(const SphericalHarmonics& sh, const glm::dvec3& direction)
{
    const std::array<double, 9> y = shBasis(direction);
    glm::dvec3 l(0.0);
    for (std::size_t i = 0; i < 9; ++i)
        l += sh.coefficients[i] * y[i];
    return l;
}

SphericalHarmonics windowSh(const SphericalHarmonics& sh, double strength)
{
    SphericalHarmonics out = sh;
    for (int l = 1; l <= 2; ++l) {
        const double x = kPi * l / 3.0;
        const double factor = std::pow(std::sin(x) / x, strength);
        const std::size_t first = static_cast<std::size_t>(l * l);
        for (std::size_t i = first; i < first + static_cast<std::size_t>(2 * l + 1); ++i)
            out.coefficients[i] *= factor;
    }
    return out;
}

} // namespace lumis
