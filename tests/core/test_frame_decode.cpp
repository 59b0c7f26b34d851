// Decoding captured frames: YUYV against the BT.601 limited-range closed form (colour bars,
// black/white levels, clipping, chroma shared by a pixel pair), MJPEG round trips with and
// without Huffman tables, corrupt and truncated JPEGs, size mismatches, the sRGB ↔ linear
// tables, and output buffers that are reused.
#include <lumis/core/capture/detail/frame_decode.hpp>
#include <lumis/core/error.hpp>
#include <lumis/core/image/color.hpp>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace {

using lumis::Frame;
using lumis::PixelFormat;

struct Yuv {
    int y, u, v;
};

// BT.601, limited range (Y 16–235, Cb/Cr 16–240), as the closed form with exact coefficients.
cv::Vec3b bt601ToRgb(const Yuv& p)
{
    const double y = 255.0 / 219.0 * (p.y - 16);
    const double u = p.u - 128, v = p.v - 128;
    const double kr = 0.299, kb = 0.114, kg = 1.0 - kr - kb, c = 255.0 / 224.0;
    const double rgb[3] = {y + c * 2.0 * (1.0 - kr) * v,
                           y - c * 2.0 * (1.0 - kb) * kb / kg * u - c * 2.0 * (1.0 - kr) * kr / kg * v,
                           y + c * 2.0 * (1.0 - kb) * u};
    cv::Vec3b out;
    for (int i = 0; i < 3; ++i)
        out[i] = static_cast<std::uint8_t>(std::lround(std::clamp(rgb[i], 0.0, 255.0)));
    return out;
}

// One YUYV frame, two pixels (one Y0 U Y1 V group) per entry of `pairs`, `rows` rows high.
Frame yuyvFrame(const std::vector<Yuv>& pairs, int rows = 2)
{
    Frame frame;
    frame.format = PixelFormat::Yuyv;
    frame.width = static_cast<int>(pairs.size()) * 2;
    frame.height = rows;
    frame.data.create(rows, frame.width, CV_8UC2);
    for (int r = 0; r < rows; ++r) {
        std::uint8_t* d = frame.data.ptr<std::uint8_t>(r);
        for (const Yuv& p : pairs) {
            *d++ = static_cast<std::uint8_t>(p.y);
            *d++ = static_cast<std::uint8_t>(p.u);
            *d++ = static_cast<std::uint8_t>(p.y);
            *d++ = static_cast<std::uint8_t>(p.v);
        }
    }
    return frame;
}

int maxChannelError(const cv::Vec3b& a, const cv::Vec3b& b)
{
    int worst = 0;
    for (int i = 0; i < 3; ++i)
        worst = std::max(worst, std::abs(int{a[i]} - int{b[i]}));
    return worst;
}

// A smooth picture (ramps and a slow wave: what JPEG keeps well), R, G, B order.
cv::Mat testImage(int width, int height)
{
    cv::Mat rgb(height, width, CV_8UC3);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            rgb.at<cv::Vec3b>(y, x) = cv::Vec3b(
                static_cast<std::uint8_t>(255 * x / (width - 1)), static_cast<std::uint8_t>(255 * y / (height - 1)),
                static_cast<std::uint8_t>(std::lround(128.0 + 90.0 * std::sin(x / 7.0) * std::cos(y / 9.0))));
    return rgb;
}

std::vector<std::uint8_t> encodeJpeg(const cv::Mat& rgb, int quality = 95)
{
    cv::Mat bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    std::vector<std::uint8_t> jpeg;
    EXPECT_TRUE(cv::imencode(".jpg", bgr, jpeg, {cv::IMWRITE_JPEG_QUALITY, quality}));
    return jpeg;
}

// The same JPEG with every DHT segment removed, as many UVC cameras send it.
std::vector<std::uint8_t> stripHuffmanTables(const std::vector<std::uint8_t>& jpeg, int* removed = nullptr)
{
    std::vector<std::uint8_t> out(jpeg.begin(), jpeg.begin() + 2);
    std::size_t i = 2;
    int count = 0;
    while (i + 4 <= jpeg.size()) {
        const std::size_t length = (std::size_t{jpeg[i + 2]} << 8) | jpeg[i + 3];
        if (jpeg[i + 1] == 0xDA) {
            out.insert(out.end(), jpeg.begin() + static_cast<std::ptrdiff_t>(i), jpeg.end());
            break;
        }
        if (jpeg[i + 1] == 0xC4)
            ++count;
        else
            out.insert(out.end(), jpeg.begin() + static_cast<std::ptrdiff_t>(i),
                       jpeg.begin() + static_cast<std::ptrdiff_t>(i + 2 + length));
        i += 2 + length;
    }
    if (removed)
        *removed = count;
    return out;
}

