#pragma once
// A cheap measure of how much a 360° frame changed since a consumer last used one. The frame is
// read as captured (8-bit sRGB or float: deciding to skip costs no decode or resample) on every
// k-th row, cut into cells of a few dozen pixels whose mean luminance is compared with the
// consumer's reference. Two numbers come out: the mean change (exposure, the whole room getting
// brighter: summed along each row, where noise cancels) and the largest change of one cell (a
// lamp switched on or off, or moving), so neither a global drift nor one small light goes
// unnoticed, while sensor noise stays below both thresholds.
#include <opencv2/core/mat.hpp>

#include <vector>

namespace lumis {

struct FrameChange {
    double mean = 0.0; // Σ_rows |Σ_row ΔY| ÷ Σ level over the cells: 0 (same) … 2 (from or to black)
    double peak = 0.0; // max over cells of |ΔY| ÷ (cell level + 5 % of the mean level)
    bool exceeds(double mean_threshold, double peak_threshold) const
    {
        return mean >= mean_threshold || peak >= peak_threshold;
    }
};

class FrameChangeMeter {
public:
    // About `rows` sampled rows of `columns` cells each (fewer on small frames).
    explicit FrameChangeMeter(int rows = 128, int columns = 128) : rows_(rows), columns_(columns) {}

    // Measures `image` (CV_8UC3 or CV_32FC3, RGB). NaN/Inf pixels are left out of their cell; a
    // cell without a finite pixel is left out of the comparison.
    void measure(const cv::Mat& image);
    // The last measurement, to keep as a consumer's reference.
    const std::vector<float>& cells() const { return cells_; }
    // Change between the last measurement and `reference`: +inf in both fields when the
    // reference is empty or of another frame size; 0 for two black frames.
    FrameChange compare(const std::vector<float>& reference) const;
    // Lights whose angular radius is at least this (degrees) always touch a sampled row.
    double coveredRadiusDeg() const;

private:
    int rows_, columns_;
    int width_ = 0, height_ = 0, row_step_ = 1, cell_width_ = 1;
    std::vector<float> cells_;
};

} // namespace lumis
