#include "core/environment/cube_map_builder.hpp"

#include "core/error.hpp"
#include "core/image/color.hpp"
#include "core/sphere/equirect.hpp"
#include "core/sphere/equirect_grid.hpp"

#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace lumis {
namespace {

bool finite(float x) { return x - x == 0.0f; }

std::uint8_t encodeSrgb8(float linear)
{
    const float c = linear > 0.0f ? (linear < 1.0f ? linear : 1.0f) : 0.0f; // NaN → 0
    return static_cast<std::uint8_t>(color::linearToSrgb(c) * 255.0f + 0.5f);
}

} // namespace

void CubeMapBuilder::prepare(int width, int height, int size)
{
    if (width == width_ && height == height_ && size == size_)
        return;
    width_ = width;
    height_ = height;
    size_ = size;
    const std::size_t texels = 6 * static_cast<std::size_t>(size) * static_cast<std::size_t>(size);
    const std::size_t per_face = static_cast<std::size_t>(size) * static_cast<std::size_t>(size);

    // Every source pixel centre goes to the texel it falls in; runs along a row become spans.
    EquirectGrid grid(width, height);
    struct RawSpan {
        std::int32_t texel;
        Span span;
    };
    std::vector<RawSpan> raw;
    std::vector<std::int32_t> pixel_count(texels, 0);
    for (int j = 0; j < height; ++j) {
        const auto weight = static_cast<float>(grid.solidAngle(j));
        int current = -1;
        for (int i = 0; i < width; ++i) {
            double s = 0, t = 0;
            const int face = static_cast<int>(cubeFaceOf(worldToCube(grid.direction(i, j)), s, t));
            const int c = std::clamp(static_cast<int>(s * size), 0, size - 1);
            const int r = std::clamp(static_cast<int>(t * size), 0, size - 1);
            const auto texel = static_cast<std::int32_t>(static_cast<std::size_t>(face) * per_face +
                                                         static_cast<std::size_t>(r * size + c));
            ++pixel_count[static_cast<std::size_t>(texel)];
            if (texel == current) {
                ++raw.back().span.count;
            } else {
                raw.push_back({texel, {j * width + i, 1, 0, weight}});
                current = texel;
            }
        }
    }

    // Keep the spans of texels coarser than the source (the others become bilinear taps),
    // grouped by face and in source order within a face, so that a face streams through the
    // source rows it covers.
    span_begin_.fill(0);
    for (const RawSpan& r : raw)
        if (pixel_count[static_cast<std::size_t>(r.texel)] >= 2)
            ++span_begin_[static_cast<std::size_t>(r.texel) / per_face + 1];
    for (int f = 0; f < kCubeFaces; ++f)
        span_begin_[static_cast<std::size_t>(f) + 1] += span_begin_[static_cast<std::size_t>(f)];
    spans_.resize(static_cast<std::size_t>(span_begin_[kCubeFaces]));
    std::array<std::int32_t, kCubeFaces> fill{};
    std::copy(span_begin_.begin(), span_begin_.end() - 1, fill.begin());
    inverse_weight_.assign(texels, 0.0f);
    std::vector<double> weight_sum(texels, 0.0);
    for (const RawSpan& r : raw) {
        const auto t = static_cast<std::size_t>(r.texel);
        if (pixel_count[t] < 2)
            continue;
        Span span = r.span;
        span.texel = static_cast<std::int32_t>(t % per_face);
        spans_[static_cast<std::size_t>(fill[t / per_face]++)] = span;
        weight_sum[t] += static_cast<double>(r.span.weight) * r.span.count;
    }
    for (int face = 0; face < kCubeFaces; ++face) {
        cv::Mat map_x(size, size, CV_32F), map_y(size, size, CV_32F);
        bool has_bilinear = false;
        for (int r = 0; r < size; ++r) {
            for (int c = 0; c < size; ++c) {
                const std::size_t t = static_cast<std::size_t>(face) * per_face + static_cast<std::size_t>(r * size + c);
                if (pixel_count[t] >= 2)
                    inverse_weight_[t] = static_cast<float>(1.0 / weight_sum[t]);
                else
                    has_bilinear = true;
                const glm::dvec3 d = cubeToWorld(cubeFaceDirection(static_cast<CubeFace>(face), (c + 0.5) / size,
                                                                   (r + 0.5) / size));
                const glm::dvec2 uv = equirect::uvFromDirection(d / std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z));
                // Columns wrap across the seam (BORDER_WRAP); rows clamp at the poles.
                map_x.at<float>(r, c) = static_cast<float>(uv.x * width - 0.5);
                map_y.at<float>(r, c) = static_cast<float>(std::clamp(uv.y * height - 0.5, 0.0, height - 1.0));
            }
        }
        face_has_bilinear_[static_cast<std::size_t>(face)] = has_bilinear;
        if (has_bilinear)
            cv::convertMaps(map_x, map_y, remap_xy_[static_cast<std::size_t>(face)],
                            remap_fraction_[static_cast<std::size_t>(face)], CV_16SC2);
    }
}

