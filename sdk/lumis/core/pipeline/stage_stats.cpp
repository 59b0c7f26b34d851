#include <lumis/core/pipeline/stage_stats.hpp>

#include <algorithm>
#include <cmath>

namespace lumis {

const char* toString(Stage stage)
{
    switch (stage) {
    case Stage::DecodePanorama: return "decode_panorama";
    case Stage::Stitch: return "stitch";
    case Stage::Lights: return "lights";
    case Stage::AmbientSh: return "ambient_sh";
    case Stage::CubeMap: return "cube_map";
    case Stage::Prefilter: return "prefilter";
    case Stage::DecodeAr: return "decode_ar";
    case Stage::Tracking: return "tracking";
    case Stage::LocalSamples: return "local_samples";
    case Stage::Count: break;
    }
    return "?";
}

void StageTimer::recordRun(double ms)
{
    ++stats_.runs;
    stats_.total_ms += ms;
    stats_.max_ms = std::max(stats_.max_ms, ms);
    if (recent_.size() < kWindow) {
        recent_.push_back(ms);
    } else {
        recent_[next_] = ms;
        next_ = (next_ + 1) % kWindow;
    }
}

StageStats StageTimer::stats() const
{
    StageStats s = stats_;
    if (s.runs > 0)
        s.mean_ms = s.total_ms / static_cast<double>(s.runs);
    if (!recent_.empty()) {
        std::vector<double> sorted = recent_;
        // Nearest-rank percentile: the smallest value with at least 95 % of the runs at or below it.
        const auto rank = static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(sorted.size())));
        const std::size_t k = std::clamp<std::size_t>(rank, 1, sorted.size()) - 1;
        std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(k), sorted.end());
        s.p95_ms = sorted[k];
    }
    return s;
}

void StageTimer::reset()
{
    stats_ = {};
    recent_.clear();
    next_ = 0;
}

} // namespace lumis
