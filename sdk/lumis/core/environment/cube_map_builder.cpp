#include <lumis/core/environment/cube_map_builder.hpp>

#include <lumis/core/error.hpp>
#include <lumis/core/image/color.hpp>
#include <lumis/core/sphere/equirect.hpp>
#include <lumis/core/sphere/detail/equirect_grid.hpp>

#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace lumis {
namespace {

bool finite(float x) { return x - x == 0.0f; }

// All three channels finite, tested per channel (× 0 turns ±Inf into NaN): a sum of channels
// would overflow on finite values near FLT_MAX and lose them.
bool finitePixel(float r, float g, float b) { return finite(r * 0.0f + g * 0.0f + b * 0.0f); }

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
    const std::size_t per_face = static_cast<std::size_t>(size) * static_cast<std::size_t>(size);
    const std::size_t texels = kCubeFaces * per_face;

    // Every source pixel centre goes to the texel it falls in; runs along a row become spans.
    EquirectGrid grid(width, height);
    std::vector<Span> raw;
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
            if (texel == current && raw.back().count < 32767) {
                ++raw.back().count;
            } else {
                raw.push_back({j * width + i, 1, static_cast<std::int16_t>(face), texel, weight});
                current = texel;
            }
        }
    }

    // Keep the spans of texels coarser than the source (two pixels or more), in source order,
    // so that a frame streams through the source once; the other texels become bilinear taps.
    spans_.clear();
    inverse_weight_.assign(texels, 0.0f);
    std::vector<double> weight_sum(texels, 0.0);
    for (const Span& span : raw) {
        const auto t = static_cast<std::size_t>(span.texel);
        if (pixel_count[t] < 2)
            continue;
        spans_.push_back(span);
        weight_sum[t] += static_cast<double>(span.weight) * span.count;
    }
    bilinear_.clear();
    for (int face = 0; face < kCubeFaces; ++face) {
        bilinear_begin_[static_cast<std::size_t>(face)] = static_cast<std::int32_t>(bilinear_.size());
        cv::Mat map_x(size, size, CV_32F), map_y(size, size, CV_32F);
        for (int r = 0; r < size; ++r) {
            for (int c = 0; c < size; ++c) {
                const std::size_t t = static_cast<std::size_t>(face) * per_face + static_cast<std::size_t>(r * size + c);
                if (pixel_count[t] >= 2) {
                    inverse_weight_[t] = static_cast<float>(1.0 / weight_sum[t]);
                    continue;
                }
                const glm::dvec3 d = cubeToWorld(cubeFaceDirection(static_cast<CubeFace>(face), (c + 0.5) / size,
                                                                   (r + 0.5) / size));
                const glm::dvec2 uv = equirect::uvFromDirection(d / std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z));
                const double x = uv.x * width - 0.5;
                const double y = std::clamp(uv.y * height - 0.5, 0.0, height - 1.0);
                const int x0 = static_cast<int>(std::floor(x));
                const int y0 = std::min(static_cast<int>(y), height - 1);
                const int col = (x0 % width + width) % width;
                map_x.at<float>(r, c) = static_cast<float>(x);
                map_y.at<float>(r, c) = static_cast<float>(y);
                BilinearTap tap;
                tap.texel = r * size + c;
                tap.top_left = y0 * width + col;
                tap.right = col == width - 1 ? 1 - width : 1; // wraps across the seam
                tap.down = y0 == height - 1 ? 0 : width;      // clamps at the pole
                tap.fx = static_cast<float>(x - x0);
                tap.fy = static_cast<float>(y - y0);
                bilinear_.push_back(tap);
            }
        }
        const auto taps = static_cast<std::size_t>(static_cast<std::int32_t>(bilinear_.size()) -
                                                   bilinear_begin_[static_cast<std::size_t>(face)]);
        remap_xy_[static_cast<std::size_t>(face)].release();
        remap_fraction_[static_cast<std::size_t>(face)].release();
        if (2 * taps > per_face) { // BORDER_WRAP wraps the columns across the seam; rows are clamped
            cv::convertMaps(map_x, map_y, remap_xy_[static_cast<std::size_t>(face)],
                            remap_fraction_[static_cast<std::size_t>(face)], CV_16SC2);
            // The face is looked up by remap: its taps (24 bytes a texel) are not needed.
            bilinear_.resize(static_cast<std::size_t>(bilinear_begin_[static_cast<std::size_t>(face)]));
        }
    }
    bilinear_.shrink_to_fit();
    bilinear_begin_[kCubeFaces] = static_cast<std::int32_t>(bilinear_.size());
}

