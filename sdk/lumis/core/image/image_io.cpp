#include <lumis/core/image/image_io.hpp>

#include <lumis/core/error.hpp>
#include <lumis/core/image/color.hpp>
#include <lumis/core/image/image_header.hpp>
#include <lumis/core/io/file_io.hpp>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <array>
#include <cstdlib>
#include <filesystem>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace lumis {
namespace {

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

// Source channel order → R, G, B: gray repeats channel 0; BGR and BGRA are swapped.
std::array<int, 3> rgbSourceChannels(int channels)
{
    if (channels == 1)
        return {0, 0, 0};
    return {2, 1, 0};
}

// One pass from the decoded image (any channel count OpenCV gives, 8/16-bit through the sRGB
// table, float as stored) to CV_32FC3 R, G, B: the only float copy the loader makes.
template <typename T>
void convertToLinearRgb(const cv::Mat& src, cv::Mat& out, const std::vector<float>* lut)
{
    const int channels = src.channels();
    const std::array<int, 3> from = rgbSourceChannels(channels);
    for (int y = 0; y < src.rows; ++y) {
        const T* s = src.ptr<T>(y);
        float* d = out.ptr<float>(y);
        for (int x = 0; x < src.cols; ++x, s += channels, d += 3) {
            for (int c = 0; c < 3; ++c) {
                const T v = s[from[static_cast<std::size_t>(c)]];
                if constexpr (std::is_integral_v<T>)
                    d[c] = (*lut)[v];
                else
                    d[c] = static_cast<float>(v);
            }
        }
    }
}

// OpenCV reads its own pixel limit once, at the first decode: a second guard behind the header
// check (a user's own, smaller setting wins).
void limitOpenCvPixels()
{
    static const bool done = [] {
        ::setenv("CV_IO_MAX_IMAGE_PIXELS", std::to_string(kMaxImagePixels).c_str(), 0);
        return true;
    }();
    (void)done;
}

} // namespace

LinearImage readLinearImage(const std::string& path)
{
    // Refuses folders, devices and FIFOs, and files larger than any image lumis accepts.
    std::string bytes = readFileBytes(path, kMaxImageFileBytes, "image");
    if (bytes.empty())
        throw Error("cannot read image '" + path + "': the file is empty");
    // The declared size is checked before anything is decoded (a 73-byte header can declare 4 Gpx).
    const ImageDimensions declared = readImageDimensions(bytes, path);
    checkImageDimensions(declared, path);
    enableOpenExr();
    limitOpenCvPixels();

    // Decoded from the path, not from `bytes`: OpenCV's EXR decoder cannot read memory and would
    // copy the buffer to a temporary file first. The file was just checked; OpenCV's own pixel
    // limit guards a file swapped in between.
    std::string().swap(bytes);
    cv::Mat raw;
    try {
        raw = cv::imread(path, cv::IMREAD_UNCHANGED);
    } catch (const cv::Exception& e) {
        throw Error("cannot decode image '" + path + "': " + e.what());
    }
    if (raw.empty())
        throw Error("cannot decode image '" + path +
                    "': not a supported image format (EXR, HDR, PNG, JPEG, ...) or the file is corrupt");
    if (static_cast<std::uint64_t>(raw.cols) != declared.width || static_cast<std::uint64_t>(raw.rows) != declared.height)
        throw Error("cannot decode image '" + path + "': its header declares " + std::to_string(declared.width) + "x" +
                    std::to_string(declared.height) + " but it decodes to " + std::to_string(raw.cols) + "x" +
                    std::to_string(raw.rows));
    const int channels = raw.channels();
    if (channels != 1 && channels != 3 && channels != 4)
        throw Error("cannot use image '" + path + "': " + std::to_string(channels) +
                    " channels (expected 1, 3 or 4)");

    bool hdr = false;
    cv::Mat rgb;
    switch (raw.depth()) {
    case CV_8U:
        rgb.create(raw.size(), CV_32FC3);
        convertToLinearRgb<std::uint8_t>(raw, rgb, &srgbDecodeTable(256));
        break;
    case CV_16U:
        rgb.create(raw.size(), CV_32FC3);
        convertToLinearRgb<std::uint16_t>(raw, rgb, &srgbDecodeTable(65536));
        break;
    case CV_32F:
        hdr = true;
        if (channels == 3) { // in place: no second float copy
            for (int y = 0; y < raw.rows; ++y) {
                auto* p = raw.ptr<cv::Vec3f>(y);
                for (int x = 0; x < raw.cols; ++x)
                    std::swap(p[x][0], p[x][2]);
            }
            rgb = std::move(raw);
        } else {
            rgb.create(raw.size(), CV_32FC3);
            convertToLinearRgb<float>(raw, rgb, nullptr);
        }
        break;
    case CV_16F:
    case CV_64F: {
        hdr = true;
        cv::Mat as_float;
        raw.convertTo(as_float, CV_32F);
        raw.release();
        rgb.create(as_float.size(), CV_32FC3);
        convertToLinearRgb<float>(as_float, rgb, nullptr);
        break;
    }
    default:
        throw Error("cannot use image '" + path + "': unsupported pixel type " +
                    cv::typeToString(raw.type()) + " (expected 8/16-bit or float)");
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
