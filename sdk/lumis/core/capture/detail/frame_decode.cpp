// How frames become pixels. YUYV goes through cv::cvtColor, whose YUV 4:2:2 path is the BT.601
// limited-range matrix: within one level of the closed form for Y ≥ 16 (test_frame_decode checks
// it); footroom luma (Y < 16) is clipped to black before the chroma is added, where the closed
// form would be up to 19 levels darker in strongly coloured pixels. MJPEG goes through
// cv::imdecode after the header is checked and, when the camera left the Huffman tables out (the
// Motion-JPEG habit), the standard tables of JPEG Annex K.3 are put back: Debian's libjpeg-turbo
// would fall back to them by itself, IJG libjpeg and others fail without them. sRGB ↔ linear
// goes through tables built once from lumis::color.
#include <lumis/core/capture/detail/frame_decode.hpp>

#include <lumis/core/error.hpp>
#include <lumis/core/image/color.hpp>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace lumis {
namespace {

std::string sizeText(int width, int height) { return std::to_string(width) + "x" + std::to_string(height); }

std::string frameName(const Frame& frame)
{
    return std::string(toString(frame.format)) + " frame #" + std::to_string(frame.sequence) + " (" +
           sizeText(frame.width, frame.height) + ")";
}

// The payload must be `width` × `height` of `type`; anything else is a source bug or a short read.
void requireLayout(const Frame& frame, int type)
{
    if (frame.width <= 0 || frame.height <= 0)
        throw Error("cannot decode " + frameName(frame) + ": the frame has no size");
    if (frame.data.type() != type || frame.data.cols != frame.width || frame.data.rows != frame.height)
        throw Error("cannot decode " + frameName(frame) + ": its data is " +
                    sizeText(frame.data.cols, frame.data.rows) + " " + cv::typeToString(frame.data.type()) +
                    ", expected " + sizeText(frame.width, frame.height) + " " + cv::typeToString(type));
}

// ---- MJPEG ---------------------------------------------------------------------------------

// One DHT segment holding the four standard tables (JPEG Annex K.3; the tables libjpeg encodes
// with by default): DC and AC, luminance (id 0) and chrominance (id 1).
const std::vector<std::uint8_t>& standardHuffmanSegment()
{
    static const std::vector<std::uint8_t> segment = [] {
        struct Table {
            std::uint8_t class_and_id;
            std::array<std::uint8_t, 16> counts; // codes of length 1..16
            std::vector<std::uint8_t> symbols;
        };
        const std::vector<std::uint8_t> dc_symbols{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11};
        const std::array<Table, 4> tables{{
            {0x00, {0, 1, 5, 1, 1, 1, 1, 1, 1, 0, 0, 0, 0, 0, 0, 0}, dc_symbols},
            {0x10, {0, 2, 1, 3, 3, 2, 4, 3, 5, 5, 4, 4, 0, 0, 1, 0x7d},
             {0x01, 0x02, 0x03, 0x00, 0x04, 0x11, 0x05, 0x12, 0x21, 0x31, 0x41, 0x06, 0x13, 0x51, 0x61,
              0x07, 0x22, 0x71, 0x14, 0x32, 0x81, 0x91, 0xa1, 0x08, 0x23, 0x42, 0xb1, 0xc1, 0x15, 0x52,
              0xd1, 0xf0, 0x24, 0x33, 0x62, 0x72, 0x82, 0x09, 0x0a, 0x16, 0x17, 0x18, 0x19, 0x1a, 0x25,
              0x26, 0x27, 0x28, 0x29, 0x2a, 0x34, 0x35, 0x36, 0x37, 0x38, 0x39, 0x3a, 0x43, 0x44, 0x45,
              0x46, 0x47, 0x48, 0x49, 0x4a, 0x53, 0x54, 0x55, 0x56, 0x57, 0x58, 0x59, 0x5a, 0x63, 0x64,
              0x65, 0x66, 0x67, 0x68, 0x69, 0x6a, 0x73, 0x74, 0x75, 0x76, 0x77, 0x78, 0x79, 0x7a, 0x83,
              0x84, 0x85, 0x86, 0x87, 0x88, 0x89, 0x8a, 0x92, 0x93, 0x94, 0x95, 0x96, 0x97, 0x98, 0x99,
              0x9a, 0xa2, 0xa3, 0xa4, 0xa5, 0xa6, 0xa7, 0xa8, 0xa9, 0xaa, 0xb2, 0xb3, 0xb4, 0xb5, 0xb6,
              0xb7, 0xb8, 0xb9, 0xba, 0xc2, 0xc3, 0xc4, 0xc5, 0xc6, 0xc7, 0xc8, 0xc9, 0xca, 0xd2, 0xd3,
              0xd4, 0xd5, 0xd6, 0xd7, 0xd8, 0xd9, 0xda, 0xe1, 0xe2, 0xe3, 0xe4, 0xe5, 0xe6, 0xe7, 0xe8,
              0xe9, 0xea, 0xf1, 0xf2, 0xf3, 0xf4, 0xf5, 0xf6, 0xf7, 0xf8, 0xf9, 0xfa}},
            {0x01, {0, 3, 1, 1, 1, 1, 1, 1, 1, 1, 1, 0, 0, 0, 0, 0}, dc_symbols},
            {0x11, {0, 2, 1, 2, 4, 4, 3, 4, 7, 5, 4, 4, 0, 1, 2, 0x77},
             {0x00, 0x01, 0x02, 0x03, 0x11, 0x04, 0x05, 0x21, 0x31, 0x06, 0x12, 0x41, 0x51, 0x07, 0x61,
              0x71, 0x13, 0x22, 0x32, 0x81, 0x08, 0x14, 0x42, 0x91, 0xa1, 0xb1, 0xc1, 0x09, 0x23, 0x33,
              0x52, 0xf0, 0x15, 0x62, 0x72, 0xd1, 0x0a, 0x16, 0x24, 0x34, 0xe1, 0x25, 0xf1, 0x17, 0x18,
              0x19, 0x1a, 0x26, 0x27, 0x28, 0x29, 0x2a, 0x35, 0x36, 0x37, 0x38, 0x39, 0x3a, 0x43, 0x44,
              0x45, 0x46, 0x47, 0x48, 0x49, 0x4a, 0x53, 0x54, 0x55, 0x56, 0x57, 0x58, 0x59, 0x5a, 0x63,
              0x64, 0x65, 0x66, 0x67, 0x68, 0x69, 0x6a, 0x73, 0x74, 0x75, 0x76, 0x77, 0x78, 0x79, 0x7a,
              0x82, 0x83, 0x84, 0x85, 0x86, 0x87, 0x88, 0x89, 0x8a, 0x92, 0x93, 0x94, 0x95, 0x96, 0x97,
              0x98, 0x99, 0x9a, 0xa2, 0xa3, 0xa4, 0xa5, 0xa6, 0xa7, 0xa8, 0xa9, 0xaa, 0xb2, 0xb3, 0xb4,
              0xb5, 0xb6, 0xb7, 0xb8, 0xb9, 0xba, 0xc2, 0xc3, 0xc4, 0xc5, 0xc6, 0xc7, 0xc8, 0xc9, 0xca,
              0xd2, 0xd3, 0xd4, 0xd5, 0xd6, 0xd7, 0xd8, 0xd9, 0xda, 0xe2, 0xe3, 0xe4, 0xe5, 0xe6, 0xe7,
              0xe8, 0xe9, 0xea, 0xf2, 0xf3, 0xf4, 0xf5, 0xf6, 0xf7, 0xf8, 0xf9, 0xfa}},
        }};
        std::vector<std::uint8_t> bytes{0xFF, 0xC4, 0, 0}; // length patched below
        for (const Table& t : tables) {
            bytes.push_back(t.class_and_id);
            bytes.insert(bytes.end(), t.counts.begin(), t.counts.end());
            bytes.insert(bytes.end(), t.symbols.begin(), t.symbols.end());
        }
        const std::size_t length = bytes.size() - 2; // the length field counts itself, not the marker
        bytes[2] = static_cast<std::uint8_t>(length >> 8);
        bytes[3] = static_cast<std::uint8_t>(length & 0xFF);
        return bytes;
    }();
    return segment;
}

struct JpegHeader {
    std::size_t start_of_scan = 0; // offset of the first SOS marker
    bool has_huffman_tables = false;
    int width = 0, height = 0; // from the start-of-frame segment (0: none before the scan)
};

// Walks the marker segments from SOI to the first SOS and checks that an EOI follows the scan.
// Throws with what is wrong: cameras deliver torn or truncated frames after a USB hiccup.
JpegHeader parseJpegHeader(const Frame& frame, const std::uint8_t* p, std::size_t n)
{
    const auto corrupt = [&](const std::string& what) {
        return Error("corrupt MJPEG " + frameName(frame) + ", " + std::to_string(n) + " bytes: " + what);
    };
    if (n < 4 || p[0] != 0xFF || p[1] != 0xD8)
        throw corrupt("it does not start with a JPEG start-of-image marker");
    JpegHeader header;
    std::size_t i = 2;
    for (;;) {
        if (i + 1 >= n)
            throw corrupt("truncated in the header (no start-of-scan marker)");
        if (p[i] != 0xFF)
            throw corrupt("garbage at byte " + std::to_string(i) + " of the header");
        const std::uint8_t marker = p[i + 1];
        if (marker == 0xFF) { // fill byte
            ++i;
            continue;
        }
        if (marker == 0xD9)
            throw corrupt("end-of-image marker before any image data");
        if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD8)) { // markers without a length
            i += 2;
            continue;
        }
        if (i + 4 > n)
            throw corrupt("truncated in the header");
        const std::size_t length = (std::size_t{p[i + 2]} << 8) | p[i + 3];
        if (length < 2 || i + 2 + length > n)
            throw corrupt("truncated in the header (a segment runs past the end)");
        if (marker == 0xDA) {
            header.start_of_scan = i;
            break;
        }
        if (marker == 0xC4)
            header.has_huffman_tables = true;
        // SOF0..SOF15 (not DHT, JPG, DAC): the size the decoder would allocate for.
        if (marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC) {
            if (length < 7)
                throw corrupt("truncated start-of-frame segment");
            header.height = (p[i + 5] << 8) | p[i + 6];
            header.width = (p[i + 7] << 8) | p[i + 8];
        }
        i += 2 + length;
    }
    // In entropy-coded data 0xFF is always followed by 0x00 or a restart marker, so an FF D9
    // after the scan header is the end of the image. Cameras may pad after it.
    bool has_end = false;
    for (std::size_t k = n - 1; k > header.start_of_scan + 1; --k) {
        if (p[k] == 0xD9 && p[k - 1] == 0xFF) {
            has_end = true;
            break;
        }
    }
    if (!has_end)
        throw corrupt("truncated (no end-of-image marker after the image data)");
    return header;
}

