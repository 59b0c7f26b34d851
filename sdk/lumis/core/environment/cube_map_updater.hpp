#pragma once
// Keeps a cube map current with a live panorama while doing as little work as the scene allows:
// a face is rebuilt only when the part of the frame it shows changed by more than a threshold
// (a cheap measure on a fixed sparse sample of the frame), or every `rebuild_interval` frames.
#include <lumis/core/environment/cube_map_builder.hpp>

#include <array>
#include <vector>

namespace lumis {

struct CubeMapUpdateOptions {
    int size = 256;
    CubeMapFormat format = CubeMapFormat::Float;
    double change_threshold = 0.02; // mean |ΔY| / mean Y over a face's samples that triggers a rebuild
    int rebuild_interval = 30;      // rebuild every face at least this often (frames); 0 = never forced
    int samples_per_face = 1024;    // size of the sparse change measure
};

struct CubeMapUpdate {
    std::array<bool, kCubeFaces> rebuilt{};   // faces rebuilt this frame
    std::array<double, kCubeFaces> change{};  // the measured change of each face
    int facesRebuilt() const;
};

class CubeMapUpdater {
public:
    explicit CubeMapUpdater(CubeMapUpdateOptions options = {});

    // Updates `cube` from this frame. The first frame, a new panorama size or new options
    // rebuild everything.
    CubeMapUpdate update(const Panorama& panorama, CubeMap& cube);

private:
    void chooseSamples(int width, int height);

    CubeMapUpdateOptions options_;
    CubeMapBuilder builder_;
    int width_ = 0, height_ = 0;
    long long frame_ = 0;
    std::array<long long, kCubeFaces> last_rebuild_{};
    std::vector<int> sample_pixel_;             // source pixel index, grouped by face
    std::array<int, kCubeFaces + 1> sample_begin_{};
    std::vector<float> reference_;              // luminance of the samples at each face's last rebuild
};

} // namespace lumis
