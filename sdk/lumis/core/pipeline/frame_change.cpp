#include <lumis/core/pipeline/frame_change.hpp>

#include <lumis/core/image/color.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace lumis {
namespace {

const std::array<float, 256>& srgbTable()
{
    static const auto table = [] {
        std::array<float, 256> t{};
        for (int i = 0; i < 256; ++i)
            t[static_cast<std::size_t>(i)] = color::srgbToLinear(static_cast<float>(i) / 255.0f);
        return t;
    }();
    return table;
}

} // namespace

void FrameChangeMeter::measure(const cv::Mat& image)
{
    CV_Assert(image.type() == CV_8UC3 || image.type() == CV_32FC3);
    if (image.cols != width_ || image.rows != height_) {
        width_ = image.cols;
        height_ = image.rows;
        row_step_ = std::max(1, height_ / std::max(1, rows_));
        cell_width_ = std::max(1, width_ / std::max(1, columns_));
    }
    const int sampled_rows = (height_ + row_step_ - 1 - row_step_ / 2) / row_step_;
    const int cells_per_row = std::max(1, width_ / cell_width_);
    cells_.assign(static_cast<std::size_t>(std::max(0, sampled_rows) * cells_per_row), 0.0f);
    const auto& table = srgbTable();
    std::size_t c = 0;
    for (int y = row_step_ / 2; y < height_; y += row_step_) {
        for (int cell = 0; cell < cells_per_row; ++cell, ++c) {
            const int x0 = cell * cell_width_;
            const int x1 = cell + 1 == cells_per_row ? width_ : x0 + cell_width_;
            float sum = 0.0f;
            int n = 0;
            if (image.type() == CV_8UC3) {
                const unsigned char* p = image.ptr<unsigned char>(y) + 3 * x0;
                for (int x = x0; x < x1; ++x, p += 3)
                    sum += color::luminance(table[p[0]], table[p[1]], table[p[2]]);
                n = x1 - x0;
            } else {
                const float* p = image.ptr<float>(y) + 3 * x0;
                for (int x = x0; x < x1; ++x, p += 3) {
                    const float v = color::luminance(p[0], p[1], p[2]);
                    if (std::isfinite(v)) {
                        sum += v;
                        ++n;
                    }
                }
            }
            cells_[c] = n > 0 ? sum / static_cast<float>(n) : std::numeric_limits<float>::quiet_NaN();
        }
    }
}

FrameChange FrameChangeMeter::compare(const std::vector<float>& reference) const
{
    constexpr double inf = std::numeric_limits<double>::infinity();
    if (reference.size() != cells_.size() || cells_.empty())
        return {inf, inf};
    // Mean: per sampled row, |Σ ΔY| (noise cancels along the row, a global change does not).
    const std::size_t per_row = static_cast<std::size_t>(std::max(1, width_ / cell_width_));
    double difference = 0.0, level = 0.0;
    std::size_t valid = 0;
    for (std::size_t row = 0; row < cells_.size(); row += per_row) {
        double row_difference = 0.0;
        for (std::size_t k = row; k < row + per_row && k < cells_.size(); ++k) {
            const double a = cells_[k], b = reference[k];
            if (std::isnan(a) || std::isnan(b))
                continue; // no finite pixel in the cell in one of the frames
            row_difference += a - b;
            level += 0.5 * (a + b);
            ++valid;
        }
        difference += std::abs(row_difference);
    }
    if (level <= 0.0)
        return difference > 0.0 ? FrameChange{2.0, inf} : FrameChange{0.0, 0.0};
    // Peak: per cell. Dark cells are judged against a floor, so their noise is not a change.
    const double floor = 0.05 * level / static_cast<double>(valid);
    double peak = 0.0;
    for (std::size_t k = 0; k < cells_.size(); ++k) {
        const double a = cells_[k], b = reference[k];
        if (!std::isnan(a) && !std::isnan(b))
            peak = std::max(peak, std::abs(a - b) / (0.5 * (a + b) + floor));
    }
    return {difference / level, peak};
}

double FrameChangeMeter::coveredRadiusDeg() const
{
    return height_ > 0 ? 0.5 * 180.0 * row_step_ / height_ : 0.0;
}

} // namespace lumis
