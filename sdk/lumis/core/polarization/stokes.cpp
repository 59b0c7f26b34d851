// computeStokes is one pass over the captures: every output is a fixed linear combination of the
// K capture pixels (the pseudo-inverse, computed once), accumulated row by row capture after
// capture so that the inner loops run over contiguous pixels and vectorise. Rows run in parallel
// (cv::parallel_for_).
#include <lumis/core/polarization/stokes.hpp>

#include <lumis/core/error.hpp>
#include <lumis/core/image/color.hpp>
#include <lumis/core/polarization/polarizer.hpp>

#include <opencv2/core.hpp>
#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/core/utility.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>

namespace lumis {
namespace {

// Angles closer than this (mod 180°) are one angle.
constexpr double kSameAngleDeg = 1e-6;
// Reciprocal (Frobenius) condition number of the normal matrix below which the fit is singular:
// beyond it float captures' rounding alone swamps S1 and S2. 0/45/90/135 and 0/60/120: 0.27;
// 0°, 5°, 10°: 1e-5; 0°, 1°, 2°: 2e-8 (noisy but solvable); 0°, 0.1°, 0.2°: 2e-12 (rejected).
constexpr double kMinReciprocalCondition = 1e-10;

std::string degrees(double a)
{
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g°", a);
    return buf;
}

std::string describe(const PolarizedCapture& c, std::size_t k)
{
    return "polarized capture " + std::to_string(k) + " ('" + c.image.source + "', analyser " +
           degrees(c.analyser_deg) + ")";
}

double reduced(double a) // [0, 180)
{
    double m = std::fmod(a, 180.0);
    if (m < 0.0)
        m += 180.0;
    return m >= 180.0 ? 0.0 : m;
}

using Matrix3 = std::array<std::array<double, 3>, 3>;

double frobenius(const Matrix3& m)
{
    double s = 0.0;
    for (const auto& row : m)
        for (double v : row)
            s += v * v;
    return std::sqrt(s);
}

std::string size(const cv::Mat& m) { return std::to_string(m.cols) + "x" + std::to_string(m.rows); }

// The per-capture constants of the fit, as floats: S_i = Σ_k p_i,k I_k, and the model
// I_k = ½ S0 + h1_k S1 + h2_k S2 with (h1_k, h2_k) = ½ (cos 2α_k, sin 2α_k).
struct FitCoefficients {
    std::vector<float> p0, p1, p2, h1, h2, clip;
    float inv_dof = 0.0f; // 1 / (K − 3); 0 without redundancy
    bool redundant = false;
#if CV_SIMD128
    std::vector<cv::v_float32x4> simd; // p0, p1, p2, clip, h1, h2 of each capture, broadcast
#endif
};

// One output row from the K input rows, in one pass: for every pixel S0 per channel and S0/S1/S2
// of the luminance accumulate over the captures, then the residual of the luminance fit, the clip
// flags (+Inf counts as clipped, NaN does not) and the NaN guard Σ 0·Y_k — 0 when every input is
// finite, NaN otherwise (a non-finite channel makes Y_k NaN or ±Inf) — added to every output so
// that one bad value makes the whole pixel NaN without a branch. Four pixels at a time with SIMD,
// in the same operations and order as the scalar tail (and color::luminance).
void stokesRow(const std::vector<const float*>& in, const FitCoefficients& f, int width, float* s0, float* s1, float* s2,
               float* res, uchar* sat, std::vector<float>& luma)
{
    const std::size_t k_count = in.size();
    int x = 0;
#if CV_SIMD128
    const cv::v_float32x4 wr = cv::v_setall_f32(color::kLumaR), wg = cv::v_setall_f32(color::kLumaG),
                          wb = cv::v_setall_f32(color::kLumaB), zero = cv::v_setzero_f32(), half = cv::v_setall_f32(0.5f);
    const cv::v_float32x4* c = f.simd.data();
    for (; x + 4 <= width; x += 4) {
        cv::v_float32x4 acc_r = zero, acc_g = zero, acc_b = zero, sy = zero, q = zero, u = zero, guard = zero;
        cv::v_uint32x4 hit = cv::v_setzero_u32();
        for (std::size_t k = 0; k < k_count; ++k) {
            cv::v_float32x4 r, g, b;
            cv::v_load_deinterleave(in[k] + 3 * x, r, g, b);
            const cv::v_float32x4 l = wr * r + wg * g + wb * b;
            cv::v_store(luma.data() + 4 * k, l);
            const cv::v_float32x4 a0 = c[6 * k], clip = c[6 * k + 3];
            acc_r = acc_r + a0 * r;
            acc_g = acc_g + a0 * g;
            acc_b = acc_b + a0 * b;
            sy = sy + a0 * l;
            q = q + c[6 * k + 1] * l;
            u = u + c[6 * k + 2] * l;
            guard = guard + zero * l;
            hit = hit | cv::v_reinterpret_as_u32((r >= clip) | (g >= clip) | (b >= clip));
        }
        if (f.redundant) {
            cv::v_float32x4 sum = zero;
            for (std::size_t k = 0; k < k_count; ++k) {
                const cv::v_float32x4 d = cv::v_load(luma.data() + 4 * k) -
                                          (half * sy + c[6 * k + 4] * q + c[6 * k + 5] * u);
                sum = sum + d * d;
            }
            cv::v_store(res + x, sum * cv::v_setall_f32(f.inv_dof) + guard);
        }
        cv::v_store_interleave(s0 + 3 * x, acc_r + guard, acc_g + guard, acc_b + guard);
        cv::v_store(s1 + x, q + guard);
        cv::v_store(s2 + x, u + guard);
        std::uint32_t flags[4];
        cv::v_store(flags, hit);
        for (int i = 0; i < 4; ++i)
            sat[x + i] = flags[i] != 0 ? 255 : 0;
    }
#endif
    for (; x < width; ++x) {
        float acc_r = 0.0f, acc_g = 0.0f, acc_b = 0.0f, sy = 0.0f, q = 0.0f, u = 0.0f, guard = 0.0f;
        bool hit = false;
        for (std::size_t k = 0; k < k_count; ++k) {
            const float r = in[k][3 * x], g = in[k][3 * x + 1], b = in[k][3 * x + 2];
            const float l = color::luminance(r, g, b);
            luma[k] = l;
            acc_r = acc_r + f.p0[k] * r;
            acc_g = acc_g + f.p0[k] * g;
            acc_b = acc_b + f.p0[k] * b;
            sy = sy + f.p0[k] * l;
            q = q + f.p1[k] * l;
            u = u + f.p2[k] * l;
            guard = guard + 0.0f * l;
            hit = hit || r >= f.clip[k] || g >= f.clip[k] || b >= f.clip[k];
        }
        if (f.redundant) {
            float sum = 0.0f;
            for (std::size_t k = 0; k < k_count; ++k) {
                const float d = luma[k] - (0.5f * sy + f.h1[k] * q + f.h2[k] * u);
                sum = sum + d * d;
            }
            res[x] = sum * f.inv_dof + guard;
        }
        s0[3 * x] = acc_r + guard;
        s0[3 * x + 1] = acc_g + guard;
        s0[3 * x + 2] = acc_b + guard;
        s1[x] = q + guard;
        s2[x] = u + guard;
        sat[x] = hit ? 255 : 0;
    }
}

} // namespace

StokesLeastSquares stokesLeastSquares(const std::vector<double>& analyser_deg)
{
    const std::size_t k_count = analyser_deg.size();
    std::vector<double> distinct; // reduced angles, and which capture first had each
    std::vector<std::size_t> first;
    std::string repeats;
    for (std::size_t k = 0; k < k_count; ++k) {
        const double a = analyser_deg[k];
        if (!std::isfinite(a))
            throw Error("Stokes fit: the analyser angle of capture " + std::to_string(k) + " is not finite");
        const double m = reduced(a);
        std::size_t same = distinct.size();
        for (std::size_t i = 0; i < distinct.size(); ++i) {
            const double d = std::abs(m - distinct[i]);
            if (std::min(d, 180.0 - d) < kSameAngleDeg)
                same = i;
        }
        if (same < distinct.size()) {
            repeats += "; capture " + std::to_string(k) + " at " + degrees(a) + " repeats capture " +
                       std::to_string(first[same]) + " at " + degrees(analyser_deg[first[same]]);
        } else {
            distinct.push_back(m);
            first.push_back(k);
        }
    }
    if (distinct.size() < 3)
        throw Error("Stokes fit: needs captures at 3 or more distinct analyser angles (mod 180°), got " +
                    std::to_string(distinct.size()) + " from " + std::to_string(k_count) + " captures" + repeats +
                    " (e.g. 0°, 45°, 90°, 135°)");

    // Rows of the design matrix, a_k = ½ (1, cos 2α_k, sin 2α_k), and the normal matrix AᵀA.
    std::vector<std::array<double, 3>> rows(k_count);
    Matrix3 normal{};
    for (std::size_t k = 0; k < k_count; ++k) {
        const DoubleAngle a = doubleAngle(analyser_deg[k]);
        rows[k] = {0.5, 0.5 * a.cos2, 0.5 * a.sin2};
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                normal[i][j] += rows[k][i] * rows[k][j];
    }
    const Matrix3& n = normal;
    Matrix3 cof{};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            const int i1 = (i + 1) % 3, i2 = (i + 2) % 3, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
            cof[i][j] = n[i1][j1] * n[i2][j2] - n[i1][j2] * n[i2][j1];
        }
    const double det = n[0][0] * cof[0][0] + n[0][1] * cof[0][1] + n[0][2] * cof[0][2];
    Matrix3 inverse{};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            inverse[i][j] = cof[j][i] / det; // symmetric, but transpose the adjugate anyway
    const double rcond = det != 0.0 ? 1.0 / (frobenius(n) * frobenius(inverse)) : 0.0;
    if (!(rcond >= kMinReciprocalCondition)) {
        std::string list;
        for (double a : analyser_deg)
            list += (list.empty() ? "" : ", ") + degrees(a);
        throw Error("Stokes fit: the analyser angles " + list + " are too close together: the least-squares normal "
                    "matrix is singular (reciprocal condition " + std::to_string(rcond) +
                    "); spread them over 180°, e.g. 0°, 60°, 120°");
    }