void decodeMjpeg(const Frame& frame, cv::Mat& rgb)
{
    if (frame.width <= 0 || frame.height <= 0)
        throw Error("cannot decode " + frameName(frame) + ": the frame has no size");
    if (frame.data.depth() != CV_8U || frame.data.channels() != 1 || !frame.data.isContinuous())
        throw Error("cannot decode " + frameName(frame) + ": its data is " + cv::typeToString(frame.data.type()) +
                    ", expected continuous CV_8UC1 bytes");
    const std::uint8_t* bytes = frame.data.ptr<std::uint8_t>();
    const std::size_t n = frame.data.total();
    const JpegHeader header = parseJpegHeader(frame, bytes, n);
    // Checked before decoding: a torn frame may declare 65535×65535 (12 GB decoded).
    if (header.width == 0 || header.height == 0)
        throw Error("corrupt MJPEG " + frameName(frame) + ", " + std::to_string(n) +
                    " bytes: no start-of-frame segment (or a zero size) before the image data");
    if (header.width != frame.width || header.height != frame.height)
        throw Error("cannot decode " + frameName(frame) + ": the JPEG is " + sizeText(header.width, header.height) +
                    ", not the negotiated " + sizeText(frame.width, frame.height));
    if (n > static_cast<std::size_t>(std::numeric_limits<int>::max()) - standardHuffmanSegment().size())
        throw Error("corrupt MJPEG " + frameName(frame) + ": " + std::to_string(n) + " bytes is too large for a frame");

    thread_local std::vector<std::uint8_t> patched; // reused: cameras that omit DHT omit it every frame
    if (!header.has_huffman_tables) {
        const std::vector<std::uint8_t>& dht = standardHuffmanSegment();
        patched.resize(n + dht.size());
        std::copy(bytes, bytes + header.start_of_scan, patched.begin());
        std::copy(dht.begin(), dht.end(), patched.begin() + static_cast<std::ptrdiff_t>(header.start_of_scan));
        std::copy(bytes + header.start_of_scan, bytes + n,
                  patched.begin() + static_cast<std::ptrdiff_t>(header.start_of_scan + dht.size()));
        bytes = patched.data();
    }
    const std::size_t size = header.has_huffman_tables ? n : patched.size();

    // A fresh Mat each time, on purpose: imdecode(buf, flags, &dst) leaves a reused `dst`
    // untouched when the JPEG header is bad, so a corrupt frame would pass as the previous one.
    // glibc hands the freed block back on the next frame, so this costs no page faults.
    cv::Mat bgr;
    try {
        const cv::Mat encoded(1, static_cast<int>(size), CV_8UC1, const_cast<std::uint8_t*>(bytes));
        bgr = cv::imdecode(encoded, cv::IMREAD_COLOR | cv::IMREAD_IGNORE_ORIENTATION);
    } catch (const cv::Exception& e) {
        throw Error("corrupt MJPEG " + frameName(frame) + ", " + std::to_string(n) + " bytes: " + e.what());
    }
    if (bgr.empty())
        throw Error("corrupt MJPEG " + frameName(frame) + ", " + std::to_string(n) +
                    " bytes: the JPEG decoder rejected it");
    if (bgr.cols != frame.width || bgr.rows != frame.height)
        throw Error("cannot decode " + frameName(frame) + ": the JPEG is " + sizeText(bgr.cols, bgr.rows) +
                    ", not the negotiated " + sizeText(frame.width, frame.height));
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
}