Frame mjpegFrame(const std::vector<std::uint8_t>& bytes, int width, int height)
{
    Frame frame;
    frame.format = PixelFormat::Mjpeg;
    frame.width = width;
    frame.height = height;
    frame.data = cv::Mat(1, static_cast<int>(bytes.size()), CV_8UC1);
    std::copy(bytes.begin(), bytes.end(), frame.data.ptr<std::uint8_t>());
    return frame;
}

// The message of the lumis::Error `f` throws ("" when it throws nothing).
template <typename F>
std::string errorMessage(F&& f)
{
    try {
        f();
    } catch (const lumis::Error& e) {
        return e.what();
    }
    return "";
}

TEST(FrameDecodeYuyv, ColourBarsMatchBt601LimitedRange)
{
    // 75 % colour bars (ITU-R BT.801 levels), then 100 % white and black.
    const std::vector<Yuv> bars{{180, 128, 128}, {162, 44, 142}, {131, 156, 44}, {112, 72, 58}, {84, 184, 198},
                                {65, 100, 212},  {35, 212, 114}, {16, 128, 128}, {235, 128, 128}};
    const Frame frame = yuyvFrame(bars);
    cv::Mat rgb;
    lumis::decodeToRgb8(frame, rgb);
    ASSERT_EQ(rgb.type(), CV_8UC3);
    ASSERT_EQ(rgb.size(), cv::Size(frame.width, frame.height));
    for (std::size_t b = 0; b < bars.size(); ++b) {
        const cv::Vec3b expected = bt601ToRgb(bars[b]);
        for (int r = 0; r < frame.height; ++r)
            for (int x = 0; x < 2; ++x)
                EXPECT_LE(maxChannelError(rgb.at<cv::Vec3b>(r, static_cast<int>(2 * b) + x), expected), 1)
                    << "bar " << b << " decoded " << rgb.at<cv::Vec3b>(r, static_cast<int>(2 * b) + x)
                    << ", closed form " << expected;
    }
    // Limited range: Y 16 is black and 235 white (full range would give 16 and 235).
    EXPECT_EQ(rgb.at<cv::Vec3b>(0, 14), cv::Vec3b(0, 0, 0));
    EXPECT_EQ(rgb.at<cv::Vec3b>(0, 16), cv::Vec3b(255, 255, 255));
    // 75 % yellow has (almost) no blue and red ≈ green ≈ 191.
    EXPECT_NEAR(rgb.at<cv::Vec3b>(0, 2)[0], 191, 2);
    EXPECT_LE(rgb.at<cv::Vec3b>(0, 2)[2], 2);
}

TEST(FrameDecodeYuyv, WholeCodeSpaceWithinOneLevelOfClosedFormAndClipped)
{
    std::vector<Yuv> samples;
    for (int y = 16; y <= 255; ++y)
        for (int u = 0; u <= 255; u += 5)
            for (int v = 0; v <= 255; v += 5)
                samples.push_back({y, u, v});
    const Frame frame = yuyvFrame(samples, 1);
    cv::Mat rgb;
    lumis::decodeToRgb8(frame, rgb);
    int worst = 0;
    for (std::size_t i = 0; i < samples.size(); ++i)
        worst = std::max(worst, maxChannelError(rgb.at<cv::Vec3b>(0, static_cast<int>(2 * i)), bt601ToRgb(samples[i])));
    EXPECT_LE(worst, 1);
    // Footroom and headroom clip instead of wrapping.
    const Frame extremes = yuyvFrame({{0, 128, 128}, {255, 128, 128}, {128, 255, 255}, {128, 0, 0}}, 1);
    lumis::decodeToRgb8(extremes, rgb);
    EXPECT_EQ(rgb.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 0));
    EXPECT_EQ(rgb.at<cv::Vec3b>(0, 2), cv::Vec3b(255, 255, 255));
    EXPECT_EQ(rgb.at<cv::Vec3b>(0, 4)[0], 255); // strong V: red saturates
    EXPECT_EQ(rgb.at<cv::Vec3b>(0, 6)[0], 0);
}