    StokesLeastSquares fit;
    for (int i = 0; i < 3; ++i) {
        fit.pinv[static_cast<std::size_t>(i)].resize(k_count);
        for (std::size_t k = 0; k < k_count; ++k) {
            const double p = inverse[i][0] * rows[k][0] + inverse[i][1] * rows[k][1] + inverse[i][2] * rows[k][2];
            fit.pinv[static_cast<std::size_t>(i)][k] = p;
            fit.noise_gain[static_cast<std::size_t>(i)] += p * p;
        }
    }
    return fit;
}

StokesImage computeStokes(const std::vector<PolarizedCapture>& captures)
{
    StokesImage out;
    computeStokes(captures, out);
    return out;
}

void computeStokes(const std::vector<PolarizedCapture>& captures, StokesImage& out)
{
    if (captures.empty())
        throw Error("Stokes fit: no captures (needs 3 or more at distinct analyser angles, e.g. 0°, 45°, 90°, 135°)");
    const cv::Mat& ref = captures[0].image.rgb;
    for (std::size_t k = 0; k < captures.size(); ++k) {
        const cv::Mat& m = captures[k].image.rgb;
        if (m.empty())
            throw Error(describe(captures[k], k) + " is empty (0 pixels)");
        if (m.type() != CV_32FC3)
            throw Error(describe(captures[k], k) + " must be linear RGB float (CV_32FC3), got " +
                        cv::typeToString(m.type()));
        if (m.cols != 2 * m.rows)
            throw Error(describe(captures[k], k) + " is " + size(m) + ": a panorama must be twice as wide as it is high");
        if (m.size() != ref.size())
            throw Error(describe(captures[k], k) + " is " + size(m) + " but " + describe(captures[0], 0) + " is " +
                        size(ref) + ": all captures must have one size");
        if (!(captures[k].image.clip_level > 0.0f))
            throw Error(describe(captures[k], k) + ": clip level must be positive");
    }
    std::vector<double> angles;
    for (const PolarizedCapture& c : captures)
        angles.push_back(c.analyser_deg);
    const StokesLeastSquares fit = stokesLeastSquares(angles);

    const std::size_t k_count = captures.size();
    const int width = ref.cols, height = ref.rows;
    FitCoefficients f;
    f.redundant = k_count >= 4;
    f.inv_dof = f.redundant ? 1.0f / static_cast<float>(k_count - 3) : 0.0f;
    out.clip_level = std::numeric_limits<float>::infinity();
    for (std::size_t k = 0; k < k_count; ++k) {
        f.p0.push_back(static_cast<float>(fit.pinv[0][k]));
        f.p1.push_back(static_cast<float>(fit.pinv[1][k]));
        f.p2.push_back(static_cast<float>(fit.pinv[2][k]));
        const DoubleAngle a = doubleAngle(captures[k].analyser_deg);
        f.h1.push_back(static_cast<float>(0.5 * a.cos2));
        f.h2.push_back(static_cast<float>(0.5 * a.sin2));
        f.clip.push_back(captures[k].image.clip_level);
        out.clip_level = std::min(out.clip_level, captures[k].image.clip_level);
    }
#if CV_SIMD128
    for (std::size_t k = 0; k < k_count; ++k)
        for (float v : {f.p0[k], f.p1[k], f.p2[k], f.clip[k], f.h1[k], f.h2[k]})
            f.simd.push_back(cv::v_setall_f32(v));
#endif
    out.angles = static_cast<int>(k_count);
    out.analyser_deg = angles;
    out.s0.create(height, width, CV_32FC3);
    out.s1.create(height, width, CV_32FC1);
    out.s2.create(height, width, CV_32FC1);
    out.saturated.create(height, width, CV_8UC1);
    if (f.redundant)
        out.residual_var.create(height, width, CV_32FC1);
    else
        out.residual_var.release();

    const auto rows = [&](const cv::Range& range) {
        std::vector<const float*> in(k_count);
        std::vector<float> luma(4 * k_count);
        for (int y = range.start; y < range.end; ++y) {
            for (std::size_t k = 0; k < k_count; ++k)
                in[k] = captures[k].image.rgb.ptr<float>(y);
            stokesRow(in, f, width, out.s0.ptr<float>(y), out.s1.ptr<float>(y), out.s2.ptr<float>(y),
                      f.redundant ? out.residual_var.ptr<float>(y) : nullptr, out.saturated.ptr<uchar>(y), luma);
        }
    };
    cv::parallel_for_(cv::Range(0, height), rows, std::max(1.0, height / 16.0));
}

