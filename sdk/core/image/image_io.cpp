#include "core/image/image_io.hpp"

#include "core/error.hpp"
#include "core/image/color.hpp"
#include "core/io/file_io.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <array>
#include <cstdlib>
#include <filesystem>
#include <vector>

namespace lumis {
namespace {

std::string lowerExtension(const std::string& path)
{
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return ext;
}

bool isFloatFormat(const std::string& ext) { return ext == ".exr" || ext == ".hdr" || ext == ".pic"; }

// OpenCV reads this switch once, at the first EXR access; set it before that (Debian's
// build has EXR on anyway, other builds do not).
void enableOpenExr()
{
    static const bool done = [] {
        ::setenv("OPENCV_IO_ENABLE_OPENEXR", "1", 0);
        return true;
    }();
    (void)done;
}

const std::vector<float>& srgbDecodeTable(int levels)
{
    static const auto make = [](int n) {
        std::vector<float> t(static_cast<std::size_t>(n));
        for (int i = 0; i < n; ++i)
            t[static_cast<std::size_t>(i)] = color::srgbToLinear(static_cast<float>(i) / static_cast<float>(n - 1));
        return t;
    };
    static const std::vector<float> t8 = make(256);
    static const std::vector<float> t16 = make(65536);
    return levels == 256 ? t8 : t16;
}

template <typename T>
cv::Mat decodeSrgb(const cv::Mat& src, int levels)
{
    const std::vector<float>& lut = srgbDecodeTable(levels);
    cv::Mat out(src.size(), CV_MAKETYPE(CV_32F, src.channels()));
    const int n = src.cols * src.channels();
    for (int y = 0; y < src.rows; ++y) {
        const T* s = src.ptr<T>(y);
        float* d = out.ptr<float>(y);
        for (int i = 0; i < n; ++i)
            d[i] = lut[s[i]];
    }
    return out;
}

} // namespace

LinearImage readLinearImage(const std::string& path)
{
    std::error_code ec;
    if (!std::filesystem::exists(path, ec))
        throw Error("cannot read image '" + path + "': no such file");
    if (std::filesystem::is_directory(path, ec))
        throw Error("cannot read image '" + path + "': it is a directory");
    if (std::filesystem::file_size(path, ec) == 0)
        throw Error("cannot read image '" + path + "': the file is empty");
    enableOpenExr();

    cv::Mat raw;
    try {
        raw = cv::imread(path, cv::IMREAD_UNCHANGED);
    } catch (const cv::Exception& e) {
        throw Error("cannot decode image '" + path + "': " + e.what());
    }
    if (raw.empty())
        throw Error("cannot decode image '" + path +
                    "': not a supported image format (EXR, HDR, PNG, JPEG, ...) or the file is corrupt");

    cv::Mat linear;
    bool hdr = false;
    switch (raw.depth()) {
    case CV_8U: linear = decodeSrgb<std::uint8_t>(raw, 256); break;
    case CV_16U: linear = decodeSrgb<std::uint16_t>(raw, 65536); break;
    case CV_16F:
    case CV_32F:
    case CV_64F:
        raw.convertTo(linear, CV_32F);
        hdr = true;
        break;
    default:
        throw Error("cannot use image '" + path + "': unsupported pixel type " +
                    cv::typeToString(raw.type()) + " (expected 8/16-bit or float)");
    }

    cv::Mat rgb;
    switch (linear.channels()) {
    case 1: cv::cvtColor(linear, rgb, cv::COLOR_GRAY2RGB); break;
    case 3: cv::cvtColor(linear, rgb, cv::COLOR_BGR2RGB); break;
    case 4: cv::cvtColor(linear, rgb, cv::COLOR_BGRA2RGB); break;
    default:
        throw Error("cannot use image '" + path + "': " + std::to_string(linear.channels()) +
                    " channels (expected 1, 3 or 4)");
    }
    return {rgb, hdr};
}

Panorama loadPanorama(const std::string& path)
{
    LinearImage img = readLinearImage(path);
    const float clip = img.high_dynamic_range ? std::numeric_limits<float>::infinity() : 1.0f;
    return makePanorama(std::move(img.rgb), path, clip);
}

std::string encodeLinearImage(const std::string& path, const cv::Mat& rgb, bool png16)
{
    if (rgb.empty() || rgb.type() != CV_32FC3)
        throw Error("cannot write image '" + path + "': expected a non-empty CV_32FC3 image");
    enableOpenExr();
    const std::string ext = lowerExtension(path);
    if (!isFloatFormat(ext) && ext != ".png" && ext != ".jpg" && ext != ".jpeg")
        throw Error("cannot write image '" + path + "': unknown image extension '" + ext + "' (use .png, .jpg, .exr or .hdr)");
    cv::Mat bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);

    cv::Mat out;
    if (isFloatFormat(ext)) {
        out = bgr;
    } else {
        const bool wide = png16 && ext == ".png";
        const float scale = wide ? 65535.0f : 255.0f;
        out.create(bgr.size(), wide ? CV_16UC3 : CV_8UC3);
        const int n = bgr.cols * 3;
        for (int y = 0; y < bgr.rows; ++y) {
            const float* s = bgr.ptr<float>(y);
            for (int i = 0; i < n; ++i) {
                float c = s[i];
                c = (c == c) ? std::clamp(c, 0.0f, 1.0f) : 0.0f; // NaN -> 0, never garbage
                const float v = color::linearToSrgb(c) * scale + 0.5f;
                if (wide)
                    out.ptr<std::uint16_t>(y)[i] = static_cast<std::uint16_t>(v);
                else
                    out.ptr<std::uint8_t>(y)[i] = static_cast<std::uint8_t>(v);
            }
        }
    }
    // In memory, so the file itself is replaced atomically. OpenCV 4.6 has no in-memory EXR/HDR
    // encoder: imencode goes through a temporary file of its own (OPENCV_TEMP_PATH or /tmp).
    std::vector<uchar> bytes;
    bool ok = false;
    try {
        ok = cv::imencode(ext, out, bytes);
    } catch (const cv::Exception& e) {
        throw Error("cannot write image '" + path + "': encoding failed: " + e.what());
    }
    if (!ok || bytes.empty())
        throw Error("cannot write image '" + path + "': encoding as " + ext + " failed");
    return {reinterpret_cast<const char*>(bytes.data()), bytes.size()};
}

void writeLinearImage(const std::string& path, const cv::Mat& rgb, bool png16)
{
    writeFileAtomically(path, encodeLinearImage(path, rgb, png16));
}

} // namespace lumis