TEST(FrameDecodeYuyv, FootroomLumaIsNeverBrighterThanBlackLevel)
{
    // Below Y = 16 OpenCV clips luma to black before adding chroma (the closed form would be up
    // to 19 levels darker there): neutral footroom is black, coloured footroom is ≤ Y = 16.
    std::vector<Yuv> footroom, black_level;
    for (int y = 0; y < 16; y += 3)
        for (int u = 0; u <= 255; u += 51)
            for (int v = 0; v <= 255; v += 51) {
                footroom.push_back({y, u, v});
                black_level.push_back({16, u, v});
            }
    cv::Mat low, ref;
    lumis::decodeToRgb8(yuyvFrame(footroom, 1), low);
    lumis::decodeToRgb8(yuyvFrame(black_level, 1), ref);
    for (std::size_t i = 0; i < footroom.size(); ++i) {
        const cv::Vec3b a = low.at<cv::Vec3b>(0, static_cast<int>(2 * i)), b = ref.at<cv::Vec3b>(0, static_cast<int>(2 * i));
        for (int c = 0; c < 3; ++c)
            EXPECT_LE(a[c], b[c]) << "Y " << footroom[i].y << " U " << footroom[i].u << " V " << footroom[i].v;
    }
    const Frame neutral = yuyvFrame({{0, 128, 128}, {8, 128, 128}, {15, 128, 128}}, 1);
    lumis::decodeToRgb8(neutral, low);
    EXPECT_EQ(cv::countNonZero(low.reshape(1)), 0);
}

TEST(FrameDecodeYuyv, BothPixelsOfAPairShareTheChroma)
{
    Frame frame = yuyvFrame({{0, 0, 0}}, 1);
    std::uint8_t* d = frame.data.ptr<std::uint8_t>(0);
    d[0] = 60;  // Y0
    d[1] = 90;  // U
    d[2] = 200; // Y1
    d[3] = 170; // V
    cv::Mat rgb;
    lumis::decodeToRgb8(frame, rgb);
    EXPECT_LE(maxChannelError(rgb.at<cv::Vec3b>(0, 0), bt601ToRgb({60, 90, 170})), 1);
    EXPECT_LE(maxChannelError(rgb.at<cv::Vec3b>(0, 1), bt601ToRgb({200, 90, 170})), 1);
}

TEST(FrameDecodeYuyv, SizeMismatchAndBadLayoutAreErrors)
{
    Frame frame = yuyvFrame({{100, 128, 128}, {100, 128, 128}}, 3); // 4 × 3
    cv::Mat rgb;
    frame.width = 6;
    std::string message = errorMessage([&] { lumis::decodeToRgb8(frame, rgb); });
    EXPECT_NE(message.find("4x3"), std::string::npos) << message;
    EXPECT_NE(message.find("6x3"), std::string::npos) << message;

    frame.width = 4;
    frame.data = cv::Mat(3, 4, CV_8UC3, cv::Scalar::all(0)); // not YUYV bytes
    EXPECT_NE(errorMessage([&] { lumis::decodeToRgb8(frame, rgb); }).find("CV_8UC2"), std::string::npos);

    Frame odd;
    odd.format = PixelFormat::Yuyv;
    odd.width = 3;
    odd.height = 1;
    odd.data = cv::Mat(1, 3, CV_8UC2, cv::Scalar::all(128));
    EXPECT_NE(errorMessage([&] { lumis::decodeToRgb8(odd, rgb); }).find("even width"), std::string::npos);

    Frame empty;
    empty.format = PixelFormat::Yuyv;
    EXPECT_NE(errorMessage([&] { lumis::decodeToRgb8(empty, rgb); }).find("no size"), std::string::npos);
}

