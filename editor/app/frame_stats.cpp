#include "frame_stats.hpp"

#include <lumis/core/error.hpp>

#include <algorithm>
#include <fstream>
#include <functional>

namespace lumis::editor {

void FrameStats::add(const FrameTiming& timing) { frames_.push_back(timing); }

void FrameStats::write(const std::string& path, int width, int height) const
{
    std::vector<FrameTiming> used(frames_.begin() + static_cast<std::ptrdiff_t>(std::min(kWarmupFrames, frames_.size())),
                                  frames_.end());
    std::ofstream out(path);
    if (!out)
        throw Error("--timing-out: cannot write " + path);
    out << "{\"frames\": " << used.size() << ", \"width\": " << width << ", \"height\": " << height;
    const std::pair<const char*, std::function<double(const FrameTiming&)>> parts[] = {
        {"frame_ms", [](const FrameTiming& t) { return t.frame_ms; }},
        {"ui_ms", [](const FrameTiming& t) { return t.ui_ms; }},
        {"imgui_draw_ms", [](const FrameTiming& t) { return t.imgui_draw_ms; }},
        {"viewport_ms", [](const FrameTiming& t) { return t.viewport_ms; }},
        {"preview_ms", [](const FrameTiming& t) { return t.preview_ms; }},
        {"behaviours_ms", [](const FrameTiming& t) { return t.behaviours_ms; }},
    };
    for (const auto& [name, get] : parts) {
        std::vector<double> values;
        for (const FrameTiming& t : used)
            values.push_back(get(t));
        double mean = 0;
        for (double v : values)
            mean += v;
        mean = values.empty() ? 0.0 : mean / static_cast<double>(values.size());
        std::sort(values.begin(), values.end());
        const double median = values.empty() ? 0.0 : values[values.size() / 2];
        const auto renders = std::count_if(values.begin(), values.end(), [](double v) { return v > 0.0; });
        out << ", \"" << name << "\": {\"mean\": " << mean << ", \"median\": " << median << ", \"nonzero\": " << renders << "}";
    }
    out << "}\n";
    if (!out)
        throw Error("--timing-out: cannot write " + path);
}

} // namespace lumis::editor
