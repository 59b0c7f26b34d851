#include <lumis/core/lights/detail/background_statistics.hpp>

#include <bit>
#include <cstdint>

namespace lumis {
namespace {

// A positive float's bits are monotonic in its value: the top 13 bits below the sign (8 exponent
// + 5 mantissa bits) make 8192 logarithmic bins, 1/32 octave (~2 %) wide.
constexpr int kShift = 18;
constexpr std::size_t kBins = std::size_t{1} << (31 - kShift);

std::size_t binOf(float y) { return std::bit_cast<std::uint32_t>(y) >> kShift; }

double binCentre(std::size_t bin)
{
    if (bin == 0)
        return 0.0;
    const auto bits = static_cast<std::uint32_t>((bin << kShift) | (std::uint32_t{1} << (kShift - 1)));
    return static_cast<double>(std::bit_cast<float>(bits));
}

} // namespace

LuminanceStatistics luminanceStatistics(const cv::Mat& luminance, const EquirectGrid& grid,
                                        std::vector<double>& histogram)
{
    histogram.assign(kBins, 0.0);
    LuminanceStatistics s;
    double total_weight = 0.0;
    for (int j = 0; j < luminance.rows; ++j) {
        const float* row = luminance.ptr<float>(j);
        const double w = grid.solidAngle(j);
        double row_sum = 0.0;
        for (int i = 0; i < luminance.cols; ++i) {
            const float y = row[i] > 0.0f ? row[i] : 0.0f; // finite by construction
            histogram[binOf(y)] += w;
            row_sum += y;
        }
        s.total_irradiance += row_sum * w;
        total_weight += w * luminance.cols;
    }
    if (total_weight <= 0.0)
        return s;
    s.mean = s.total_irradiance / total_weight;

    const double targets[3] = {0.25 * total_weight, 0.5 * total_weight, 0.75 * total_weight};
    double* outputs[3] = {&s.q25, &s.median, &s.q75};
    double cumulative = 0.0;
    int next = 0;
    for (std::size_t b = 0; b < kBins && next < 3; ++b) {
        cumulative += histogram[b];
        while (next < 3 && cumulative >= targets[next])
            *outputs[next++] = binCentre(b);
    }
    return s;
}

} // namespace lumis