// One streaming pass over the source: each run of pixels is added to its texel. Stripes of
// spans (bands of rows) run in parallel, each into its own sums.
void CubeMapBuilder::accumulate(const Panorama& pano, const std::array<bool, kCubeFaces>& faces)
{
    const std::size_t texels = inverse_weight_.size();
    // Each stripe keeps its own sums (12 bytes a texel): at most 1 GiB of them, so large faces
    // on many-core machines use fewer stripes rather than 12 bytes a texel per core.
    constexpr std::size_t kStripeSumBudget = std::size_t{1} << 30;
    const auto affordable = static_cast<int>(std::clamp<std::size_t>(kStripeSumBudget / (texels * sizeof(cv::Vec3f)), 1, 8));
    const int stripes = std::min(std::clamp(cv::getNumThreads(), 1, 8), affordable);
    sums_.resize(static_cast<std::size_t>(stripes));
    const auto* src = pano.rgb.ptr<cv::Vec3f>(0);
    const std::size_t n = spans_.size();
    cv::parallel_for_(cv::Range(0, stripes), [&](const cv::Range& range) {
        for (int stripe = range.start; stripe < range.end; ++stripe) {
            std::vector<cv::Vec3f>& sum = sums_[static_cast<std::size_t>(stripe)];
            sum.assign(texels, cv::Vec3f(0.0f, 0.0f, 0.0f));
            const std::size_t begin = n * static_cast<std::size_t>(stripe) / static_cast<std::size_t>(stripes);
            const std::size_t end = n * static_cast<std::size_t>(stripe + 1) / static_cast<std::size_t>(stripes);
            for (std::size_t k = begin; k < end; ++k) {
                const Span& span = spans_[k];
                if (!faces[static_cast<std::size_t>(span.face)])
                    continue;
                const cv::Vec3f* p = src + span.start;
                float r = 0.0f, g = 0.0f, b = 0.0f;
                for (int q = 0; q < span.count; ++q) {
                    r += p[q][0];
                    g += p[q][1];
                    b += p[q][2];
                }
                cv::Vec3f& acc = sum[static_cast<std::size_t>(span.texel)];
                acc[0] += span.weight * r;
                acc[1] += span.weight * g;
                acc[2] += span.weight * b;
            }
        }
    }, stripes);
}

void CubeMapBuilder::averageFiniteOnly(const cv::Vec3f* src, int face, cv::Vec3f* linear) const
{
    const std::size_t per_face = static_cast<std::size_t>(size_) * static_cast<std::size_t>(size_);
    const std::size_t first = static_cast<std::size_t>(face) * per_face;
    std::vector<double> acc(3 * per_face, 0.0), weight(per_face, 0.0);
    for (const Span& span : spans_) {
        if (span.face != face)
            continue;
        const std::size_t t = static_cast<std::size_t>(span.texel) - first;
        for (int q = 0; q < span.count; ++q) {
            const cv::Vec3f& p = src[span.start + q];
            if (!finitePixel(p[0], p[1], p[2]))
                continue;
            for (int c = 0; c < 3; ++c)
                acc[3 * t + static_cast<std::size_t>(c)] += static_cast<double>(span.weight) * p[c];
            weight[t] += span.weight;
        }
    }
    for (std::size_t t = 0; t < per_face; ++t) {
        if (inverse_weight_[first + t] == 0.0f)
            continue; // a bilinear texel
        for (int c = 0; c < 3; ++c)
            linear[t][c] = weight[t] > 0.0 ? static_cast<float>(acc[3 * t + static_cast<std::size_t>(c)] / weight[t]) : 0.0f;
    }
}

