#include <lumis/core/environment/cube_map_updater.hpp>

#include <lumis/core/error.hpp>
#include <lumis/core/image/color.hpp>
#include <lumis/core/sphere/equirect.hpp>

#include <algorithm>
#include <cmath>

namespace lumis {

int CubeMapUpdate::facesRebuilt() const
{
    return static_cast<int>(std::count(rebuilt.begin(), rebuilt.end(), true));
}

CubeMapUpdater::CubeMapUpdater(CubeMapUpdateOptions options) : options_(options)
{
    if (options_.size < 1 || options_.samples_per_face < 1 || options_.rebuild_interval < 0 ||
        !(options_.change_threshold >= 0.0))
        throw Error("cube map update options: size and samples_per_face must be >= 1, rebuild_interval >= 0, "
                    "change_threshold >= 0");
}

// A fixed, evenly spread set of directions per face (a grid on the face), mapped to source
// pixels once per panorama size.
void CubeMapUpdater::chooseSamples(int width, int height)
{
    width_ = width;
    height_ = height;
    const int side = std::max(1, static_cast<int>(std::lround(std::sqrt(options_.samples_per_face))));
    sample_pixel_.clear();
    for (int f = 0; f < kCubeFaces; ++f) {
        sample_begin_[static_cast<std::size_t>(f)] = static_cast<int>(sample_pixel_.size());
        for (int r = 0; r < side; ++r)
            for (int c = 0; c < side; ++c) {
                const glm::dvec3 d = cubeToWorld(cubeFaceDirection(static_cast<CubeFace>(f), (c + 0.5) / side,
                                                                   (r + 0.5) / side));
                const glm::dvec2 uv = equirect::uvFromDirection(d / std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z));
                const int i = std::clamp(static_cast<int>(uv.x * width), 0, width - 1);
                const int j = std::clamp(static_cast<int>(uv.y * height), 0, height - 1);
                sample_pixel_.push_back(j * width + i);
            }
    }
    sample_begin_[kCubeFaces] = static_cast<int>(sample_pixel_.size());
    reference_.assign(sample_pixel_.size(), 0.0f);
}

CubeMapUpdate CubeMapUpdater::update(const Panorama& pano, CubeMap& cube)
{
    CubeMapUpdate result;
    const bool first = pano.width() != width_ || pano.height() != height_ || cube.size != options_.size;
    if (first)
        chooseSamples(pano.width(), pano.height());

    const auto* src = pano.rgb.ptr<cv::Vec3f>(0);
    for (int f = 0; f < kCubeFaces; ++f) {
        const auto fi = static_cast<std::size_t>(f);
        double diff = 0.0, level = 0.0;
        for (int k = sample_begin_[fi]; k < sample_begin_[fi + 1]; ++k) {
            const cv::Vec3f& p = src[sample_pixel_[static_cast<std::size_t>(k)]];
            float y = color::luminance(p[0], p[1], p[2]);
            y = y - y == 0.0f ? y : 0.0f; // NaN/Inf samples count as black
            diff += std::abs(y - reference_[static_cast<std::size_t>(k)]);
            level += std::max(y, reference_[static_cast<std::size_t>(k)]);
        }
        result.change[fi] = level > 0.0 ? diff / level : 0.0;
        const bool due = options_.rebuild_interval > 0 && frame_ - last_rebuild_[fi] >= options_.rebuild_interval;
        result.rebuilt[fi] = first || due || result.change[fi] > options_.change_threshold;
        if (result.rebuilt[fi]) {
            last_rebuild_[fi] = frame_;
            for (int k = sample_begin_[fi]; k < sample_begin_[fi + 1]; ++k) {
                const cv::Vec3f& p = src[sample_pixel_[static_cast<std::size_t>(k)]];
                const float y = color::luminance(p[0], p[1], p[2]);
                reference_[static_cast<std::size_t>(k)] = y - y == 0.0f ? y : 0.0f;
            }
        }
    }
    if (result.facesRebuilt() > 0)
        builder_.buildFaces(pano, options_.size, options_.format, result.rebuilt, cube);
    ++frame_;
    return result;
}

} // namespace lumis
