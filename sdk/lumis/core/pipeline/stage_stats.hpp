#pragma once
// Per-stage bookkeeping of the frame pipeline: how often a stage ran, why it was skipped, and
// its cost (mean and 95th percentile over the most recent runs).
#include <array>
#include <cstddef>
#include <vector>

namespace lumis {

enum class Stage {
    DecodePanorama, // compressed 360° frame → pixels, sRGB → linear
    Stitch,         // dual fisheye → equirectangular
    Lights,         // incident-light detection + temporal filter
    AmbientSh,      // the SH the renderer uses (the ambient part when lights are direct)
    CubeMap,        // panorama → cube map (changed faces only)
    Prefilter,      // GGX mip chain of the cube map
    DecodeAr,       // AR camera frame → pixels
    Tracking,       // marker pose of the AR camera
    LocalSamples,   // AR image around each visible object
    Count
};
inline constexpr std::size_t kStageCount = static_cast<std::size_t>(Stage::Count);

const char* toString(Stage stage);

struct StageStats {
    long long runs = 0;
    long long skipped_interval = 0;  // due by demand but not by its every-N-frames interval
    long long skipped_unchanged = 0; // its input barely changed since its last run
    double mean_ms = 0.0;            // over all runs
    double p95_ms = 0.0;             // over the most recent runs (see StageTimer::kWindow)
    double max_ms = 0.0;
    double total_ms = 0.0;
};

// Accumulates one stage's durations.
class StageTimer {
public:
    static constexpr std::size_t kWindow = 1024; // runs kept for the percentile

    void recordRun(double ms);
    void recordSkipInterval() { ++stats_.skipped_interval; }
    void recordSkipUnchanged() { ++stats_.skipped_unchanged; }
    // Stats with mean and p95 brought up to date.
    StageStats stats() const;
    void reset();

private:
    StageStats stats_;
    std::vector<double> recent_; // ring buffer of the last kWindow durations
    std::size_t next_ = 0;
};

} // namespace lumis
