#include "core/environment/specular_prefilter.hpp"

#include "core/error.hpp"

#include <glm/geometric.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

// How: everything happens in cube space (the GGX convolution with n = v = r is rotation
// invariant, so the world ↔ cube rotation does not matter). Level k ≥ 1 has roughness
// r = k / (levels − 1), α = r². Every texel of a level uses the same fixed Hammersley set of GGX
// half vectors h (Karis 2013, "Real Shading in Unreal Engine 4"), precomputed once per level in the
// tangent frame of n = (0, 0, 1): l = 2(n·h)h − n, samples with n·l ≤ 0 dropped, the rest weighted
// by n·l. Filtered importance sampling (Křivánek & Colbert 2008): a sample of pdf(l) = D(h)/4
// (n = v) stands for Ωs = 1 / (N·pdf); it reads the source mip whose texel Ωp·4^lod matches it,
// lod = max(0, ½·log2(Ωs/Ωp) + 1), Ωp = 4π / (6·base²) the solid angle of an average base texel.
// The lookup is bilinear within the face (edges clamp, like sampleCubeMap) and *linear between the
// two nearest mips* (trilinear): since lod depends only on the sample, not the texel, a nearest-mip
// rule would not produce seams, but it would quantise each sample's footprint by up to 2× in width;
// the blend costs a second bilinear fetch (skipped when the lod is clamped at the 1×1 mip).
// Per texel the tangent-space samples are rotated into an orthonormal frame around n built with
// the branchless construction of Duff et al. 2017 ("Building an Orthonormal Basis, Revisited"),
// which is robust at the poles. Rows of all levels are spread over cv::parallel_for_ at once.

