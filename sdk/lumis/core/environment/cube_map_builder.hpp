#pragma once
// Equirectangular panorama → cube map (docs/environment.md). Each texel is the area average of
// the source pixels whose centres fall in it (an exact partition of the source: a light of one
// pixel lands in exactly one texel, never lost, never doubled); texels finer than the source
// (fewer than two pixels) are bilinear lookups across the seam instead. The resampling table is
// computed once per (panorama size, face size) and reused every frame.
#include <lumis/core/environment/cube_map.hpp>
#include <lumis/core/image/panorama.hpp>

#include <array>
#include <cstdint>
#include <vector>

namespace lumis {

// Largest face size the builder accepts. A 4096² face samples a 16384×8192 panorama at one texel
// per pixel, more than the largest panorama lumis reads (kMaxImagePixels, 64 Mpx ≈ 11585×5793),
// so larger faces only interpolate. Memory grows with 6·N² (about 57 bytes a texel with two
// threads: 1.4 GB measured at 2048, so about 6 GB at 4096; 10.8 GB was measured at 8192 before the
// limit), which is what the limit bounds. The per-thread sums are capped at 1 GiB in all.
inline constexpr int kMaxCubeFaceSize = 4096;

enum class CubeMapFormat {
    Float, // CV_32FC3 linear RGB
    Srgb8, // CV_8UC3 sRGB-encoded, clipped at 1 (for LDR sources and 8-bit textures)
};

class CubeMapBuilder {
public:
    // Rebuilds all faces of `cube` (its buffers are reused when size and format are unchanged).
    // Work is split across OpenCV's thread pool. Throws lumis::Error for size < 1 or
    // size > kMaxCubeFaceSize.
    void build(const Panorama& panorama, int size, CubeMapFormat format, CubeMap& cube);

    // The same for the faces marked in `faces` only.
    void buildFaces(const Panorama& panorama, int size, CubeMapFormat format, const std::array<bool, kCubeFaces>& faces,
                    CubeMap& cube);

private:
    struct Span {
        std::int32_t start; // first source pixel (row · width + column)
        std::int16_t count; // consecutive pixels of that row in the texel
        std::int16_t face;
        std::int32_t texel; // index over all faces (face · N² + row · N + column)
        float weight;       // their row's solid angle
    };
    struct BilinearTap {
        std::int32_t texel;    // within its face
        std::int32_t top_left; // source pixel index of the tap's top-left pixel
        std::int32_t right;    // offset to the right neighbour (1, or 1 − width across the seam)
        std::int32_t down;     // offset to the row below (width, or 0 on the last row)
        float fx, fy;
    };
    void prepare(int width, int height, int size);
    void accumulate(const Panorama& panorama, const std::array<bool, kCubeFaces>& faces);
    void finishFace(const Panorama& panorama, int face, CubeMapFormat format, cv::Mat& out);
    void averageFiniteOnly(const cv::Vec3f* source, int face, cv::Vec3f* linear) const;

    int width_ = 0, height_ = 0, size_ = 0;
    std::vector<Span> spans_;                   // in source order: one streaming pass per frame
    std::vector<std::vector<cv::Vec3f>> sums_;  // per worker stripe: Σ weight · pixel per texel
    std::vector<float> inverse_weight_;         // per texel: 1 / Σ weight of its pixels (0: bilinear)
    std::vector<BilinearTap> bilinear_;         // texels finer than the source, grouped by face
    std::array<std::int32_t, kCubeFaces + 1> bilinear_begin_{};
    // Faces that are mostly finer than the source are looked up whole by cv::remap (its SIMD
    // fixed-point path beats the taps there); their area-averaged texels then overwrite.
    std::array<cv::Mat, kCubeFaces> remap_xy_, remap_fraction_;
};

} // namespace lumis
