#include <lumis/core/environment/specular_prefilter.hpp>

#include <lumis/core/error.hpp>

#include <glm/geometric.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <bit>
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
// The source mips are 2× box reductions (cv::INTER_AREA) of the radiance cube, down to 1×1.
// The lookup is bilinear within the face (edges clamp, like sampleCubeMap) and *linear between the
// two nearest mips* (trilinear). Since lod depends only on the sample, not on the texel, a
// nearest-mip rule would make no seams and cost half the fetches, but it quantises each sample's
// footprint by up to 2× in width, and with 256 samples a 1° light's lobe came out up to 2× too
// narrow against the closed-form kernel (trilinear: within 8 %).
// Per texel the tangent-space samples are rotated into an orthonormal frame around n built with
// the branchless construction of Duff et al. 2017 ("Building an Orthonormal Basis, Revisited"),
// which is robust at the poles. Samples go in chunks through three loops: geometry (rotation,
// face, s, t) and footprints (taps, weights) are branch-free over structure-of-arrays tables, so
// they vectorise; only the gathers are scalar. Rows of all levels share one cv::parallel_for_.

namespace lumis {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kMaxSize = 16384; // 3·N² floats of a face fit an int32 offset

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

// Raw view of one source mip for the inner loop. All faces of a mip are continuous (rows of 3·N
// floats), so one row length serves every face.
struct MipView {
    std::array<const float*, kCubeFaces> data{};
    float scale = 0.0f; // the face size N
    float top = 0.0f;   // N − 1
    int last = 0;       // the last x0 (y0) of a 2×2 footprint
    int row = 0;        // floats per row: 3·N
    int dx = 0;         // floats to the right-hand tap: 0 on a 1×1 face, where all four coincide
};

// What every sample of a level reads from one of its two mips (structure of arrays).
struct TapTable {
    std::vector<float> weight; // (n·l / Σ n·l)·(1 − fraction) for the first, ·fraction for the second
    std::vector<float> scale, top;
    std::vector<int> last, row, dx;