namespace lumis {

namespace {

constexpr double kPi = 3.14159265358979323846;

bool isPowerOfTwo(int n) { return n > 0 && (n & (n - 1)) == 0; }

int log2OfPowerOfTwo(int n)
{
    int k = 0;
    while ((1 << k) < n)
        ++k;
    return k;
}

const char* faceName(int face)
{
    static constexpr std::array<const char*, kCubeFaces> kNames{"+X", "-X", "+Y", "-Y", "+Z", "-Z"};
    return kNames[static_cast<std::size_t>(face)];
}

// Van der Corput radical inverse in base 2: the second Hammersley coordinate.
double radicalInverse(std::uint32_t bits)
{
    bits = (bits << 16u) | (bits >> 16u);
    bits = ((bits & 0x55555555u) << 1u) | ((bits & 0xAAAAAAAAu) >> 1u);
    bits = ((bits & 0x33333333u) << 2u) | ((bits & 0xCCCCCCCCu) >> 2u);
    bits = ((bits & 0x0F0F0F0Fu) << 4u) | ((bits & 0xF0F0F0F0u) >> 4u);
    bits = ((bits & 0x00FF00FFu) << 8u) | ((bits & 0xFF00FF00u) >> 8u);
    return static_cast<double>(bits) * 2.3283064365386963e-10; // / 2^32
}

// One GGX sample of a level, in the tangent frame of n = (0, 0, 1).
struct LobeSample {
    float x, y, z;  // the reflected direction l
    float weight;   // n·l / Σ n·l (the weights of a level sum to 1)
    int mip;        // source mip read; mip + 1 too when fraction > 0
    float fraction; // weight of mip + 1
};

std::vector<LobeSample> lobeSamples(double alpha, int samples, int base_size, int mip_count)
{
    const double a2 = alpha * alpha;
    const double base_texel_solid_angle = 4.0 * kPi / (6.0 * base_size * static_cast<double>(base_size));
    const double max_lod = mip_count - 1;
    const auto lodOf = [&](double cos_h) {
        const double d = cos_h * cos_h * (a2 - 1.0) + 1.0;
        const double pdf = a2 / (kPi * d * d) / 4.0; // D(h) / 4
        const double sample_solid_angle = 1.0 / (samples * pdf);
        return std::clamp(0.5 * std::log2(sample_solid_angle / base_texel_solid_angle) + 1.0, 0.0, max_lod);
    };
    const auto make = [&](double x, double y, double z, double weight, double lod) {
        int mip = static_cast<int>(lod);
        double fraction = lod - mip;
        if (mip >= mip_count - 1) {
            mip = mip_count - 1;
            fraction = 0.0;
        }
        return LobeSample{static_cast<float>(x), static_cast<float>(y), static_cast<float>(z), static_cast<float>(weight),
                          mip, static_cast<float>(fraction)};
    };

    std::vector<LobeSample> table;
    table.reserve(static_cast<std::size_t>(samples));
    double total = 0.0;
    for (int i = 0; i < samples; ++i) {
        const double xi1 = (i + 0.5) / samples; // centred Hammersley: midpoints of N strata
        const double xi2 = radicalInverse(static_cast<std::uint32_t>(i));
        const double cos_h = std::sqrt((1.0 - xi1) / (1.0 + (a2 - 1.0) * xi1));
        const double sin_h = std::sqrt(std::max(0.0, 1.0 - cos_h * cos_h));
        const double n_dot_l = 2.0 * cos_h * cos_h - 1.0;
        if (n_dot_l <= 0.0)
            continue;
        const double phi = 2.0 * kPi * xi2;
        const double hx = sin_h * std::cos(phi), hy = sin_h * std::sin(phi);
        table.push_back(make(2.0 * cos_h * hx, 2.0 * cos_h * hy, n_dot_l, n_dot_l, lodOf(cos_h)));
        total += n_dot_l;
    }
    if (table.empty()) { // only possible for very few samples at α ≈ 1: fall back to the mirror direction
        table.push_back(make(0.0, 0.0, 1.0, 1.0, lodOf(1.0)));
        total = 1.0;
    }
    for (LobeSample& s : table)
        s.weight = static_cast<float>(s.weight / total);
    return table;
}

// Raw view of one source mip for the inner loop (strides in floats; faces may be ROIs).
struct MipView {
    std::array<const float*, kCubeFaces> data{};
    std::array<std::ptrdiff_t, kCubeFaces> stride{};
    int size = 0;
};

// OpenGL's face selection (the same rule as cubeFaceOf), in float: face and texel coordinates
// x = s·size − 0.5, y = t·size − 0.5 are computed once and reused for both mips.
inline int selectFace(float x, float y, float z, float& sc, float& tc)
{
    const float ax = std::abs(x), ay = std::abs(y), az = std::abs(z);
    float ma;
    int face;
    if (ax >= ay && ax >= az) {
        ma = ax;
        face = x >= 0.0f ? 0 : 1;
        sc = x >= 0.0f ? -z : z;
        tc = -y;
    } else if (ay >= az) {
        ma = ay;
        face = y >= 0.0f ? 2 : 3;
        sc = x;
        tc = y >= 0.0f ? z : -z;
    } else {
        ma = az;
        face = z >= 0.0f ? 4 : 5;
        sc = z >= 0.0f ? x : -x;
        tc = -y;
    }
    const float inv = 0.5f / ma; // ma > 0: l is a unit vector
    sc = sc * inv + 0.5f;        // s in [0, 1]
    tc = tc * inv + 0.5f;        // t in [0, 1]
    return face;
}

// Adds weight × the bilinear value of face `face` of `mip` at (s, t); edges clamp within the face.
inline void addBilinear(const MipView& mip, int face, float s, float t, float weight, float* sum)
{
    const int n = mip.size;
    const float top = static_cast<float>(n - 1);
    const float x = std::clamp(s * static_cast<float>(n) - 0.5f, 0.0f, top);
    const float y = std::clamp(t * static_cast<float>(n) - 0.5f, 0.0f, top);
    const int last = n >= 2 ? n - 2 : 0;
    const int x0 = std::min(static_cast<int>(x), last), y0 = std::min(static_cast<int>(y), last);
    const int dx = n >= 2 ? 3 : 0;
    const std::ptrdiff_t dy = n >= 2 ? mip.stride[static_cast<std::size_t>(face)] : 0;
    const float fx = x - static_cast<float>(x0), fy = y - static_cast<float>(y0);
    const float* p = mip.data[static_cast<std::size_t>(face)] + y0 * mip.stride[static_cast<std::size_t>(face)] + 3 * x0;
    const float w00 = weight * (1.0f - fx) * (1.0f - fy), w01 = weight * fx * (1.0f - fy);
    const float w10 = weight * (1.0f - fx) * fy, w11 = weight * fx * fy;
    for (int c = 0; c < 3; ++c)
        sum[c] += w00 * p[c] + w01 * p[dx + c] + w10 * p[dy + c] + w11 * p[dy + dx + c];
}

// One output row (face, row) of a level.
void filterRow(const std::vector<LobeSample>& lobe, const std::vector<MipView>& mips, CubeFace face, int row,
               cv::Mat& out)
{
    const int n = out.cols;
    auto* dst = out.ptr<float>(row);
    const double t = (row + 0.5) / n;
    for (int col = 0; col < n; ++col) {
        const glm::dvec3 nd = glm::normalize(cubeFaceDirection(face, (col + 0.5) / n, t));
        const float nx = static_cast<float>(nd.x), ny = static_cast<float>(nd.y), nz = static_cast<float>(nd.z);
        // Duff et al. 2017: tangent b1, bitangent b2, continuous except across nz = 0's sign flip.
        const float sign = std::copysign(1.0f, nz);
        const float a = -1.0f / (sign + nz);
        const float b = nx * ny * a;
        const float b1x = 1.0f + sign * nx * nx * a, b1y = sign * b, b1z = -sign * nx;
        const float b2x = b, b2y = sign + ny * ny * a, b2z = -ny;
        float sum[3] = {0.0f, 0.0f, 0.0f};
        for (const LobeSample& s : lobe) {
            const float lx = s.x * b1x + s.y * b2x + s.z * nx;
            const float ly = s.x * b1y + s.y * b2y + s.z * ny;
            const float lz = s.x * b1z + s.y * b2z + s.z * nz;
            float fs, ft;
            const int f = selectFace(lx, ly, lz, fs, ft);
            if (s.fraction > 0.0f) {
                addBilinear(mips[static_cast<std::size_t>(s.mip)], f, fs, ft, s.weight * (1.0f - s.fraction), sum);
                addBilinear(mips[static_cast<std::size_t>(s.mip + 1)], f, fs, ft, s.weight * s.fraction, sum);
            } else {
                addBilinear(mips[static_cast<std::size_t>(s.mip)], f, fs, ft, s.weight, sum);
            }
        }
        dst[3 * col + 0] = sum[0];
        dst[3 * col + 1] = sum[1];
        dst[3 * col + 2] = sum[2];
    }
}

void validate(const CubeMap& radiance, const SpecularPrefilterOptions& options)
{
    const std::string what = "SpecularPrefilter: ";
    if (options.levels < 1)
        throw Error(what + "options.levels must be at least 1 (got " + std::to_string(options.levels) + ")");
    if (options.samples < 1)
        throw Error(what + "options.samples must be at least 1 (got " + std::to_string(options.samples) + ")");
    if (radiance.empty())
        throw Error(what + "the radiance cube map is empty (build it first, with CubeMapFormat::Float)");
    if (!isPowerOfTwo(radiance.size))
        throw Error(what + "cube map size " + std::to_string(radiance.size) +
                    " is not a power of two (the mip chain halves it down to 1; build the cube at 2^k)");
    const int max_levels = log2OfPowerOfTwo(radiance.size) + 1;
    if (options.levels > max_levels)
        throw Error(what + std::to_string(options.levels) + " levels need a cube map of size >= 2^" +
                    std::to_string(options.levels - 1) + ", got " + std::to_string(radiance.size) + " (at most " +
                    std::to_string(max_levels) + " levels)");
    for (int f = 0; f < kCubeFaces; ++f) {
        const cv::Mat& face = radiance.faces[static_cast<std::size_t>(f)];
        if (face.type() != CV_32FC3)
            throw Error(what + "face " + faceName(f) + " is " + (face.empty() ? "empty" : cv::typeToString(face.type())) +
                        ", expected CV_32FC3 linear RGB (build the cube map with CubeMapFormat::Float)");
        if (face.rows != radiance.size || face.cols != radiance.size)
            throw Error(what + "face " + faceName(f) + " is " + std::to_string(face.cols) + "x" +
                        std::to_string(face.rows) + ", expected " + std::to_string(radiance.size) + "x" +
                        std::to_string(radiance.size) + " (CubeMap::size)");
    }
}

} // namespace

double PrefilteredCubeMap::blinnPhongExponent(double roughness)
{
    constexpr double kMirror = 1e12; // r → 0: the lobe is a delta; a finite stand-in for ∞
    const double r = std::clamp(roughness, 0.0, 1.0);
    const double alpha = r * r;
    if (!(alpha > 0.0))
        return std::isnan(roughness) ? roughness : kMirror;
    return std::min(kMirror, 2.0 / (alpha * alpha) - 2.0);
}

void SpecularPrefilter::build(const CubeMap& radiance, const SpecularPrefilterOptions& options, PrefilteredCubeMap& out)
{
    validate(radiance, options);
    // Shallow headers first: `radiance` may be one of out.levels, which resizing could move.
    const std::array<cv::Mat, kCubeFaces> source = radiance.faces;
    const int base = radiance.size;
    const int levels = options.levels;
    const int mip_count = log2OfPowerOfTwo(base) + 1;

    // Source mips: 0 is the radiance itself (shared, for the duration of the call), then 2× boxes.
    source_mips_.resize(static_cast<std::size_t>(mip_count));
    source_mips_[0].size = base;
    source_mips_[0].faces = source;
    for (int m = 1; m < mip_count; ++m) {
        CubeMap& mip = source_mips_[static_cast<std::size_t>(m)];
        mip.size = base >> m;
        for (std::size_t f = 0; f < kCubeFaces; ++f)
            cv::resize(source_mips_[static_cast<std::size_t>(m - 1)].faces[f], mip.faces[f], cv::Size(mip.size, mip.size),
                       0.0, 0.0, cv::INTER_AREA);
    }
    std::vector<MipView> views(static_cast<std::size_t>(mip_count));
    for (std::size_t m = 0; m < views.size(); ++m) {
        views[m].size = source_mips_[m].size;
        for (std::size_t f = 0; f < kCubeFaces; ++f) {
            const cv::Mat& img = source_mips_[m].faces[f];
            views[m].data[f] = img.ptr<float>();
            views[m].stride[f] = static_cast<std::ptrdiff_t>(img.step[0] / sizeof(float));
        }
    }

    out.levels.resize(static_cast<std::size_t>(levels));
    out.roughness.resize(static_cast<std::size_t>(levels));
    out.levels[0].size = base;
    out.roughness[0] = 0.0;
    for (std::size_t f = 0; f < kCubeFaces; ++f)
        if (out.levels[0].faces[f].data != source[f].data || out.levels[0].faces[f].step[0] != source[f].step[0])
            source[f].copyTo(out.levels[0].faces[f]);

    // Levels ≥ 1: their sample tables, and one flat range over all their (face, row) pairs.
    std::vector<std::vector<LobeSample>> lobes(static_cast<std::size_t>(levels));
    std::vector<int> row_begin(static_cast<std::size_t>(levels) + 1, 0);
    for (int k = 1; k < levels; ++k) {
        const auto ku = static_cast<std::size_t>(k);
        const double r = static_cast<double>(k) / (levels - 1);
        out.roughness[ku] = r;
        CubeMap& level = out.levels[ku];
        level.size = base >> k;
        for (cv::Mat& face : level.faces)
            face.create(level.size, level.size, CV_32FC3);
        lobes[ku] = lobeSamples(r * r, options.samples, base, mip_count);
        row_begin[ku + 1] = row_begin[ku] + kCubeFaces * level.size;
    }
    const int total_rows = row_begin[static_cast<std::size_t>(levels)];
    if (total_rows > 0) {
        cv::parallel_for_(cv::Range(0, total_rows), [&](const cv::Range& range) {
            std::size_t k = 1;
            for (int i = range.start; i < range.end; ++i) {
                while (i >= row_begin[k + 1])
                    ++k;
                const int local = i - row_begin[k];
                CubeMap& level = out.levels[k];
                const int face = local / level.size;
                filterRow(lobes[k], views, static_cast<CubeFace>(face), local % level.size,
                          level.faces[static_cast<std::size_t>(face)]);
            }
        });
    }
    for (cv::Mat& face : source_mips_[0].faces)
        face.release(); // do not keep the caller's cube alive
}

} // namespace lumis
