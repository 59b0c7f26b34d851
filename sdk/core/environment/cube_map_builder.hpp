#pragma once
// Equirectangular panorama → cube map (docs/environment.md). Each texel is the area average of
// the source pixels whose centres fall in it (an exact partition of the source: a light of one
// pixel lands in exactly one texel, never lost, never doubled); texels finer than the source
// (fewer than two pixels) are bilinear lookups across the seam instead. The resampling table is
// computed once per (panorama size, face size) and reused every frame.
#include "core/environment/cube_map.hpp"
#include "core/image/panorama.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace lumis {

enum class CubeMapFormat {
    Float, // CV_32FC3 linear RGB
    Srgb8, // CV_8UC3 sRGB-encoded, clipped at 1 (for LDR sources and 8-bit textures)
};

class CubeMapBuilder {
public:
    // Rebuilds all faces of `cube` (its buffers are reused when size and format are unchanged).
    // Work is split across OpenCV's thread pool. Throws lumis::Error for size < 1.
    void build(const Panorama& panorama, int size, CubeMapFormat format, CubeMap& cube);

    // The same for the faces marked in `faces` only.
    void buildFaces(const Panorama& panorama, int size, CubeMapFormat format, const std::array<bool, kCubeFaces>& faces,
                    CubeMap& cube);

private:
    struct Span {
        std::int32_t start; // first source pixel (row · width + column)
        std::int32_t count; // consecutive pixels of that row in the texel
        std::int32_t texel; // within its face
        float weight;       // their row's solid angle
    };
    void prepare(int width, int height, int size);
    void buildFace(const Panorama& panorama, int face, CubeMapFormat format, cv::Mat& out) const;
    void averageFiniteOnly(const cv::Vec3f* source, int face, std::vector<cv::Vec3f>& linear) const;

    int width_ = 0, height_ = 0, size_ = 0;
    std::vector<Span> spans_;                 // grouped by face, in source order within a face
    std::array<std::int32_t, kCubeFaces + 1> span_begin_{};
    std::vector<float> inverse_weight_;       // per texel: 1 / Σ weight of its pixels (0: bilinear)
    // Texels finer than the source: bilinear lookups done by cv::remap with fixed-point maps
    // (per face, for every texel; the area-averaged texels then overwrite theirs).
    std::array<cv::Mat, kCubeFaces> remap_xy_, remap_fraction_;
    std::array<bool, kCubeFaces> face_has_bilinear_{};
};

} // namespace lumis