// ---- sRGB tables ---------------------------------------------------------------------------

// 1 × 256 CV_32F: 8-bit sRGB level → linear.
const cv::Mat& srgbToLinearTable()
{
    static const cv::Mat table = [] {
        cv::Mat t(1, 256, CV_32F);
        for (int i = 0; i < 256; ++i)
            t.at<float>(i) = color::srgbToLinear(static_cast<float>(i) / 255.0f);
        return t;
    }();
    return table;
}

// Linear → 8-bit sRGB without a pow per channel, rounding exactly like
// round(255 · linearToSrgb(c)): the level of c is the number of `thresholds` (the linear values
// halfway, in sRGB, between consecutive levels) at or below it. `start` holds that count for
// the bottom of each of kBins equal bins; the curve is never steeper than 0.8 level per bin,
// so at most one more threshold lies between the bin's bottom and c.
struct SrgbEncoder {
    static constexpr int kBins = 4096;
    std::array<float, 256> thresholds{}; // the last one is +inf, a sentinel
    std::array<std::uint8_t, kBins> start{};

    SrgbEncoder()
    {
        for (int i = 0; i < 255; ++i)
            thresholds[static_cast<std::size_t>(i)] = color::srgbToLinear((static_cast<float>(i) + 0.5f) / 255.0f);
        thresholds[255] = std::numeric_limits<float>::infinity();
        for (int b = 0; b < kBins; ++b) {
            const float bottom = static_cast<float>(b) / static_cast<float>(kBins);
            start[static_cast<std::size_t>(b)] = static_cast<std::uint8_t>(
                std::upper_bound(thresholds.begin(), thresholds.end(), bottom) - thresholds.begin());
        }
    }
    std::uint8_t operator()(float c) const
    {
        if (!(c > 0.0f)) // negative, zero and NaN
            return 0;
        if (c >= 1.0f)
            return 255;
        std::size_t level = start[static_cast<std::size_t>(c * static_cast<float>(kBins))];
        while (c >= thresholds[level])
            ++level;
        return static_cast<std::uint8_t>(level);
    }
};