TEST(FrameDecodeMjpeg, RoundTripKeepsThePicture)
{
    const cv::Mat original = testImage(128, 96);
    const Frame frame = mjpegFrame(encodeJpeg(original), 128, 96);
    cv::Mat rgb;
    lumis::decodeToRgb8(frame, rgb);
    ASSERT_EQ(rgb.type(), CV_8UC3);
    ASSERT_EQ(rgb.size(), original.size());
    EXPECT_GT(cv::PSNR(rgb, original), 38.0);
    // Channel order: the left column has no red, the right column full red.
    EXPECT_LT(rgb.at<cv::Vec3b>(48, 0)[0], 20);
    EXPECT_GT(rgb.at<cv::Vec3b>(48, 127)[0], 235);
}

TEST(FrameDecodeMjpeg, MissingHuffmanTablesDecodeExactlyLikeTheComplete)
{
    const cv::Mat original = testImage(160, 120);
    const std::vector<std::uint8_t> jpeg = encodeJpeg(original, 80);
    int removed = 0;
    const std::vector<std::uint8_t> stripped = stripHuffmanTables(jpeg, &removed);
    ASSERT_EQ(removed, 4); // DC and AC, luminance and chrominance
    ASSERT_LT(stripped.size(), jpeg.size());

    cv::Mat complete, without_tables;
    lumis::decodeToRgb8(mjpegFrame(jpeg, 160, 120), complete);
    lumis::decodeToRgb8(mjpegFrame(stripped, 160, 120), without_tables);
    ASSERT_EQ(without_tables.size(), complete.size());
    // Bit-exact: the tables put back are the standard ones the encoder used.
    EXPECT_EQ(cv::norm(without_tables, complete, cv::NORM_INF), 0.0);
    EXPECT_GT(cv::PSNR(without_tables, original), 38.0);
}

TEST(FrameDecodeMjpeg, PaddingAfterTheEndOfImageIsAccepted)
{
    std::vector<std::uint8_t> jpeg = encodeJpeg(testImage(64, 48));
    jpeg.insert(jpeg.end(), 300, 0); // cameras round payloads up
    cv::Mat rgb;
    lumis::decodeToRgb8(mjpegFrame(jpeg, 64, 48), rgb);
    EXPECT_GT(cv::PSNR(rgb, testImage(64, 48)), 38.0);
}

TEST(FrameDecodeMjpeg, TruncatedAndCorruptBuffersAreErrors)
{
    const std::vector<std::uint8_t> jpeg = encodeJpeg(testImage(64, 48));
    cv::Mat rgb;
    lumis::decodeToRgb8(mjpegFrame(jpeg, 64, 48), rgb); // a good frame first: nothing stale may pass later
    const auto decode = [&](const std::vector<std::uint8_t>& bytes) {
        return errorMessage([&] { lumis::decodeToRgb8(mjpegFrame(bytes, 64, 48), rgb); });
    };

    const std::vector<std::uint8_t> half(jpeg.begin(), jpeg.begin() + static_cast<std::ptrdiff_t>(jpeg.size() / 2));
    EXPECT_NE(decode(half).find("truncated"), std::string::npos) << decode(half);
    const std::vector<std::uint8_t> no_end(jpeg.begin(), jpeg.end() - 2);
    EXPECT_NE(decode(no_end).find("end-of-image"), std::string::npos);
    const std::vector<std::uint8_t> header_only(jpeg.begin(), jpeg.begin() + 40);
    EXPECT_NE(decode(header_only).find("truncated"), std::string::npos);

    std::vector<std::uint8_t> garbage(1000);
    for (std::size_t i = 0; i < garbage.size(); ++i)
        garbage[i] = static_cast<std::uint8_t>((i * 7919u) >> 3);
    EXPECT_NE(decode(garbage).find("start-of-image"), std::string::npos);
    EXPECT_NE(decode({}).find("MJPEG"), std::string::npos);
    EXPECT_NE(decode({0xFF, 0xD8, 0xFF, 0xD9}).find("before any image data"), std::string::npos);

    // A well-formed header whose frame header says 0 components: the JPEG decoder refuses it.
    std::vector<std::uint8_t> bogus = jpeg;
    bool patched = false;
    for (std::size_t i = 2; i + 9 < bogus.size(); ++i) {
        if (bogus[i] == 0xFF && bogus[i + 1] == 0xC0) { // SOF0: length(2) precision(1) h(2) w(2) Nf(1)
            bogus[i + 9] = 0;
            patched = true;
            break;
        }
    }
    ASSERT_TRUE(patched);
    EXPECT_NE(decode(bogus).find("corrupt MJPEG"), std::string::npos) << decode(bogus);
}