void CubeMapBuilder::finishFace(const Panorama& pano, int face, CubeMapFormat format, cv::Mat& out)
{
    const int n = size_;
    const std::size_t per_face = static_cast<std::size_t>(n) * static_cast<std::size_t>(n);
    const std::size_t first = static_cast<std::size_t>(face) * per_face;
    const auto* src = pano.rgb.ptr<cv::Vec3f>(0);
    thread_local std::vector<cv::Vec3f> linear;
    linear.resize(per_face);

    // Area-averaged texels: the stripes' sums over the solid angle of the texel's pixels.
    bool nonfinite = false;
    for (std::size_t k = 0; k < per_face; ++k) {
        cv::Vec3f v = sums_[0][first + k];
        for (std::size_t stripe = 1; stripe < sums_.size(); ++stripe)
            v += sums_[stripe][first + k];
        linear[k] = v * inverse_weight_[first + k];
        nonfinite = nonfinite || !finitePixel(linear[k][0], linear[k][1], linear[k][2]);
    }
    if (nonfinite)
        averageFiniteOnly(src, face, linear.data()); // NaN/Inf in the source: rare, done slowly

    // Bilinear texels (the face is finer than the source there).
    if (!remap_xy_[static_cast<std::size_t>(face)].empty()) {
        thread_local cv::Mat looked_up;
        cv::remap(pano.rgb, looked_up, remap_xy_[static_cast<std::size_t>(face)],
                  remap_fraction_[static_cast<std::size_t>(face)], cv::INTER_LINEAR, cv::BORDER_WRAP);
        const auto* l = looked_up.ptr<cv::Vec3f>(0);
        for (std::size_t k = 0; k < per_face; ++k)
            if (inverse_weight_[first + k] == 0.0f)
                linear[k] = finitePixel(l[k][0], l[k][1], l[k][2]) ? l[k] : cv::Vec3f(0.0f, 0.0f, 0.0f);
    } else {
        for (std::int32_t k = bilinear_begin_[static_cast<std::size_t>(face)];
             k < bilinear_begin_[static_cast<std::size_t>(face) + 1]; ++k) {
        const BilinearTap& tap = bilinear_[static_cast<std::size_t>(k)];
        const cv::Vec3f* p = src + tap.top_left;
        const cv::Vec3f top = p[0] * (1.0f - tap.fx) + p[tap.right] * tap.fx;
        const cv::Vec3f bottom = p[tap.down] * (1.0f - tap.fx) + p[tap.down + tap.right] * tap.fx;
        const cv::Vec3f v = top * (1.0f - tap.fy) + bottom * tap.fy;
        linear[static_cast<std::size_t>(tap.texel)] = finitePixel(v[0], v[1], v[2]) ? v : cv::Vec3f(0.0f, 0.0f, 0.0f);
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
    if (size < 1 || size > kMaxCubeFaceSize)
        throw Error("cube map face size must be 1 to " + std::to_string(kMaxCubeFaceSize) + " pixels, got " +
                    std::to_string(size));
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
    std::array<bool, kCubeFaces> wanted{};
    std::vector<int> todo;
    for (int f = 0; f < kCubeFaces; ++f) {
        wanted[static_cast<std::size_t>(f)] = all || faces[static_cast<std::size_t>(f)];
        if (wanted[static_cast<std::size_t>(f)])
            todo.push_back(f);
    }
    accumulate(pano, wanted);
    cv::parallel_for_(cv::Range(0, static_cast<int>(todo.size())), [&](const cv::Range& range) {
        for (int k = range.start; k < range.end; ++k) {
            const int f = todo[static_cast<std::size_t>(k)];
            finishFace(pano, f, format, cube.faces[static_cast<std::size_t>(f)]);
        }
    });
}

} // namespace lumis
