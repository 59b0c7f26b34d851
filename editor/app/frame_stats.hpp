#pragma once
// The frame-time breakdown over a run (--timing-out): mean and median of each part, over the
// frames after the first few (programs compile, the first estimate runs).
#include "editor_state.hpp"

#include <string>
#include <vector>

namespace lumis::editor {

class FrameStats {
public:
    static constexpr std::size_t kWarmupFrames = 10;
    void add(const FrameTiming& timing);
    // JSON: {"frames": n, "width": w, "height": h, "frame_ms": {"mean":, "median":}, ...}.
    // Throws lumis::Error when the file cannot be written.
    void write(const std::string& path, int width, int height) const;

private:
    std::vector<FrameTiming> frames_;
};

} // namespace lumis::editor