TEST(FrameDecodeMjpeg, PictureSizeMustMatchTheNegotiatedSize)
{
    const Frame frame = mjpegFrame(encodeJpeg(testImage(64, 48)), 32, 24);
    cv::Mat rgb;
    const std::string message = errorMessage([&] { lumis::decodeToRgb8(frame, rgb); });
    EXPECT_NE(message.find("64x48"), std::string::npos) << message;
    EXPECT_NE(message.find("32x24"), std::string::npos) << message;

    Frame not_bytes = mjpegFrame(encodeJpeg(testImage(64, 48)), 64, 48);
    not_bytes.data = cv::Mat(48, 64, CV_8UC3, cv::Scalar::all(0));
    EXPECT_NE(errorMessage([&] { lumis::decodeToRgb8(not_bytes, rgb); }).find("CV_8UC1"), std::string::npos);
}

TEST(FrameDecodeRgb, Rgb8IsCopiedAndChecked)
{
    Frame frame;
    frame.format = PixelFormat::Rgb8;
    frame.width = 5;
    frame.height = 4;
    frame.data = testImage(5, 4);
    cv::Mat rgb;
    lumis::decodeToRgb8(frame, rgb);
    EXPECT_EQ(cv::norm(rgb, frame.data, cv::NORM_INF), 0.0);
    EXPECT_NE(rgb.data, frame.data.data); // a copy: the source may reuse its buffer

    frame.height = 3;
    EXPECT_NE(errorMessage([&] { lumis::decodeToRgb8(frame, rgb); }).find("5x3"), std::string::npos);
}

TEST(FrameDecodeRgb, FloatIsEncodedToSrgbAndClipped)
{
    Frame frame;
    frame.format = PixelFormat::RgbFloat;
    frame.width = 256;
    frame.height = 2;
    frame.data.create(2, 256, CV_32FC3);
    for (int k = 0; k < 256; ++k) // level centres: each must come back as its own level
        frame.data.at<cv::Vec3f>(0, k) = cv::Vec3f::all(lumis::color::srgbToLinear(static_cast<float>(k) / 255.0f));
    const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
    const std::array<float, 6> specials{-0.5f, 1.5f, 1000.0f, inf, -inf, nan};
    for (int i = 0; i < 256; ++i)
        frame.data.at<cv::Vec3f>(1, i) = cv::Vec3f::all(specials[static_cast<std::size_t>(i) % specials.size()]);

    cv::Mat rgb;
    lumis::decodeToRgb8(frame, rgb);
    ASSERT_EQ(rgb.type(), CV_8UC3);
    for (int k = 0; k < 256; ++k)
        ASSERT_EQ(rgb.at<cv::Vec3b>(0, k), cv::Vec3b::all(static_cast<std::uint8_t>(k))) << "level " << k;
    const std::array<int, 6> expected{0, 255, 255, 255, 0, 0};
    for (std::size_t i = 0; i < specials.size(); ++i)
        EXPECT_EQ(rgb.at<cv::Vec3b>(1, static_cast<int>(i))[0], expected[i]) << "input " << specials[i];
}

TEST(FrameDecodeRgb, FloatEncodingRoundsLikeTheClosedForm)
{
    // 300 000 values across [0, 1]: the same level as round(255 · linearToSrgb(c)), except a few
    // that sit within float rounding of a level boundary (one level off at most).
    Frame frame;
    frame.format = PixelFormat::RgbFloat;
    frame.width = 1000;
    frame.height = 100;
    frame.data.create(100, 1000, CV_32FC3);
    float* values = frame.data.ptr<float>();
    const std::size_t n = frame.data.total() * 3;
    for (std::size_t i = 0; i < n; ++i)
        values[i] = static_cast<float>(i) / static_cast<float>(n - 1);
    cv::Mat rgb;
    lumis::decodeToRgb8(frame, rgb);
    const std::uint8_t* levels = rgb.ptr<std::uint8_t>();
    int mismatches = 0, worst = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const long expected = std::lround(255.0f * lumis::color::linearToSrgb(values[i]));
        const int error = std::abs(static_cast<int>(expected) - levels[i]);
        mismatches += error != 0;
        worst = std::max(worst, error);
    }
    EXPECT_LE(worst, 1);
    EXPECT_LE(mismatches, 10);
}

