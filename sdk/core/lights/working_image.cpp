#include "core/lights/working_image.hpp"

#include "core/image/color.hpp"

#include <opencv2/core/hal/intrin.hpp>

#include <algorithm>
#include <vector>

namespace lumis {
namespace {

// Column accumulators of one block row, interleaved like the source (3 floats a pixel).
struct BlockRowAccumulator {
    std::vector<float> sum, max; // per source column and channel: Σ and max of clamped values
    std::vector<int> invalid;    // per source column: NaN/Inf pixels
    void reset(std::size_t columns)
    {
        sum.assign(3 * columns, 0.0f);
        max.assign(3 * columns, 0.0f);
        invalid.assign(columns, 0);
    }
};

// True when every value of the row is finite: x − x is 0 for finite x and NaN otherwise. The
// flags are OR-ed (a one-cycle dependency), so the loop streams at memory speed.
bool rowIsFinite(const float* p, int n)
{
    int k = 0;
    bool bad = false;
#if CV_SIMD128
    cv::v_float32x4 flags0 = cv::v_setzero_f32(), flags1 = cv::v_setzero_f32();
    for (; k + 8 <= n; k += 8) {
        const cv::v_float32x4 a = cv::v_load(p + k), b = cv::v_load(p + k + 4);
        const cv::v_float32x4 da = a - a, db = b - b;
        flags0 = flags0 | (da != da);
        flags1 = flags1 | (db != db);
    }
    bad = cv::v_check_any(flags0 | flags1);
#endif
    for (; k < n; ++k)
        bad = bad || !(p[k] - p[k] == 0.0f);
    return !bad;
}

// The common case, a row without NaN/Inf: straight vector adds and maxima over the interleaved
// values, no per-pixel work. This loop reads every source pixel and bounds the detection's cost.
void accumulateFiniteRow(const float* p, int n, BlockRowAccumulator& a)
{
    float* sum = a.sum.data();
    float* mx = a.max.data();
    int k = 0;
#if CV_SIMD128
    const cv::v_float32x4 zero = cv::v_setzero_f32();
    for (; k + 4 <= n; k += 4) {
        const cv::v_float32x4 v = cv::v_max(cv::v_load(p + k), zero);
        cv::v_store(sum + k, cv::v_load(sum + k) + v);
        cv::v_store(mx + k, cv::v_max(cv::v_load(mx + k), v));
    }
#endif
    for (; k < n; ++k) {
        const float v = std::max(p[k], 0.0f);
        sum[k] += v;
        mx[k] = std::max(mx[k], v);
    }
}

// A row with NaN/Inf somewhere: pixel by pixel, dropping (and counting) the bad pixels.
void accumulateRowSkippingNonFinite(const float* p, int columns, BlockRowAccumulator& a)
{
    for (int i = 0; i < columns; ++i) {
        const float* q = p + 3 * i;
        const float s = q[0] + q[1] + q[2];
        if (!(s - s == 0.0f)) {
            ++a.invalid[static_cast<std::size_t>(i)];
            continue;
        }
        for (int c = 0; c < 3; ++c) {
            const float v = std::max(q[c], 0.0f);
            a.sum[static_cast<std::size_t>(3 * i + c)] += v;
            a.max[static_cast<std::size_t>(3 * i + c)] = std::max(a.max[static_cast<std::size_t>(3 * i + c)], v);
        }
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
    long long invalid_total = 0;
    float global_max = 0.0f;
    for (int by = 0; by < wh; ++by) {
        acc.reset(static_cast<std::size_t>(width));
        for (int dy = 0; dy < scale; ++dy) {
            const float* p = rgb.ptr<float>(by * scale + dy);
            if (rowIsFinite(p, 3 * width))
                accumulateFiniteRow(p, 3 * width, acc);
            else
                accumulateRowSkippingNonFinite(p, width, acc);
        }
        auto* mean = out.mean_rgb.ptr<cv::Vec3f>(by);
        auto* mean_y = out.mean_luminance.ptr<float>(by);
        auto* peak_y = out.peak_luminance.ptr<float>(by);
        const float* sum = acc.sum.data();
        const float* mx = acc.max.data();
        for (int bx = 0; bx < ww; ++bx) {
            float s[3] = {0.0f, 0.0f, 0.0f}, m[3] = {0.0f, 0.0f, 0.0f};
            int invalid = 0;
            for (int dx = 0; dx < scale; ++dx) {
                const int i = bx * scale + dx;
                for (int c = 0; c < 3; ++c) {
                    s[c] += sum[3 * i + c];
                    m[c] = std::max(m[c], mx[3 * i + c]);
                }
                invalid += acc.invalid[static_cast<std::size_t>(i)];
            }
            const int valid = scale * scale - invalid;
            const float inv = valid > 0 ? 1.0f / static_cast<float>(valid) : 0.0f;
            mean[bx] = {s[0] * inv, s[1] * inv, s[2] * inv};
            mean_y[bx] = color::luminance(mean[bx][0], mean[bx][1], mean[bx][2]);
            // The luminance of the per-channel maxima: exact for one pixel, and for a block an
            // upper bound that is reached when one pixel (a small light) holds all three maxima.
            peak_y[bx] = color::luminance(m[0], m[1], m[2]);
            global_max = std::max(global_max, peak_y[bx]);
            invalid_total += invalid;
        }
    }
    out.nonfinite = invalid_total;
    out.max_luminance = global_max;
}

} // namespace lumis