double StokesImage::dolp(int x, int y) const
{
    if (x < 0 || y < 0 || x >= s1.cols || y >= s1.rows)
        throw Error("Stokes image: pixel (" + std::to_string(x) + ", " + std::to_string(y) + ") is outside the " +
                    size(s1) + " image");
    const cv::Vec3f& c = s0.at<cv::Vec3f>(y, x);
    const double intensity = color::luminance(c[0], c[1], c[2]);
    const double q = s1.at<float>(y, x), u = s2.at<float>(y, x);
    if (intensity <= 0.0)
        return std::isnan(q + u) ? std::numeric_limits<double>::quiet_NaN() : 0.0;
    return std::hypot(q, u) / intensity;
}

double StokesImage::aolpDeg(int x, int y) const
{
    if (x < 0 || y < 0 || x >= s1.cols || y >= s1.rows)
        throw Error("Stokes image: pixel (" + std::to_string(x) + ", " + std::to_string(y) + ") is outside the " +
                    size(s1) + " image");
    return StokesVector{0.0, s1.at<float>(y, x), s2.at<float>(y, x), 0.0}.aolpDeg();
}

Panorama StokesImage::intensity(const std::string& source) const
{
    // Shares s0's pixels. Its clip level is the captures': I(α) ≤ S0, so S0 reaches it wherever
    // a capture can have clipped (a conservative flag; `saturated` is the exact one).
    return makePanorama(s0, source, clip_level);
}

} // namespace lumis