    void add(float w, const MipView& mip)
    {
        weight.push_back(w);
        scale.push_back(mip.scale);
        top.push_back(mip.top);
        last.push_back(mip.last);
        row.push_back(mip.row);
        dx.push_back(mip.dx);
    }
};

// A level's GGX samples: l in the tangent frame of n = (0, 0, 1) and the two mips each reads
// (mip and mip + 1; the second only where its weight is > 0). Structure of arrays, so that the
// per-texel loops over the samples vectorise.
struct Lobe {
    std::vector<float> x, y, z;
    std::vector<int> mip;
    std::array<TapTable, 2> taps;
};

Lobe lobeOf(double alpha, int samples, int base_size, const std::vector<MipView>& mips)
{
    const int mip_count = static_cast<int>(mips.size());
    const double a2 = alpha * alpha;
    const double base_texel_solid_angle = 4.0 * kPi / (6.0 * base_size * static_cast<double>(base_size));
    const auto lodOf = [&](double cos_h) {
        const double d = cos_h * cos_h * (a2 - 1.0) + 1.0;
        const double pdf = a2 / (kPi * d * d) / 4.0; // D(h) / 4
        const double sample_solid_angle = 1.0 / (samples * pdf);
        return std::clamp(0.5 * std::log2(sample_solid_angle / base_texel_solid_angle) + 1.0, 0.0,
                          static_cast<double>(mip_count - 1));
    };
    struct Sample {
        double x, y, z, n_dot_l, lod;
    };
    std::vector<Sample> kept;
    kept.reserve(static_cast<std::size_t>(samples));
    double total = 0.0;
    for (int i = 0; i < samples; ++i) {
        const double xi1 = (i + 0.5) / samples; // centred Hammersley: midpoints of N strata
        const double xi2 = radicalInverse(static_cast<std::uint32_t>(i));
        const double cos_h = std::sqrt((1.0 - xi1) / (1.0 + (a2 - 1.0) * xi1));
        const double sin_h = std::sqrt(std::max(0.0, 1.0 - cos_h * cos_h));
        const double n_dot_l = 2.0 * cos_h * cos_h - 1.0; // l = 2(n·h)h − n
        if (n_dot_l <= 0.0)
            continue;
        const double phi = 2.0 * kPi * xi2;
        kept.push_back({2.0 * cos_h * sin_h * std::cos(phi), 2.0 * cos_h * sin_h * std::sin(phi), n_dot_l, n_dot_l,
                        lodOf(cos_h)});
        total += n_dot_l;
    }
    if (kept.empty()) { // only for very few samples at α ≈ 1: fall back to the mirror direction
        kept.push_back({0.0, 0.0, 1.0, 1.0, lodOf(1.0)});
        total = 1.0;
    }
    Lobe lobe;
    for (const Sample& s : kept) {
        const int mip = std::min(static_cast<int>(s.lod), mip_count - 1);
        const int next = std::min(mip + 1, mip_count - 1);
        const double fraction = mip == next ? 0.0 : s.lod - mip;
        const double weight = s.n_dot_l / total;
        lobe.x.push_back(static_cast<float>(s.x));
        lobe.y.push_back(static_cast<float>(s.y));
        lobe.z.push_back(static_cast<float>(s.z));
        lobe.mip.push_back(mip);
        lobe.taps[0].add(static_cast<float>(weight * (1.0 - fraction)), mips[static_cast<std::size_t>(mip)]);
        lobe.taps[1].add(static_cast<float>(weight * fraction), mips[static_cast<std::size_t>(next)]);
    }
    return lobe;
}

constexpr std::size_t kChunk = 32; // samples handled per pass of the per-texel loops

// Where a chunk of samples reads one of its mips: the float offset of the top-left tap within
// the face, and the four bilinear weights (times the sample's weight).
struct Footprints {
    std::array<int, kChunk> offset;
    std::array<float, kChunk> w00, w01, w10, w11;
};

// min(max(v, 0), top) for top ≥ 0, on the float bits (see filterRow on why not std::clamp).
inline float clampToFace(float v, float top)
{
    std::int32_t bits = std::bit_cast<std::int32_t>(v);
    bits &= ~(bits >> 31); // negative → +0
    const std::int32_t top_bits = std::bit_cast<std::int32_t>(top);
    return std::bit_cast<float>(bits < top_bits ? bits : top_bits);
}

// Bilinear footprints (edges clamp within the face, like sampleCubeMap) of samples
// [begin, begin + count) at face coordinates (s, t) in [0, 1]².
inline void footprints(const TapTable& taps, std::size_t begin, std::size_t count, const float* fs, const float* ft,
                       Footprints& out)
{
    for (std::size_t j = 0; j < count; ++j) {
        const std::size_t k = begin + j;
        const float x = clampToFace(fs[j] * taps.scale[k] - 0.5f, taps.top[k]);
        const float y = clampToFace(ft[j] * taps.scale[k] - 0.5f, taps.top[k]);
        int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
        x0 = x0 < taps.last[k] ? x0 : taps.last[k];
        y0 = y0 < taps.last[k] ? y0 : taps.last[k];
        const float fx = x - static_cast<float>(x0), fy = y - static_cast<float>(y0);
        const float w = taps.weight[k];
        out.offset[j] = y0 * taps.row[k] + 3 * x0;
        out.w00[j] = w * (1.0f - fx) * (1.0f - fy);
        out.w01[j] = w * fx * (1.0f - fy);
        out.w10[j] = w * (1.0f - fx) * fy;
        out.w11[j] = w * fx * fy;
    }
}

// One output row (face, row) of a level.
void filterRow(const Lobe& lobe, const std::vector<MipView>& mips, CubeFace face, int row, cv::Mat& out)
{
    std::array<float, kChunk> fs, ft;
    std::array<int, kChunk> fc;
    std::array<Footprints, 2> feet;
    const std::size_t samples = lobe.mip.size();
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
        for (std::size_t begin = 0; begin < samples; begin += kChunk) {
            const std::size_t count = std::min(kChunk, samples - begin);
            const float* tx = lobe.x.data() + begin;
            const float* ty = lobe.y.data() + begin;
            const float* tz = lobe.z.data() + begin;
            // l in cube space, then OpenGL's face selection (the rule of cubeFaceOf) and (s, t).
            // Comparisons are made on the float bits (|l| as int32 orders like the float) and only
            // selects follow: with trapping math (GCC's default) float comparisons under a
            // condition keep the compiler from vectorising, integer ones do not.
            for (std::size_t j = 0; j < count; ++j) {
                const float lx = tx[j] * b1x + ty[j] * b2x + tz[j] * nx;
                const float ly = tx[j] * b1y + ty[j] * b2y + tz[j] * ny;
                const float lz = tx[j] * b1z + ty[j] * b2z + tz[j] * nz;
                const float ax = std::fabs(lx), ay = std::fabs(ly), az = std::fabs(lz);
                const auto ix = std::bit_cast<std::int32_t>(ax), iy = std::bit_cast<std::int32_t>(ay);
                const auto iz = std::bit_cast<std::int32_t>(az);
                const bool neg_x = std::bit_cast<std::int32_t>(lx) < 0, neg_y = std::bit_cast<std::int32_t>(ly) < 0;
                const bool neg_z = std::bit_cast<std::int32_t>(lz) < 0;
                const bool x_major = (ix >= iy) & (ix >= iz), y_over_z = iy >= iz;
                const float major = x_major ? ax : (y_over_z ? ay : az);
                const float s_x = neg_x ? lz : -lz, s_z = neg_z ? -lx : lx, t_y = neg_y ? -lz : lz;
                const float sc = x_major ? s_x : (y_over_z ? lx : s_z);
                const float tc = x_major ? -ly : (y_over_z ? t_y : -ly);
                const int f_x = neg_x ? 1 : 0, f_y = neg_y ? 3 : 2, f_z = neg_z ? 5 : 4;
                fc[j] = x_major ? f_x : (y_over_z ? f_y : f_z);
                const float half_inverse = 0.5f / major; // major > 0: l is a unit vector
                fs[j] = sc * half_inverse + 0.5f;
                ft[j] = tc * half_inverse + 0.5f;
            }
            footprints(lobe.taps[0], begin, count, fs.data(), ft.data(), feet[0]);
            footprints(lobe.taps[1], begin, count, fs.data(), ft.data(), feet[1]);
            // The gathers: four taps of three channels from each of the two mips.
            for (std::size_t j = 0; j < count; ++j) {
                const std::size_t k = begin + j;
                const auto f = static_cast<std::size_t>(fc[j]);
                for (std::size_t tap = 0; tap < 2; ++tap) {
                    const TapTable& table = lobe.taps[tap];
                    if (tap == 1 && !(table.weight[k] > 0.0f))
                        break;
                    const Footprints& foot = feet[tap];
                    const float* p = mips[static_cast<std::size_t>(lobe.mip[k]) + tap].data[f] + foot.offset[j];
                    const int dx = table.dx[k], dy = dx != 0 ? table.row[k] : 0;
                    for (int c = 0; c < 3; ++c)
                        sum[c] += foot.w00[j] * p[c] + foot.w01[j] * p[dx + c] + foot.w10[j] * p[dy + c] +
                                  foot.w11[j] * p[dy + dx + c];
                }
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
    if (radiance.size > kMaxSize) // texel offsets are 32-bit
        throw Error(what + "cube map size " + std::to_string(radiance.size) + " exceeds " + std::to_string(kMaxSize));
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

    // Level 0: a deep copy (the caller may reuse its cube; a no-op when it passed out.levels[0]).
    out.levels.resize(static_cast<std::size_t>(levels));
    out.roughness.resize(static_cast<std::size_t>(levels));
    out.levels[0].size = base;
    out.roughness[0] = 0.0;
    for (std::size_t f = 0; f < kCubeFaces; ++f)
        if (out.levels[0].faces[f].data != source[f].data || out.levels[0].faces[f].step[0] != source[f].step[0])
            source[f].copyTo(out.levels[0].faces[f]);

    // Source mips: 0 shares level 0 (copied only if that is not continuous), then 2× boxes.
    source_mips_.resize(static_cast<std::size_t>(mip_count));
    source_mips_[0].size = base;
    for (std::size_t f = 0; f < kCubeFaces; ++f) {
        const cv::Mat& level0 = out.levels[0].faces[f];
        if (level0.isContinuous())
            source_mips_[0].faces[f] = level0;
        else
            level0.copyTo(source_mips_[0].faces[f]);
    }
    for (int m = 1; m < mip_count; ++m) {
        CubeMap& mip = source_mips_[static_cast<std::size_t>(m)];
        mip.size = base >> m;
        for (std::size_t f = 0; f < kCubeFaces; ++f)
            cv::resize(source_mips_[static_cast<std::size_t>(m - 1)].faces[f], mip.faces[f], cv::Size(mip.size, mip.size),
                       0.0, 0.0, cv::INTER_AREA);
    }
    std::vector<MipView> views(static_cast<std::size_t>(mip_count));
    for (std::size_t m = 0; m < views.size(); ++m) {
        const int n = source_mips_[m].size;
        views[m].scale = static_cast<float>(n);
        views[m].top = static_cast<float>(n - 1);
        views[m].last = n >= 2 ? n - 2 : 0;
        views[m].row = 3 * n;
        views[m].dx = n >= 2 ? 3 : 0;
        for (std::size_t f = 0; f < kCubeFaces; ++f)
            views[m].data[f] = source_mips_[m].faces[f].ptr<float>();
    }

    // Levels ≥ 1: their sample tables, and one flat range over all their (face, row) pairs.
    std::vector<Lobe> lobes(static_cast<std::size_t>(levels));
    std::vector<int> row_begin(static_cast<std::size_t>(levels) + 1, 0);
    for (int k = 1; k < levels; ++k) {
        const auto ku = static_cast<std::size_t>(k);
        const double r = static_cast<double>(k) / (levels - 1);
        out.roughness[ku] = r;
        CubeMap& level = out.levels[ku];
        level.size = base >> k;
        for (cv::Mat& face : level.faces)
            face.create(level.size, level.size, CV_32FC3);
        lobes[ku] = lobeOf(r * r, options.samples, base, views);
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
        face.release(); // it shares out.levels[0]: do not keep that alive
}

} // namespace lumis
