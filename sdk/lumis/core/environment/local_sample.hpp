#pragma once
// Local samples of the AR camera image around a virtual object (the thesis' local IBL): the
// image region below and around the object, cut into a fixed-size texture.
#include <lumis/core/spatial/aabb.hpp>
#include <lumis/core/spatial/pinhole_camera.hpp>

#include <opencv2/core/mat.hpp>

#include <optional>
#include <unordered_map>

namespace lumis {

struct LocalSampleOptions {
    int size = 64;              // output texture is size × size
    double margin = 0.25;       // grow the projected box by this fraction of its size on each side
    double below = 0.5;         // and extend it downwards (image +y) by this fraction of its height:
                                // the floor under the object is what lights it from below
};

struct LocalSample {
    cv::Mat texture;            // size × size, same type as the frame
    cv::Rect region;            // the frame region it was cut from (clamped to the frame)
};

// Cuts the sample, or returns nothing when the box is entirely behind the camera or projects
// outside the frame. Throws lumis::Error for an empty frame, a frame whose size differs from the
// camera's, or a non-positive size.
std::optional<LocalSample> sampleAroundObject(const cv::Mat& frame, const PinholeCamera& camera,
                                              const Aabb& object, const LocalSampleOptions& options = {});

// Rate limit per object: a new sample is taken every `interval` frames, or sooner when the
// object or the camera moved more than the given distances (metres) or turned (degrees).
struct LocalSamplerOptions {
    LocalSampleOptions sample;
    int interval = 10;
    double move_threshold = 0.02;
    double turn_threshold_deg = 2.0;
};

class LocalSampler {
public:
    explicit LocalSampler(LocalSamplerOptions options = {}) : options_(options) {}

    // Returns the object's current sample (possibly from an earlier frame); nothing when the
    // object is not in view. `frame_index` increases by one per video frame.
    const LocalSample* update(int object_id, long long frame_index, const cv::Mat& frame,
                              const PinholeCamera& camera, const Aabb& object);

    // How many samples were actually cut (for tests and statistics).
    long long samplesTaken() const { return samples_taken_; }

private:
    struct State {
        std::optional<LocalSample> sample;
        long long frame = -1;
        Aabb box;
        PinholeCamera camera;
    };
    LocalSamplerOptions options_;
    std::unordered_map<int, State> objects_;
    long long samples_taken_ = 0;
};

} // namespace lumis
