#include "core/lights/working_image.hpp"

#include "core/image/color.hpp"

#include <opencv2/core/hal/intrin.hpp>

#include <algorithm>
#include <vector>

namespace lumis {
namespace {

// Per-row scratch, reused across rows and frames.
struct RowScratch {
    std::vector<float> r, g, b, y, valid;
    void resize(std::size_t n)
    {
        r.resize(n);
        g.resize(n);
        b.resize(n);
        y.resize(n);
        valid.resize(n);
    }
};

// Splits one interleaved source row into clean planes: NaN/Inf pixels become 0 with valid = 0,
// negative channels become 0. This loop touches every source pixel and bounds the cost of the
// whole detection, so it uses OpenCV's portable SIMD (SSE2/NEON baseline).
void decodeRow(const float* p, int n, RowScratch& s)
{
    float* r = s.r.data();
    float* g = s.g.data();
    float* b = s.b.data();
    float* y = s.y.data();
    float* v = s.valid.data();
    int i = 0;
#if CV_SIMD128
    const cv::v_float32x4 zero = cv::v_setzero_f32(), one = cv::v_setall_f32(1.0f);
    const cv::v_float32x4 kr = cv::v_setall_f32(color::kLumaR), kg = cv::v_setall_f32(color::kLumaG),
                          kb = cv::v_setall_f32(color::kLumaB);
    for (; i + 4 <= n; i += 4) {
        cv::v_float32x4 pr, pg, pb;
        cv::v_load_deinterleave(p + 3 * i, pr, pg, pb);
        const cv::v_float32x4 sum = pr + pg + pb;
        const cv::v_float32x4 ok = (sum - sum) == zero; // all-ones lanes where every channel is finite
        pr = cv::v_select(ok, cv::v_max(pr, zero), zero);
        pg = cv::v_select(ok, cv::v_max(pg, zero), zero);
        pb = cv::v_select(ok, cv::v_max(pb, zero), zero);
        cv::v_store(r + i, pr);
        cv::v_store(g + i, pg);
        cv::v_store(b + i, pb);
        cv::v_store(y + i, cv::v_fma(pb, kb, cv::v_fma(pg, kg, pr * kr)));
        cv::v_store(v + i, cv::v_select(ok, one, zero));
    }
#endif
    for (; i < n; ++i) {
        const float pr = p[3 * i], pg = p[3 * i + 1], pb = p[3 * i + 2];
        const float sum = pr + pg + pb;
        const bool ok = (sum - sum) == 0.0f; // 0 when finite, NaN if any channel is NaN/Inf
        r[i] = ok && pr > 0.0f ? pr : 0.0f;
        g[i] = ok && pg > 0.0f ? pg : 0.0f;
        b[i] = ok && pb > 0.0f ? pb : 0.0f;
        y[i] = color::kLumaR * r[i] + color::kLumaG * g[i] + color::kLumaB * b[i];
        v[i] = ok ? 1.0f : 0.0f;
    }
}

// acc[i] += x[i] and peak[i] = max(peak[i], y[i]) over a whole row (vectorised by the compiler).
void accumulateRow(const RowScratch& s, int n, RowScratch& acc)
{
    const auto add = [n](const float* __restrict x, float* __restrict a) {
        for (int i = 0; i < n; ++i)
            a[i] += x[i];
    };
    add(s.r.data(), acc.r.data());
    add(s.g.data(), acc.g.data());
    add(s.b.data(), acc.b.data());
    add(s.valid.data(), acc.valid.data());
    const float* __restrict y = s.y.data();
    float* __restrict peak = acc.y.data();
    for (int i = 0; i < n; ++i)
        peak[i] = peak[i] > y[i] ? peak[i] : y[i];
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

    // Rows of a block are summed column by column first (vector adds), then each block's
    // columns once per block row.
    thread_local RowScratch row, acc;
    row.resize(static_cast<std::size_t>(width));
    acc.resize(static_cast<std::size_t>(width));

    thread_local std::vector<float> inverse_count;
    inverse_count.resize(static_cast<std::size_t>(scale * scale + 1));
    inverse_count[0] = 0.0f;
    for (std::size_t n = 1; n < inverse_count.size(); ++n)
        inverse_count[n] = 1.0f / static_cast<float>(n);

    double valid_total = 0.0;
    float global_max = 0.0f;
    for (int by = 0; by < wh; ++by) {
        decodeRow(rgb.ptr<float>(by * scale), width, scale == 1 ? acc : row);
        if (scale > 1) {
            acc.r = row.r;
            acc.g = row.g;
            acc.b = row.b;
            acc.y = row.y;
            acc.valid = row.valid;
            for (int dy = 1; dy < scale; ++dy) {
                decodeRow(rgb.ptr<float>(by * scale + dy), width, row);
                accumulateRow(row, width, acc);
            }
        }
        auto* mean = out.mean_rgb.ptr<cv::Vec3f>(by);
        auto* mean_y = out.mean_luminance.ptr<float>(by);
        auto* peak_y = out.peak_luminance.ptr<float>(by);
        if (scale == 1) {
            for (int i = 0; i < width; ++i) {
                mean[i] = {acc.r[i], acc.g[i], acc.b[i]};
                global_max = std::max(global_max, acc.y[i]);
                valid_total += acc.valid[i];
            }
            std::copy(acc.y.begin(), acc.y.end(), mean_y);
            std::copy(acc.y.begin(), acc.y.end(), peak_y);
            continue;
        }
        int i = 0;
        for (int bx = 0; bx < ww; ++bx) {
            float sr = 0.0f, sg = 0.0f, sb = 0.0f, pk = 0.0f, n = 0.0f;
            for (int dx = 0; dx < scale; ++dx, ++i) {
                sr += acc.r[i];
                sg += acc.g[i];
                sb += acc.b[i];
                pk = std::max(pk, acc.y[i]);
                n += acc.valid[i];
            }
            const float inv = inverse_count[static_cast<std::size_t>(n)];
            mean[bx] = {sr * inv, sg * inv, sb * inv};
            mean_y[bx] = color::luminance(mean[bx][0], mean[bx][1], mean[bx][2]);
            peak_y[bx] = pk;
            global_max = std::max(global_max, pk);
            valid_total += n;
        }
    }
    out.nonfinite = static_cast<long long>(rgb.total()) - static_cast<long long>(valid_total);
    out.max_luminance = global_max;
}

} // namespace lumis
