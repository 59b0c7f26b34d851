// Demosaicing: 8-bit input is decoded through a 256-entry sRGB table on the way in; the bilinear
// mode averages each pair of rows once for the two angles that need it. Rows run in parallel
// (cv::parallel_for_).
#include <lumis/core/polarization/mosaic.hpp>

#include <lumis/core/error.hpp>
#include <lumis/core/image/color.hpp>

#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>

#include <algorithm>
#include <type_traits>
#include <vector>

namespace lumis {
namespace {

std::string size(const cv::Mat& m) { return std::to_string(m.cols) + "x" + std::to_string(m.rows); }

const std::array<float, 256>& srgbTable()
{
    static const std::array<float, 256> table = [] {
        std::array<float, 256> t{};
        for (int i = 0; i < 256; ++i)
            t[static_cast<std::size_t>(i)] = color::srgbToLinear(static_cast<float>(i) / 255.0f);
        return t;
    }();
    return table;
}

inline float load(const float* p, const float*) { return *p; }
inline float load(const uchar* p, const float* lut) { return lut[*p]; }

template <typename T, int C>
void halfResolution(const cv::Mat& mosaic, MosaicImages& out)
{
    const float* lut = srgbTable().data();
    const int width = mosaic.cols / 2;
    cv::parallel_for_(cv::Range(0, mosaic.rows / 2), [&](const cv::Range& range) {
        for (int j = range.start; j < range.end; ++j)
            for (int a = 0; a < 4; ++a) {
                const MosaicOffset o = mosaicOffset(a);
                const T* src = mosaic.ptr<T>(2 * j + o.y) + C * o.x;
                float* dst = out[static_cast<std::size_t>(a)].ptr<float>(j);
                for (int i = 0; i < width; ++i)
                    for (int c = 0; c < C; ++c)
                        dst[C * i + c] = load(src + 2 * C * i + c, lut);
            }
    }, std::max(1.0, mosaic.rows / 32.0));
}

// Mosaic rows as linear floats: the mosaic's own for float input, for 8-bit the rows [first, last]
// decoded through the sRGB table (a buffer reused from one block of rows to the next).
template <typename T, int C>
class LinearRows {
public:
    explicit LinearRows(const cv::Mat& mosaic) : mosaic_(mosaic) {}
    void load(int first, int last)
    {
        if constexpr (!std::is_same_v<T, float>) {
            const int n = C * mosaic_.cols;
            const float* lut = srgbTable().data();
            first_ = first;
            decoded_.resize(static_cast<std::size_t>(last - first + 1) * n);
            for (int y = first; y <= last; ++y) {
                const T* src = mosaic_.ptr<T>(y);
                float* dst = decoded_.data() + static_cast<std::size_t>(y - first) * n;
                for (int i = 0; i < n; ++i)
                    dst[i] = lut[src[i]];
            }
        }
    }
    const float* row(int y) const
    {
        if constexpr (std::is_same_v<T, float>)
            return mosaic_.ptr<float>(y);
        else
            return decoded_.data() + static_cast<std::size_t>(y - first_) * C * mosaic_.cols;
    }

private:
    const cv::Mat& mosaic_;
    int first_ = 0;
    std::vector<float> decoded_;
};

// One angle's output row from `v`, the row already interpolated vertically: its own samples
// copied, the pixels between them the mean of their two neighbours (across the seam, or mirrored).
template <int C>
void interpolateColumns(const float* __restrict v, int w, int ox, bool wrap_columns, float* __restrict out)
{
    // Every pixel the mean of its neighbours (contiguous, vectorised), then the samples copied over.
    for (int i = C; i < C * (w - 1); ++i)
        out[i] = 0.5f * (v[i - C] + v[i + C]);
    const int left = wrap_columns ? w - 1 : 1, right = wrap_columns ? 0 : w - 2;
    for (int c = 0; c < C; ++c) {
        out[c] = 0.5f * (v[C * left + c] + v[C + c]);
        out[C * (w - 1) + c] = 0.5f * (v[C * (w - 2) + c] + v[C * right + c]);
    }
    for (int x = ox; x < w; x += 2)
        for (int c = 0; c < C; ++c)
            out[C * x + c] = v[C * x + c];
}

// Row y of the two angles whose samples lie in row y is their horizontal interpolation of that
// row; the other two interpolate the mean of rows y − 1 and y + 1 (mirrored at the top and bottom).
template <typename T, int C>
void bilinear(const cv::Mat& mosaic, bool wrap_columns, MosaicImages& out)
{
    const int w = mosaic.cols, h = mosaic.rows;
    constexpr int kBlock = 16; // rows decoded at a time
    cv::parallel_for_(cv::Range(0, h), [&](const cv::Range& range) {
        LinearRows<T, C> rows(mosaic);
        std::vector<float> mean(static_cast<std::size_t>(C) * w);
        for (int block = range.start; block < range.end; block += kBlock) {
            const int end = std::min(range.end, block + kBlock);
            rows.load(std::max(0, block - 1), std::min(h - 1, end));
            for (int y = block; y < end; ++y) {
                const float* here = rows.row(y);
                const float* above = rows.row(y > 0 ? y - 1 : y + 1);
                const float* below = rows.row(y + 1 < h ? y + 1 : y - 1);
                for (int i = 0; i < C * w; ++i)
                    mean[static_cast<std::size_t>(i)] = 0.5f * (above[i] + below[i]);
                for (int a = 0; a < 4; ++a) {
                    const MosaicOffset o = mosaicOffset(a);
                    interpolateColumns<C>(o.y == (y & 1) ? here : mean.data(), w, o.x, wrap_columns,
                                          out[static_cast<std::size_t>(a)].ptr<float>(y));
                }
            }
        }
    }, std::max(1.0, h / 16.0));
}

template <typename T, int C>
void demosaicTyped(const cv::Mat& mosaic, DemosaicMode mode, bool wrap_columns, MosaicImages& out)
{
    if (mode == DemosaicMode::HalfResolution)
        halfResolution<T, C>(mosaic, out);
    else
        bilinear<T, C>(mosaic, wrap_columns, out);
}

} // namespace

double mosaicAngleDeg(int x, int y)
{
    const int ox = x & 1, oy = y & 1; // two's complement: also right for negative coordinates
    return oy == 0 ? (ox == 0 ? 90.0 : 45.0) : (ox == 0 ? 135.0 : 0.0);
}

MosaicOffset mosaicOffset(int angle_index)
{
    switch (angle_index) {
    case 0: return {1, 1}; // 0°
    case 1: return {1, 0}; // 45°
    case 2: return {0, 0}; // 90°
    case 3: return {0, 1}; // 135°
    default: throw Error("polarization mosaic: angle index " + std::to_string(angle_index) + " is not 0..3");
    }
}

void demosaicPolarization(const cv::Mat& mosaic, DemosaicMode mode, MosaicImages& out, bool wrap_columns)
{
    if (mosaic.empty())
        throw Error("polarization mosaic is empty (0 pixels)");
    if (mosaic.cols % 2 != 0 || mosaic.rows % 2 != 0)
        throw Error("polarization mosaic is " + size(mosaic) +
                    ": width and height must be even (whole 2x2 super-pixels of 90°, 45° / 135°, 0°)");
    const int type = mosaic.type();
    if (type != CV_32FC1 && type != CV_32FC3 && type != CV_8UC1 && type != CV_8UC3)
        throw Error("polarization mosaic has type " + cv::typeToString(type) +
                    ": expected CV_32FC1 or CV_32FC3 (linear) or CV_8UC1 or CV_8UC3 (sRGB)");
    const int channels = mosaic.channels();
    const bool half = mode == DemosaicMode::HalfResolution;
    for (cv::Mat& m : out)
        m.create(half ? mosaic.rows / 2 : mosaic.rows, half ? mosaic.cols / 2 : mosaic.cols, CV_32FC(channels));
    switch (type) {
    case CV_32FC1: demosaicTyped<float, 1>(mosaic, mode, wrap_columns, out); break;
    case CV_32FC3: demosaicTyped<float, 3>(mosaic, mode, wrap_columns, out); break;
    case CV_8UC1: demosaicTyped<uchar, 1>(mosaic, mode, wrap_columns, out); break;
    case CV_8UC3: demosaicTyped<uchar, 3>(mosaic, mode, wrap_columns, out); break;
    default: break; // checked above
    }
}

MosaicImages demosaicPolarization(const cv::Mat& mosaic, DemosaicMode mode, bool wrap_columns)
{
    MosaicImages out;
    demosaicPolarization(mosaic, mode, out, wrap_columns);
    return out;
}

cv::Mat makeMosaic(const MosaicImages& images)
{
    const auto name = [](std::size_t a) {
        return "mosaic input " + std::to_string(a) + " (" + std::to_string(static_cast<int>(kMosaicAnglesDeg[a])) + "°)";
    };
    const cv::Mat& ref = images[0];
    for (std::size_t a = 0; a < 4; ++a) {
        const cv::Mat& m = images[a];
        if (m.empty())
            throw Error(name(a) + " is empty (0 pixels)");
        if (m.type() != CV_32FC1 && m.type() != CV_32FC3)
            throw Error(name(a) + " has type " + cv::typeToString(m.type()) + ": expected CV_32FC1 or CV_32FC3");
        if (m.size() != ref.size() || m.type() != ref.type())
            throw Error(name(a) + " is " + size(m) + " " + cv::typeToString(m.type()) + " but " + name(0) + " is " +
                        size(ref) + " " + cv::typeToString(ref.type()) + ": all four must match");
    }
    if (ref.cols % 2 != 0 || ref.rows % 2 != 0)
        throw Error("mosaic inputs are " + size(ref) + ": width and height must be even (whole 2x2 super-pixels)");
    const int c = ref.channels();
    cv::Mat mosaic(ref.size(), ref.type());
    for (int y = 0; y < ref.rows; ++y) {
        float* dst = mosaic.ptr<float>(y);
        for (std::size_t a = 0; a < 4; ++a) {
            const MosaicOffset o = mosaicOffset(static_cast<int>(a));
            if ((y & 1) != o.y)
                continue;
            const float* src = images[a].ptr<float>(y);
            for (int x = o.x; x < ref.cols; x += 2)
                for (int k = 0; k < c; ++k)
                    dst[c * x + k] = src[c * x + k];
        }
    }
    return mosaic;
}

std::vector<PolarizedCapture> demosaicToCaptures(const cv::Mat& mosaic, DemosaicMode mode, const std::string& source,
                                                 float clip_level)
{
    const MosaicImages images = demosaicPolarization(mosaic, mode);
    const float clip = mosaic.depth() == CV_8U ? 1.0f : clip_level;
    std::vector<PolarizedCapture> captures;
    for (std::size_t a = 0; a < 4; ++a) {
        cv::Mat rgb = images[a];
        if (rgb.channels() == 1)
            cv::merge(std::vector<cv::Mat>{images[a], images[a], images[a]}, rgb);
        PolarizedCapture capture;
        capture.analyser_deg = kMosaicAnglesDeg[a];
        const std::string angle = std::to_string(static_cast<int>(kMosaicAnglesDeg[a]));
        capture.image = makePanorama(rgb, source + " (analyser " + angle + "°)", clip);
        captures.push_back(std::move(capture));
    }
    return captures;
}

} // namespace lumis