TEST(FrameDecodeLinear, EightBitGoesThroughTheSrgbTransferFunction)
{
    Frame frame;
    frame.format = PixelFormat::Rgb8;
    frame.width = 256;
    frame.height = 1;
    frame.data.create(1, 256, CV_8UC3);
    for (int k = 0; k < 256; ++k)
        frame.data.at<cv::Vec3b>(0, k) = cv::Vec3b(static_cast<std::uint8_t>(k), static_cast<std::uint8_t>(255 - k), 0);
    cv::Mat linear;
    lumis::decodeToLinear(frame, linear);
    ASSERT_EQ(linear.type(), CV_32FC3);
    for (int k = 0; k < 256; ++k) {
        const cv::Vec3f p = linear.at<cv::Vec3f>(0, k);
        EXPECT_FLOAT_EQ(p[0], lumis::color::srgbToLinear(static_cast<float>(k) / 255.0f));
        EXPECT_FLOAT_EQ(p[1], lumis::color::srgbToLinear(static_cast<float>(255 - k) / 255.0f));
        EXPECT_EQ(p[2], 0.0f);
    }
    EXPECT_NEAR(linear.at<cv::Vec3f>(0, 128)[0], 0.2158605f, 1e-6f); // sRGB 128 ≈ 21.6 % linear
}

TEST(FrameDecodeLinear, YuyvAndMjpegAreLinearisedAfterDecoding)
{
    const Frame yuyv = yuyvFrame({{180, 128, 128}, {162, 44, 142}, {84, 184, 198}, {35, 212, 114}});
    const Frame mjpeg = mjpegFrame(encodeJpeg(testImage(48, 32)), 48, 32);
    for (const Frame* frame : {&yuyv, &mjpeg}) {
        cv::Mat rgb, linear;
        lumis::decodeToRgb8(*frame, rgb);
        lumis::decodeToLinear(*frame, linear);
        ASSERT_EQ(linear.type(), CV_32FC3);
        ASSERT_EQ(linear.size(), rgb.size());
        for (int y = 0; y < rgb.rows; ++y)
            for (int x = 0; x < rgb.cols; ++x)
                for (int c = 0; c < 3; ++c)
                    ASSERT_FLOAT_EQ(linear.at<cv::Vec3f>(y, x)[c],
                                    lumis::color::srgbToLinear(rgb.at<cv::Vec3b>(y, x)[c] / 255.0f))
                        << lumis::toString(frame->format) << " at " << x << "," << y;
    }
}

TEST(FrameDecodeLinear, FloatKeepsHighDynamicRange)
{
    Frame frame;
    frame.format = PixelFormat::RgbFloat;
    frame.width = 2;
    frame.height = 1;
    frame.data = (cv::Mat_<cv::Vec3f>(1, 2) << cv::Vec3f(1000.0f, 0.5f, 0.0f), cv::Vec3f(2.0f, 3.0f, 4.0f));
    cv::Mat linear;
    lumis::decodeToLinear(frame, linear);
    EXPECT_EQ(cv::norm(linear, frame.data, cv::NORM_INF), 0.0);
    frame.data = cv::Mat(1, 2, CV_8UC3, cv::Scalar::all(0)); // says float, holds bytes
    EXPECT_NE(errorMessage([&] { lumis::decodeToLinear(frame, linear); }).find("CV_32FC3"), std::string::npos);
}

TEST(FrameDecode, OutputBuffersAreReused)
{
    const Frame yuyv = yuyvFrame({{100, 120, 140}, {50, 200, 90}, {200, 128, 128}});
    const Frame mjpeg = mjpegFrame(encodeJpeg(testImage(6, 2)), 6, 2);
    cv::Mat rgb(2, 6, CV_8UC3), linear(2, 6, CV_32FC3);
    const std::uint8_t* rgb_data = rgb.data;
    const std::uint8_t* linear_data = linear.data;
    for (const Frame* frame : {&yuyv, &mjpeg, &yuyv}) {
        lumis::decodeToRgb8(*frame, rgb);
        lumis::decodeToLinear(*frame, linear);
        EXPECT_EQ(rgb.data, rgb_data) << lumis::toString(frame->format);
        EXPECT_EQ(linear.data, linear_data) << lumis::toString(frame->format);
    }
}

} // namespace
