#include <lumis/core/image/detail/working_image.hpp>

#include <lumis/core/image/color.hpp>
#include <lumis/core/sphere/equirect.hpp>

#include <opencv2/core/hal/intrin.hpp>

#include <algorithm>
#include <limits>
#include <vector>

namespace lumis {
namespace {

struct WorkingImageCounts {
    long long negative_pixels = 0;
    long long saturated = 0;
};

// Column sums and maxima of one block row, interleaved like the source (3 floats a pixel).
struct BlockRowAccumulator {
    std::vector<float> sum, max, min;
    void resize(std::size_t columns)
    {
        sum.resize(3 * columns);
        max.resize(3 * columns);
        min.resize(3 * columns);
    }
};

// Sums and maxima of `scale` source rows, column by column, in registers: one pass over the
// source and one store per value of the block row. NaN and ±Inf are not tested here: they
// propagate into the sums (not always into the maxima), and the blocks they reach are redone
// pixel by pixel. This loop reads
// every source pixel and bounds the cost of the whole detection.
void accumulateRows(const float* const* rows, const float* weights, int scale, int n, BlockRowAccumulator& a)
{
    float* sum = a.sum.data();
    float* mx = a.max.data();
    float* mn = a.min.data();
    int k = 0;
#if CV_SIMD128
    for (; k + 4 <= n; k += 4) {
        cv::v_float32x4 m = cv::v_load(rows[0] + k);
        cv::v_float32x4 lo = m;
        cv::v_float32x4 s = m * cv::v_setall_f32(weights[0]);
        for (int dy = 1; dy < scale; ++dy) {
            const cv::v_float32x4 v = cv::v_load(rows[dy] + k);
            s = cv::v_fma(v, cv::v_setall_f32(weights[dy]), s);
            m = cv::v_max(m, v); // NaN may be lost here; the sum keeps it
            lo = cv::v_min(lo, v);
        }
        cv::v_store(sum + k, s);
        cv::v_store(mx + k, m);
        cv::v_store(mn + k, lo);
    }
#endif
    for (; k < n; ++k) {
        float m = rows[0][k], lo = m, s = m * weights[0];
        for (int dy = 1; dy < scale; ++dy) {
            s += rows[dy][k] * weights[dy];
            m = std::max(m, rows[dy][k]);
            lo = std::min(lo, rows[dy][k]);
        }
        sum[k] = s;
        mx[k] = m;
        mn[k] = lo;
    }
}

bool finite(float x) { return x - x == 0.0f; }

constexpr double kFloatMax = std::numeric_limits<float>::max();

// Luminance in double, saturated at FLT_MAX (reached only when channels are all near FLT_MAX).
float saturatedLuminance(const float rgb[3], long long& saturated)
{
    const double y = static_cast<double>(color::kLumaR) * rgb[0] + static_cast<double>(color::kLumaG) * rgb[1] +
                     static_cast<double>(color::kLumaB) * rgb[2];
    if (y > kFloatMax) {
        ++saturated;
        return std::numeric_limits<float>::max();
    }
    return static_cast<float>(y);
}

// Pixels of a block with a negative channel (the block's minimum said there is one).
int countNegativePixels(const cv::Mat& rgb, int bx, int by, int scale)
{
    int negative = 0;
    for (int dy = 0; dy < scale; ++dy) {
        const float* p = rgb.ptr<float>(by * scale + dy) + 3 * bx * scale;
        for (int dx = 0; dx < scale; ++dx, p += 3)
            negative += p[0] < 0.0f || p[1] < 0.0f || p[2] < 0.0f ? 1 : 0;
    }
    return negative;
}

// A block that holds NaN/Inf, pixel by pixel: bad pixels are dropped and counted.
int measureBlockSkippingNonFinite(const cv::Mat& rgb, int bx, int by, int scale, const float* weights, float mean[3],
                                  float peak[3])
{
    double s[3] = {0.0, 0.0, 0.0}, weight = 0.0;
    int invalid = 0;
    peak[0] = peak[1] = peak[2] = 0.0f;
    for (int dy = 0; dy < scale; ++dy) {
        const float* p = rgb.ptr<float>(by * scale + dy) + 3 * bx * scale;
        for (int dx = 0; dx < scale; ++dx, p += 3) {
            if (!finite(p[0]) || !finite(p[1]) || !finite(p[2])) { // a finite 3e38 is a value
                ++invalid;
                continue;
            }
            for (int c = 0; c < 3; ++c) {
                s[c] += static_cast<double>(weights[dy]) * p[c];
                peak[c] = std::max(peak[c], p[c]);
            }
            weight += weights[dy];
        }
    }
    for (int c = 0; c < 3; ++c) // a weighted mean lies within the range of its (float) pixels
        mean[c] = weight > 0.0 ? static_cast<float>(std::clamp(s[c] / weight, -kFloatMax, kFloatMax)) : 0.0f;
    return invalid;
}

// Block means and peaks of one block row from its column sums and maxima. The block width is a
// template parameter for the usual scales so that the inner loops unroll.
template <int kScale>
long long finishBlockRowFixed(const cv::Mat& rgb, int by, int scale, const float* weights, const BlockRowAccumulator& acc,
                              cv::Vec3f* mean, float* mean_y, float* peak_y, float& global_max, WorkingImageCounts& counts)
{
    const int s_count = kScale > 0 ? kScale : scale;
    const int ww = rgb.cols / s_count;
    const float inv_count = 1.0f / static_cast<float>(s_count * s_count);
    long long invalid = 0;
    const float* sum = acc.sum.data();
    const float* mx = acc.max.data();
    const float* mn = acc.min.data();
    for (int bx = 0; bx < ww; ++bx) {
        const float* bs = sum + 3 * bx * s_count;
        const float* bm = mx + 3 * bx * s_count;
        const float* bn = mn + 3 * bx * s_count;
        float s0 = 0.0f, s1 = 0.0f, s2 = 0.0f, m0 = 0.0f, m1 = 0.0f, m2 = 0.0f, lowest = 0.0f;
        for (int dx = 0; dx < 3 * s_count; dx += 3) {
            lowest = std::min({lowest, bn[dx], bn[dx + 1], bn[dx + 2]});
            s0 += bs[dx];
            s1 += bs[dx + 1];
            s2 += bs[dx + 2];
            m0 = std::max(m0, bm[dx]);
            m1 = std::max(m1, bm[dx + 1]);
            m2 = std::max(m2, bm[dx + 2]);
        }
        float block_mean[3] = {s0 * inv_count, s1 * inv_count, s2 * inv_count};
        float m[3] = {m0, m1, m2};
        // Each channel on its own (× 0 turns Inf into NaN): NaN/Inf, or a float sum that
        // overflowed on finite values near FLT_MAX, sends the block to the exact path.
        if (!finite(s0 * 0.0f + s1 * 0.0f + s2 * 0.0f))
            invalid += measureBlockSkippingNonFinite(rgb, bx, by, s_count, weights, block_mean, m);
        // Negative values (ringing in some EXRs) average in, and are counted; a block is never
        // negative.
        if (lowest < 0.0f)
            counts.negative_pixels += countNegativePixels(rgb, bx, by, s_count);
        for (int c = 0; c < 3; ++c)
            block_mean[c] = std::max(block_mean[c], 0.0f);
        mean[bx] = {block_mean[0], block_mean[1], block_mean[2]};
        mean_y[bx] = saturatedLuminance(block_mean, counts.saturated);
        // The luminance of the per-channel maxima: exact for one pixel, and for a block an
        // upper bound that is reached when one pixel (a small light) holds all three maxima.
        peak_y[bx] = saturatedLuminance(m, counts.saturated);
        global_max = std::max(global_max, peak_y[bx]);
    }
    return invalid;
}

long long finishBlockRow(const cv::Mat& rgb, int by, int scale, const float* weights, const BlockRowAccumulator& acc,
                         cv::Vec3f* mean, float* mean_y, float* peak_y, float& global_max, WorkingImageCounts& counts)
{
    switch (scale) {
    case 1: return finishBlockRowFixed<1>(rgb, by, scale, weights, acc, mean, mean_y, peak_y, global_max, counts);
    case 2: return finishBlockRowFixed<2>(rgb, by, scale, weights, acc, mean, mean_y, peak_y, global_max, counts);
    case 4: return finishBlockRowFixed<4>(rgb, by, scale, weights, acc, mean, mean_y, peak_y, global_max, counts);
    case 8: return finishBlockRowFixed<8>(rgb, by, scale, weights, acc, mean, mean_y, peak_y, global_max, counts);
    default: return finishBlockRowFixed<0>(rgb, by, scale, weights, acc, mean, mean_y, peak_y, global_max, counts);
    }
}

} // namespace

int workingScale(int width, int height, int working_width)
{
    if (working_width <= 0 || working_width >= width)
        return 1;
    int s = (width + working_width - 1) / working_width;
    while (height % s != 0)
        ++s;
    return s;
}

void buildWorkingImage(const cv::Mat& rgb, int scale, WorkingImage& out)
{
    const int width = rgb.cols;
    const int ww = width / scale;
    const int wh = rgb.rows / scale;
    out.scale = scale;
    out.mean_rgb.create(wh, ww, CV_32FC3);
    out.mean_luminance.create(wh, ww, CV_32F);
    out.peak_luminance.create(wh, ww, CV_32F);

    thread_local BlockRowAccumulator acc;
    thread_local std::vector<const float*> rows;
    thread_local std::vector<float> weights;
    acc.resize(static_cast<std::size_t>(width));
    rows.resize(static_cast<std::size_t>(scale));
    weights.resize(static_cast<std::size_t>(scale));
    long long invalid_total = 0;
    float global_max = 0.0f;
    WorkingImageCounts counts;
    for (int by = 0; by < wh; ++by) {
        // Rows of a block are weighted by their solid angle (they differ near the poles), scaled
        // so that the weights of a block row sum to `scale`.
        double total = 0.0;
        for (int dy = 0; dy < scale; ++dy) {
            rows[static_cast<std::size_t>(dy)] = rgb.ptr<float>(by * scale + dy);
            total += equirect::pixelSolidAngle(by * scale + dy, width, rgb.rows);
        }
        for (int dy = 0; dy < scale; ++dy)
            weights[static_cast<std::size_t>(dy)] = static_cast<float>(
                scale * equirect::pixelSolidAngle(by * scale + dy, width, rgb.rows) / total);
        accumulateRows(rows.data(), weights.data(), scale, 3 * width, acc);

        auto* mean = out.mean_rgb.ptr<cv::Vec3f>(by);
        auto* mean_y = out.mean_luminance.ptr<float>(by);
        auto* peak_y = out.peak_luminance.ptr<float>(by);
        invalid_total += finishBlockRow(rgb, by, scale, weights.data(), acc, mean, mean_y, peak_y, global_max, counts);
    }
    out.nonfinite = invalid_total;
    out.negative_pixels = counts.negative_pixels;
    out.saturated = counts.saturated;
    out.max_luminance = global_max;
}

} // namespace lumis