void CubeMapBuilder::averageFiniteOnly(const cv::Vec3f* src, int face, std::vector<cv::Vec3f>& linear) const
{
    const std::size_t per_face = static_cast<std::size_t>(size_) * static_cast<std::size_t>(size_);
    std::vector<double> acc(3 * per_face, 0.0), weight(per_face, 0.0);
    for (std::int32_t k = span_begin_[static_cast<std::size_t>(face)]; k < span_begin_[static_cast<std::size_t>(face) + 1];
         ++k) {
        const Span& span = spans_[static_cast<std::size_t>(k)];
        const auto t = static_cast<std::size_t>(span.texel);
        for (int q = 0; q < span.count; ++q) {
            const cv::Vec3f& p = src[span.start + q];
            if (!finite(p[0] + p[1] + p[2]))
                continue;
            for (std::size_t c = 0; c < 3; ++c)
                acc[3 * t + c] += static_cast<double>(span.weight) * p[static_cast<int>(c)];
            weight[t] += span.weight;
        }
    }
    for (std::size_t t = 0; t < per_face; ++t) {
        if (inverse_weight_[static_cast<std::size_t>(face) * per_face + t] == 0.0f)
            continue; // a bilinear texel
        for (std::size_t c = 0; c < 3; ++c)
            linear[t][static_cast<int>(c)] = weight[t] > 0.0 ? static_cast<float>(acc[3 * t + c] / weight[t]) : 0.0f;
    }
}

void CubeMapBuilder::buildFace(const Panorama& pano, int face, CubeMapFormat format, cv::Mat& out) const
{
    const int n = size_;
    const std::size_t per_face = static_cast<std::size_t>(n) * static_cast<std::size_t>(n);
    const auto* src = pano.rgb.ptr<cv::Vec3f>(0);
    thread_local std::vector<cv::Vec3f> linear;
    linear.resize(per_face);

    // Area-averaged texels: stream through the face's spans in source order, adding each run of
    // pixels to its texel.
    std::fill(linear.begin(), linear.end(), cv::Vec3f(0.0f, 0.0f, 0.0f));
    for (std::int32_t k = span_begin_[static_cast<std::size_t>(face)]; k < span_begin_[static_cast<std::size_t>(face) + 1];
         ++k) {
        const Span& span = spans_[static_cast<std::size_t>(k)];
        const cv::Vec3f* p = src + span.start;
        float sr = 0.0f, sg = 0.0f, sb = 0.0f;
        for (int q = 0; q < span.count; ++q) {
            sr += p[q][0];
            sg += p[q][1];
            sb += p[q][2];
        }
        cv::Vec3f& acc = linear[static_cast<std::size_t>(span.texel)];
        acc[0] += span.weight * sr;
        acc[1] += span.weight * sg;
        acc[2] += span.weight * sb;
    }
    bool nonfinite = false;
    for (std::size_t k = 0; k < per_face; ++k) {
        const float inv = inverse_weight_[static_cast<std::size_t>(face) * per_face + k];
        linear[k] *= inv;
        nonfinite = nonfinite || !finite(linear[k][0] + linear[k][1] + linear[k][2]);
    }
    if (nonfinite)
        averageFiniteOnly(src, face, linear); // NaN/Inf in the source: rare, done slowly
    // Bilinear texels (the face is finer than the source there).
    if (face_has_bilinear_[static_cast<std::size_t>(face)]) {
        thread_local cv::Mat looked_up;
        cv::remap(pano.rgb, looked_up, remap_xy_[static_cast<std::size_t>(face)],
                  remap_fraction_[static_cast<std::size_t>(face)], cv::INTER_LINEAR, cv::BORDER_WRAP);
        const auto* l = looked_up.ptr<cv::Vec3f>(0);
        for (std::size_t k = 0; k < per_face; ++k) {
            if (inverse_weight_[static_cast<std::size_t>(face) * per_face + k] != 0.0f)
                continue;
            linear[k] = finite(l[k][0] + l[k][1] + l[k][2]) ? l[k] : cv::Vec3f(0.0f, 0.0f, 0.0f);
        }
    }

    if (format == CubeMapFormat::Float) {
        out.create(n, n, CV_32FC3);
        std::copy(linear.begin(), linear.end(), out.ptr<cv::Vec3f>(0));
    } else {
        out.create(n, n, CV_8UC3);
        auto* o = out.ptr<cv::Vec3b>(0);
        for (std::size_t k = 0; k < per_face; ++k)
            o[k] = {encodeSrgb8(linear[k][0]), encodeSrgb8(linear[k][1]), encodeSrgb8(linear[k][2])};
    }
}

void CubeMapBuilder::build(const Panorama& pano, int size, CubeMapFormat format, CubeMap& cube)
{
    buildFaces(pano, size, format, {true, true, true, true, true, true}, cube);
}

void CubeMapBuilder::buildFaces(const Panorama& pano, int size, CubeMapFormat format,
                                const std::array<bool, kCubeFaces>& faces, CubeMap& cube)
{
    if (size < 1)
        throw Error("cube map size must be at least 1, got " + std::to_string(size));
    if (pano.rgb.empty() || pano.rgb.type() != CV_32FC3 || pano.width() != 2 * pano.height())
        throw Error("cube map needs a 2:1 CV_32FC3 panorama; '" + pano.source + "' is not one");
    if (!pano.rgb.isContinuous())
        throw Error("cube map needs a continuous panorama buffer ('" + pano.source + "')");
    prepare(pano.width(), pano.height(), size);
    // A face left as it was must still match the others' size and format.
    const int type = format == CubeMapFormat::Float ? CV_32FC3 : CV_8UC3;
    bool all = cube.size != size;
    for (const cv::Mat& f : cube.faces)
        all = all || f.type() != type || f.rows != size;
    cube.size = size;
    std::vector<int> todo;
    for (int f = 0; f < kCubeFaces; ++f)
        if (all || faces[static_cast<std::size_t>(f)])
            todo.push_back(f);
    cv::parallel_for_(cv::Range(0, static_cast<int>(todo.size())), [&](const cv::Range& range) {
        for (int k = range.start; k < range.end; ++k) {
            const int f = todo[static_cast<std::size_t>(k)];
            buildFace(pano, f, format, cube.faces[static_cast<std::size_t>(f)]);
        }
    });
}

} // namespace lumis