void encodeLinearToSrgb8(const Frame& frame, cv::Mat& rgb)
{
    requireLayout(frame, CV_32FC3);
    static const SrgbEncoder encode;
    rgb.create(frame.height, frame.width, CV_8UC3);
    const int n = frame.width * 3;
    for (int y = 0; y < frame.height; ++y) {
        const float* s = frame.data.ptr<float>(y);
        std::uint8_t* d = rgb.ptr<std::uint8_t>(y);
        for (int i = 0; i < n; ++i)
            d[i] = encode(s[i]);
    }
}

} // namespace

void decodeToRgb8(const Frame& frame, cv::Mat& rgb)
{
    switch (frame.format) {
    case PixelFormat::Rgb8:
        requireLayout(frame, CV_8UC3);
        frame.data.copyTo(rgb);
        return;
    case PixelFormat::RgbFloat:
        encodeLinearToSrgb8(frame, rgb);
        return;
    case PixelFormat::Yuyv:
        requireLayout(frame, CV_8UC2);
        if (frame.width % 2 != 0)
            throw Error("cannot decode " + frameName(frame) + ": YUYV needs an even width (pixels come in pairs)");
        cv::cvtColor(frame.data, rgb, cv::COLOR_YUV2RGB_YUYV);
        return;
    case PixelFormat::Mjpeg:
        decodeMjpeg(frame, rgb);
        return;
    }
    throw Error("cannot decode frame #" + std::to_string(frame.sequence) + ": unknown pixel format " +
                std::to_string(static_cast<int>(frame.format)));
}

void decodeToLinear(const Frame& frame, cv::Mat& linear)
{
    if (frame.format == PixelFormat::RgbFloat) {
        requireLayout(frame, CV_32FC3);
        frame.data.copyTo(linear);
        return;
    }
    if (frame.format == PixelFormat::Rgb8) {
        requireLayout(frame, CV_8UC3);
        cv::LUT(frame.data, srgbToLinearTable(), linear);
        return;
    }
    thread_local cv::Mat rgb; // the 8-bit intermediate, reused frame to frame
    decodeToRgb8(frame, rgb);
    cv::LUT(rgb, srgbToLinearTable(), linear);
}

} // namespace lumis
