// Reading and writing linear images: round trips, the sRGB decode, channel order, channel counts,
// clip levels, the real calibration panorama, and the error messages a user sees.
#include "core/error.hpp"
#include "core/image/color.hpp"
#include "core/image/image_io.hpp"
#include "support/temp_dir.hpp"
#include "core/image/panorama.hpp"
#include "core/sphere/equirect.hpp"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

using lumis::test::TempDir;

// The IEC 61966-2-1 decode in double precision, the reference for the float tables.
double srgbDecodeReference(double c)
{
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

cv::Vec3f rgbAt(const cv::Mat& m, int x, int y) { return m.at<cv::Vec3f>(y, x); }

// A W x H linear RGB test pattern: different values per pixel and channel, within [lo, hi].
cv::Mat makePattern(int w, int h, float lo, float hi, std::uint32_t seed)
{
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> dist(lo, hi);
    cv::Mat m(h, w, CV_32FC3);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            m.at<cv::Vec3f>(y, x) = cv::Vec3f(dist(rng), dist(rng), dist(rng));
    return m;
}

void writeBytes(const std::string& path, const std::vector<unsigned char>& bytes)
{
    std::ofstream f(path, std::ios::binary);
    f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

// Runs `fn`, expects a lumis::Error whose message contains every one of `needles`.
void expectErrorMentioning(const std::function<void()>& fn,
                           std::initializer_list<std::string> needles)
{
    try {
        fn();
        ADD_FAILURE() << "expected lumis::Error, nothing was thrown";
    } catch (const lumis::Error& e) {
        const std::string what = e.what();
        for (const std::string& n : needles)
            EXPECT_NE(what.find(n), std::string::npos)
                << "message \"" << what << "\" does not mention \"" << n << "\"";
    } catch (const std::exception& e) {
        ADD_FAILURE() << "expected lumis::Error, got another exception: " << e.what();
    }
}

// --- A minimal PNG writer for gray + alpha, which OpenCV cannot write (stored deflate blocks). ---

std::uint32_t crc32(const unsigned char* data, std::size_t n, std::uint32_t crc = 0)
{
    crc = ~crc;
    for (std::size_t i = 0; i < n; ++i) {
        crc ^= data[i];
        for (int k = 0; k < 8; ++k)
            crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
    }
    return ~crc;
}

void putU32(std::vector<unsigned char>& out, std::uint32_t v)
{
    for (int shift = 24; shift >= 0; shift -= 8)
        out.push_back(static_cast<unsigned char>((v >> shift) & 0xFFu));
}

void putChunk(std::vector<unsigned char>& out, const char type[4], const std::vector<unsigned char>& data)
{
    putU32(out, static_cast<std::uint32_t>(data.size()));
    std::vector<unsigned char> body(type, type + 4);
    body.insert(body.end(), data.begin(), data.end());
    out.insert(out.end(), body.begin(), body.end());
    putU32(out, crc32(body.data(), body.size()));
}

std::vector<unsigned char> grayAlphaPng(int w, int h, unsigned char gray, unsigned char alpha)
{
    std::vector<unsigned char> raw; // filter byte 0 per row, then (gray, alpha) per pixel
    for (int y = 0; y < h; ++y) {
        raw.push_back(0);
        for (int x = 0; x < w; ++x) {
            raw.push_back(gray);
            raw.push_back(alpha);
        }
    }
    std::vector<unsigned char> z = {0x78, 0x01}; // zlib header; one stored (uncompressed) block
    const auto len = static_cast<std::uint16_t>(raw.size());
    const auto nlen = static_cast<std::uint16_t>(~len);
    z.push_back(0x01); // BFINAL = 1, BTYPE = 00
    z.push_back(static_cast<unsigned char>(len & 0xFFu));
    z.push_back(static_cast<unsigned char>(len >> 8));
    z.push_back(static_cast<unsigned char>(nlen & 0xFFu));
    z.push_back(static_cast<unsigned char>(nlen >> 8));
    z.insert(z.end(), raw.begin(), raw.end());
    std::uint32_t a = 1, b = 0; // Adler-32
    for (unsigned char c : raw) {
        a = (a + c) % 65521u;
        b = (b + a) % 65521u;
    }
    putU32(z, (b << 16) | a);

    std::vector<unsigned char> png = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};
    std::vector<unsigned char> ihdr;
    putU32(ihdr, static_cast<std::uint32_t>(w));
    putU32(ihdr, static_cast<std::uint32_t>(h));
    ihdr.insert(ihdr.end(), {8, 4, 0, 0, 0}); // 8 bits, colour type 4 = gray + alpha
    putChunk(png, "IHDR", ihdr);
    putChunk(png, "IDAT", z);
    putChunk(png, "IEND", {});
    return png;
}

class ImageIo : public ::testing::Test {
protected:
    TempDir dir;
};

// --- Round trips -----------------------------------------------------------------------------

TEST_F(ImageIo, ExrRoundTripKeepsFloat32Exactly)
{
    // Debian's OpenCV writes EXR as 32-bit float by default (IMWRITE_EXR_TYPE_FLOAT), so values
    // that half floats cannot hold (0.1, 1e-7, 1e5 > 65504, 3.14159) come back bit for bit.
    cv::Mat img = makePattern(16, 8, 0.0f, 50.0f, 1);
    const std::array<float, 9> special = {0.0f, 0.1f, 1e-7f, 1.0f, 3.14159f, 65504.0f, 1e5f, 1e-30f, -0.25f};
    for (std::size_t k = 0; k < special.size(); ++k)
        img.at<cv::Vec3f>(0, static_cast<int>(k)) = cv::Vec3f(special[k], special[k] * 0.5f, special[k] * 2.0f);

    const std::string path = dir.file("round_trip.exr");
    lumis::writeLinearImage(path, img);
    const lumis::LinearImage back = lumis::readLinearImage(path);
    ASSERT_EQ(back.rgb.type(), CV_32FC3);
    ASSERT_EQ(back.rgb.size(), img.size());
    EXPECT_TRUE(back.high_dynamic_range);
    for (int y = 0; y < img.rows; ++y)
        for (int x = 0; x < img.cols; ++x)
            for (int c = 0; c < 3; ++c)
                ASSERT_EQ(back.rgb.at<cv::Vec3f>(y, x)[c], img.at<cv::Vec3f>(y, x)[c])
                    << "pixel (" << x << ", " << y << ") channel " << c;
}

TEST_F(ImageIo, HdrRoundTripWithinRgbePrecision)
{
    // Radiance RGBE shares one exponent per pixel and keeps 8 mantissa bits: each channel comes
    // back within (largest channel of the pixel) / 128 (OpenCV truncates, it does not round).
    cv::Mat img = makePattern(16, 8, 0.0f, 500.0f, 2);
    img.at<cv::Vec3f>(0, 0) = cv::Vec3f(0.0f, 0.0f, 0.0f);
    img.at<cv::Vec3f>(0, 1) = cv::Vec3f(1e-3f, 2e-3f, 4e-3f);
    img.at<cv::Vec3f>(0, 2) = cv::Vec3f(1000.0f, 0.0f, 0.0f);

    const std::string path = dir.file("round_trip.hdr");
    lumis::writeLinearImage(path, img);
    const lumis::LinearImage back = lumis::readLinearImage(path);
    ASSERT_EQ(back.rgb.type(), CV_32FC3);
    ASSERT_EQ(back.rgb.size(), img.size());
    EXPECT_TRUE(back.high_dynamic_range);
    for (int y = 0; y < img.rows; ++y)
        for (int x = 0; x < img.cols; ++x) {
            const cv::Vec3f in = img.at<cv::Vec3f>(y, x);
            const cv::Vec3f out = back.rgb.at<cv::Vec3f>(y, x);
            const float tol = std::max({in[0], in[1], in[2]}) / 128.0f;
            for (int c = 0; c < 3; ++c)
                ASSERT_NEAR(out[c], in[c], tol) << "pixel (" << x << ", " << y << ") channel " << c;
        }
    EXPECT_EQ(rgbAt(back.rgb, 0, 0), cv::Vec3f(0.0f, 0.0f, 0.0f));
    EXPECT_GT(rgbAt(back.rgb, 2, 0)[0], 990.0f); // HDR stays HDR
}

// sRGB decode is steepest at 1.0 (slope 2.4 / 1.055 · ... ≈ 2.28), so half a code step in sRGB
// is at most 1.14 code steps in linear.
constexpr float kMaxDecodeSlope = 2.3f;

TEST_F(ImageIo, Png8RoundTripWithinHalfAStep)
{
    cv::Mat img = makePattern(16, 8, 0.0f, 1.0f, 3);
    const std::string path = dir.file("round_trip_8.png");
    lumis::writeLinearImage(path, img);

    const cv::Mat raw = cv::imread(path, cv::IMREAD_UNCHANGED);
    ASSERT_EQ(raw.type(), CV_8UC3);

    const lumis::LinearImage back = lumis::readLinearImage(path);
    ASSERT_EQ(back.rgb.type(), CV_32FC3);
    EXPECT_FALSE(back.high_dynamic_range);
    const float tol = 0.5f / 255.0f * kMaxDecodeSlope;
    for (int y = 0; y < img.rows; ++y)
        for (int x = 0; x < img.cols; ++x)
            for (int c = 0; c < 3; ++c)
                ASSERT_NEAR(back.rgb.at<cv::Vec3f>(y, x)[c], img.at<cv::Vec3f>(y, x)[c], tol);
}

TEST_F(ImageIo, Png16RoundTripWithinHalfAStep)
{
    cv::Mat img = makePattern(16, 8, 0.0f, 1.0f, 4);
    const std::string path = dir.file("round_trip_16.png");
    lumis::writeLinearImage(path, img, /*png16=*/true);

    const cv::Mat raw = cv::imread(path, cv::IMREAD_UNCHANGED);
    ASSERT_EQ(raw.type(), CV_16UC3);

    const lumis::LinearImage back = lumis::readLinearImage(path);
    ASSERT_EQ(back.rgb.type(), CV_32FC3);
    EXPECT_FALSE(back.high_dynamic_range);
    const float tol = 0.5f / 65535.0f * kMaxDecodeSlope + 1e-7f;
    for (int y = 0; y < img.rows; ++y)
        for (int x = 0; x < img.cols; ++x)
            for (int c = 0; c < 3; ++c)
                ASSERT_NEAR(back.rgb.at<cv::Vec3f>(y, x)[c], img.at<cv::Vec3f>(y, x)[c], tol);
}

TEST_F(ImageIo, LdrWriteClipsOutOfRangeAndNaN)
{
    cv::Mat img(1, 4, CV_32FC3);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    img.at<cv::Vec3f>(0, 0) = cv::Vec3f(2.0f, 1e6f, inf);
    img.at<cv::Vec3f>(0, 1) = cv::Vec3f(-1.0f, -inf, -0.0f);
    img.at<cv::Vec3f>(0, 2) = cv::Vec3f(nan, 0.5f, nan);
    img.at<cv::Vec3f>(0, 3) = cv::Vec3f(1.0f, 0.0f, 1.0f);
    for (bool wide : {false, true}) {
        const std::string path = dir.file(wide ? "clip16.png" : "clip8.png");
        lumis::writeLinearImage(path, img, wide);
        const cv::Mat back = lumis::readLinearImage(path).rgb;
        EXPECT_EQ(rgbAt(back, 0, 0), cv::Vec3f(1.0f, 1.0f, 1.0f));
        EXPECT_EQ(rgbAt(back, 1, 0), cv::Vec3f(0.0f, 0.0f, 0.0f));
        EXPECT_EQ(rgbAt(back, 2, 0)[0], 0.0f);
        EXPECT_NEAR(rgbAt(back, 2, 0)[1], 0.5f, 0.005f);
        EXPECT_EQ(rgbAt(back, 2, 0)[2], 0.0f);
        EXPECT_EQ(rgbAt(back, 3, 0), cv::Vec3f(1.0f, 0.0f, 1.0f));
    }
}

// --- The sRGB decode -----------------------------------------------------------------------

TEST_F(ImageIo, Srgb8DecodeKnownValues)
{
    cv::Mat raw(1, 256, CV_8UC3);
    for (int i = 0; i < 256; ++i)
        raw.at<cv::Vec3b>(0, i) = cv::Vec3b(static_cast<std::uint8_t>(i), static_cast<std::uint8_t>(i),
                                            static_cast<std::uint8_t>(i));
    const std::string path = dir.file("ramp8.png");
    ASSERT_TRUE(cv::imwrite(path, raw));
    const cv::Mat lin = lumis::readLinearImage(path).rgb;
    ASSERT_EQ(lin.cols, 256);

    EXPECT_EQ(rgbAt(lin, 0, 0)[0], 0.0f);
    EXPECT_EQ(rgbAt(lin, 255, 0)[0], 1.0f);
    EXPECT_NEAR(rgbAt(lin, 128, 0)[0], 0.2158605f, 1e-6f);
    EXPECT_NEAR(rgbAt(lin, 64, 0)[0], 0.0512695f, 1e-6f);
    EXPECT_NEAR(rgbAt(lin, 10, 0)[0], 10.0f / 255.0f / 12.92f, 1e-8f); // linear toe of the curve
    for (int i = 0; i < 256; ++i)
        for (int c = 0; c < 3; ++c)
            ASSERT_NEAR(rgbAt(lin, i, 0)[c], srgbDecodeReference(i / 255.0), 2e-7) << "level " << i;
}

TEST_F(ImageIo, Srgb16DecodeKnownValues)
{
    const std::array<int, 7> levels = {0, 1, 2650, 2651, 32768, 65534, 65535};
    cv::Mat raw(1, static_cast<int>(levels.size()), CV_16UC3);
    for (std::size_t k = 0; k < levels.size(); ++k) {
        const auto v = static_cast<std::uint16_t>(levels[k]);
        raw.at<cv::Vec3w>(0, static_cast<int>(k)) = cv::Vec3w(v, v, v);
    }
    const std::string path = dir.file("levels16.png");
    ASSERT_TRUE(cv::imwrite(path, raw));
    const lumis::LinearImage img = lumis::readLinearImage(path);
    EXPECT_FALSE(img.high_dynamic_range);
    EXPECT_EQ(rgbAt(img.rgb, 0, 0)[0], 0.0f);
    EXPECT_EQ(rgbAt(img.rgb, 6, 0)[0], 1.0f);
    for (std::size_t k = 0; k < levels.size(); ++k)
        EXPECT_NEAR(rgbAt(img.rgb, static_cast<int>(k), 0)[1], srgbDecodeReference(levels[k] / 65535.0), 2e-7)
            << "level " << levels[k];
}

TEST(ImageColor, LuminanceWeightsAndTransferInverse)
{
    EXPECT_FLOAT_EQ(lumis::color::luminance(1.0f, 1.0f, 1.0f), 1.0f);
    EXPECT_FLOAT_EQ(lumis::color::luminance(1.0f, 0.0f, 0.0f), 0.2126f);
    EXPECT_FLOAT_EQ(lumis::color::luminance(0.0f, 1.0f, 0.0f), 0.7152f);
    EXPECT_FLOAT_EQ(lumis::color::luminance(0.0f, 0.0f, 1.0f), 0.0722f);
    for (int i = 0; i <= 1000; ++i) {
        const float x = static_cast<float>(i) / 1000.0f;
        EXPECT_NEAR(lumis::color::srgbToLinear(lumis::color::linearToSrgb(x)), x, 1e-6f);
    }
}

// --- Channel order and channel counts -------------------------------------------------------

TEST_F(ImageIo, ChannelsAreRgbInMemory)
{
    // OpenCV files are BGR in memory; lumis images are RGB. Write with OpenCV, read with lumis.
    cv::Mat bgr8(1, 3, CV_8UC3, cv::Scalar(0, 0, 0));
    bgr8.at<cv::Vec3b>(0, 0) = cv::Vec3b(0, 0, 255); // red
    bgr8.at<cv::Vec3b>(0, 1) = cv::Vec3b(0, 255, 0); // green
    bgr8.at<cv::Vec3b>(0, 2) = cv::Vec3b(255, 0, 0); // blue
    const std::string png = dir.file("rgb_order.png");
    ASSERT_TRUE(cv::imwrite(png, bgr8));
    const cv::Mat from_png = lumis::readLinearImage(png).rgb;
    EXPECT_EQ(rgbAt(from_png, 0, 0), cv::Vec3f(1.0f, 0.0f, 0.0f));
    EXPECT_EQ(rgbAt(from_png, 1, 0), cv::Vec3f(0.0f, 1.0f, 0.0f));
    EXPECT_EQ(rgbAt(from_png, 2, 0), cv::Vec3f(0.0f, 0.0f, 1.0f));

    cv::Mat bgr_f(1, 3, CV_32FC3, cv::Scalar(0, 0, 0));
    bgr_f.at<cv::Vec3f>(0, 0) = cv::Vec3f(0.0f, 0.0f, 7.0f); // red
    bgr_f.at<cv::Vec3f>(0, 2) = cv::Vec3f(7.0f, 0.0f, 0.0f); // blue
    const std::string exr = dir.file("rgb_order.exr");
    ASSERT_TRUE(cv::imwrite(exr, bgr_f));
    const cv::Mat from_exr = lumis::readLinearImage(exr).rgb;
    EXPECT_EQ(rgbAt(from_exr, 0, 0), cv::Vec3f(7.0f, 0.0f, 0.0f));
    EXPECT_EQ(rgbAt(from_exr, 2, 0), cv::Vec3f(0.0f, 0.0f, 7.0f));

    // And the other way: a red lumis pixel is red in the file.
    cv::Mat red(1, 1, CV_32FC3, cv::Scalar(1.0f, 0.0f, 0.0f)); // R, G, B
    const std::string red_png = dir.file("red.png");
    const std::string red_exr = dir.file("red.exr");
    lumis::writeLinearImage(red_png, red);
    lumis::writeLinearImage(red_exr, red);
    EXPECT_EQ(cv::imread(red_png, cv::IMREAD_UNCHANGED).at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 255));
    EXPECT_EQ(cv::imread(red_exr, cv::IMREAD_UNCHANGED).at<cv::Vec3f>(0, 0), cv::Vec3f(0.0f, 0.0f, 1.0f));
    EXPECT_EQ(rgbAt(lumis::readLinearImage(red_png).rgb, 0, 0), cv::Vec3f(1.0f, 0.0f, 0.0f));
    EXPECT_EQ(rgbAt(lumis::readLinearImage(red_exr).rgb, 0, 0), cv::Vec3f(1.0f, 0.0f, 0.0f));
}

TEST_F(ImageIo, GrayscalePngBecomesThreeEqualChannels)
{
    const std::string p8 = dir.file("gray8.png");
    const std::string p16 = dir.file("gray16.png");
    ASSERT_TRUE(cv::imwrite(p8, cv::Mat(4, 8, CV_8UC1, cv::Scalar(128))));
    ASSERT_TRUE(cv::imwrite(p16, cv::Mat(4, 8, CV_16UC1, cv::Scalar(65535))));

    const lumis::LinearImage g8 = lumis::readLinearImage(p8);
    ASSERT_EQ(g8.rgb.type(), CV_32FC3);
    EXPECT_FALSE(g8.high_dynamic_range);
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(rgbAt(g8.rgb, 3, 2)[c], 0.2158605f, 1e-6f);

    const lumis::LinearImage g16 = lumis::readLinearImage(p16);
    ASSERT_EQ(g16.rgb.type(), CV_32FC3);
    EXPECT_EQ(rgbAt(g16.rgb, 7, 3), cv::Vec3f(1.0f, 1.0f, 1.0f));
}

TEST_F(ImageIo, RgbaPngDropsAlpha)
{
    const std::string p8 = dir.file("rgba8.png");
    const std::string p16 = dir.file("rgba16.png");
    ASSERT_TRUE(cv::imwrite(p8, cv::Mat(4, 8, CV_8UC4, cv::Scalar(0, 128, 255, 7))));      // B G R A
    ASSERT_TRUE(cv::imwrite(p16, cv::Mat(4, 8, CV_16UC4, cv::Scalar(65535, 0, 0, 100)))); // blue

    const lumis::LinearImage a8 = lumis::readLinearImage(p8);
    ASSERT_EQ(a8.rgb.type(), CV_32FC3);
    const cv::Vec3f v = rgbAt(a8.rgb, 5, 1);
    EXPECT_EQ(v[0], 1.0f);
    EXPECT_NEAR(v[1], 0.2158605f, 1e-6f);
    EXPECT_EQ(v[2], 0.0f);

    const lumis::LinearImage a16 = lumis::readLinearImage(p16);
    ASSERT_EQ(a16.rgb.type(), CV_32FC3);
    EXPECT_EQ(rgbAt(a16.rgb, 0, 0), cv::Vec3f(0.0f, 0.0f, 1.0f));
}

TEST_F(ImageIo, GrayAlphaPngBecomesThreeEqualChannels)
{
    const std::string path = dir.file("gray_alpha.png");
    writeBytes(path, grayAlphaPng(8, 4, 128, 50));
    const lumis::LinearImage img = lumis::readLinearImage(path);
    ASSERT_EQ(img.rgb.type(), CV_32FC3);
    ASSERT_EQ(img.rgb.size(), cv::Size(8, 4));
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(rgbAt(img.rgb, 2, 3)[c], 0.2158605f, 1e-6f);
}

TEST_F(ImageIo, JpegIsLowDynamicRange)
{
    const std::string path = dir.file("grey.jpg");
    lumis::writeLinearImage(path, cv::Mat(8, 16, CV_32FC3, cv::Scalar(0.2158605f, 0.2158605f, 0.2158605f)));
    const lumis::LinearImage img = lumis::readLinearImage(path);
    EXPECT_FALSE(img.high_dynamic_range);
    EXPECT_NEAR(rgbAt(img.rgb, 4, 4)[1], 0.2158605f, 0.01f);
}

// --- Panoramas and clip levels ---------------------------------------------------------------

TEST_F(ImageIo, LoadPanoramaClipLevelFollowsTheSource)
{
    const cv::Mat img = makePattern(16, 8, 0.0f, 4.0f, 5);
    const std::string png8 = dir.file("pano8.png");
    const std::string png16 = dir.file("pano16.png");
    const std::string exr = dir.file("pano.exr");
    const std::string hdr = dir.file("pano.hdr");
    lumis::writeLinearImage(png8, img);
    lumis::writeLinearImage(png16, img, true);
    lumis::writeLinearImage(exr, img);
    lumis::writeLinearImage(hdr, img);

    for (const std::string& ldr : {png8, png16}) {
        const lumis::Panorama p = lumis::loadPanorama(ldr);
        EXPECT_EQ(p.clip_level, 1.0f) << ldr;
        EXPECT_TRUE(p.isLowDynamicRange()) << ldr;
        EXPECT_EQ(p.source, ldr);
        EXPECT_EQ(p.width(), 16);
        EXPECT_EQ(p.height(), 8);
        EXPECT_EQ(p.rgb.type(), CV_32FC3);
    }
    for (const std::string& hdr_path : {exr, hdr}) {
        const lumis::Panorama p = lumis::loadPanorama(hdr_path);
        EXPECT_EQ(p.clip_level, std::numeric_limits<float>::infinity()) << hdr_path;
        EXPECT_FALSE(p.isLowDynamicRange()) << hdr_path;
        EXPECT_EQ(p.width(), 16);
        EXPECT_EQ(p.height(), 8);
    }
}

TEST(MakePanorama, AcceptsTwoToOneFloatAndKeepsItsArguments)
{
    const lumis::Panorama p = lumis::makePanorama(cv::Mat(3, 6, CV_32FC3, cv::Scalar(1, 2, 3)), "mem", 2.5f);
    EXPECT_EQ(p.width(), 6);
    EXPECT_EQ(p.height(), 3);
    EXPECT_EQ(p.clip_level, 2.5f);
    EXPECT_EQ(p.source, "mem");
    EXPECT_TRUE(p.isLowDynamicRange());
    EXPECT_FALSE(lumis::makePanorama(cv::Mat(1, 2, CV_32FC3), "x").isLowDynamicRange());
}

TEST(MakePanorama, RejectsBadImagesWithClearMessages)
{
    expectErrorMentioning([] { lumis::makePanorama(cv::Mat(), "camera 0"); }, {"camera 0", "empty"});
    expectErrorMentioning([] { lumis::makePanorama(cv::Mat(4, 8, CV_8UC3), "eight_bit"); },
                          {"eight_bit", "CV_32FC3"});
    expectErrorMentioning([] { lumis::makePanorama(cv::Mat(4, 4, CV_32FC3), "square"); },
                          {"square", "4x4", "twice as wide"});
    expectErrorMentioning([] { lumis::makePanorama(cv::Mat(2, 8, CV_32FC3), "wide"); },
                          {"wide", "8x2", "twice as wide"});
    expectErrorMentioning([] { lumis::makePanorama(cv::Mat(4, 8, CV_32FC3), "neg", -1.0f); },
                          {"neg", "clip level"});
    expectErrorMentioning(
        [] { lumis::makePanorama(cv::Mat(4, 8, CV_32FC3), "nan", std::numeric_limits<float>::quiet_NaN()); },
        {"nan", "clip level"});
}

// --- Errors a user can act on ----------------------------------------------------------------

TEST_F(ImageIo, MissingFileNamesTheFile)
{
    const std::string path = dir.file("does_not_exist.exr");
    expectErrorMentioning([&] { lumis::readLinearImage(path); }, {path, "no such file"});
    expectErrorMentioning([&] { lumis::loadPanorama(path); }, {path, "no such file"});
}

TEST_F(ImageIo, EmptyFileNamesTheFile)
{
    const std::string path = dir.file("empty.png");
    writeBytes(path, {});
    ASSERT_TRUE(fs::exists(path));
    expectErrorMentioning([&] { lumis::readLinearImage(path); }, {path, "empty"});
    expectErrorMentioning([&] { lumis::loadPanorama(path); }, {path, "empty"});
}

TEST_F(ImageIo, DirectoryNamesTheDirectory)
{
    const std::string path = dir.file("a_folder.png");
    fs::create_directory(path);
    expectErrorMentioning([&] { lumis::readLinearImage(path); }, {path, "directory"});
    expectErrorMentioning([&] { lumis::loadPanorama(path); }, {path, "directory"});
}

TEST_F(ImageIo, CorruptFilesNameTheFileAndSaySo)
{
    std::mt19937 rng(6);
    std::vector<unsigned char> noise(4096);
    for (unsigned char& b : noise)
        b = static_cast<unsigned char>(rng() & 0xFFu);
    const std::string random_png = dir.file("random_bytes.png");
    const std::string random_exr = dir.file("random_bytes.exr");
    writeBytes(random_png, noise);
    writeBytes(random_exr, noise);

    // A valid PNG signature followed by garbage, and a real EXR cut short.
    std::vector<unsigned char> bad_png = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};
    bad_png.insert(bad_png.end(), noise.begin(), noise.begin() + 64);
    const std::string truncated_png = dir.file("bad_signature.png");
    writeBytes(truncated_png, bad_png);

    std::ifstream src(LUMIS_DATA_DIR "/panoramas/calib_markers.exr", std::ios::binary);
    std::vector<unsigned char> exr_head(3000);
    src.read(reinterpret_cast<char*>(exr_head.data()), static_cast<std::streamsize>(exr_head.size()));
    ASSERT_EQ(src.gcount(), 3000);
    const std::string truncated_exr = dir.file("truncated.exr");
    writeBytes(truncated_exr, exr_head);

    for (const std::string& path : {random_png, random_exr, truncated_png, truncated_exr}) {
        SCOPED_TRACE(path);
        expectErrorMentioning([&] { lumis::readLinearImage(path); }, {path, "corrupt"});
        expectErrorMentioning([&] { lumis::loadPanorama(path); }, {path, "corrupt"});
    }
}

TEST_F(ImageIo, NonTwoToOnePanoramaIsRejected)
{
    const std::string path = dir.file("not_two_to_one.png");
    lumis::writeLinearImage(path, cv::Mat(4, 6, CV_32FC3, cv::Scalar(0.5f, 0.5f, 0.5f)));
    EXPECT_NO_THROW(lumis::readLinearImage(path)); // a fine image, just not a panorama
    expectErrorMentioning([&] { lumis::loadPanorama(path); }, {path, "6x4", "twice as wide"});
}

TEST_F(ImageIo, WriteErrorsNameTheFile)
{
    const cv::Mat ok(4, 8, CV_32FC3, cv::Scalar(0.5f, 0.5f, 0.5f));
    const std::string png = dir.file("out.png");
    expectErrorMentioning([&] { lumis::writeLinearImage(png, cv::Mat()); }, {png, "CV_32FC3"});
    expectErrorMentioning([&] { lumis::writeLinearImage(png, cv::Mat(4, 8, CV_8UC3)); }, {png, "CV_32FC3"});
    const std::string no_folder = dir.file("no/such/folder/out.exr");
    expectErrorMentioning([&] { lumis::writeLinearImage(no_folder, ok); }, {no_folder});
    const std::string unknown = dir.file("out.unknown_extension");
    expectErrorMentioning([&] { lumis::writeLinearImage(unknown, ok); }, {unknown});
    EXPECT_FALSE(fs::exists(png));
}

// --- The real calibration panorama (Blender render, see data/README.shared.md) ---------------

TEST(ImageIoData, CalibMarkersExrIsAnHdrPanoramaWithMarkersWhereExpected)
{
    const std::string path = LUMIS_DATA_DIR "/panoramas/calib_markers.exr";
    const lumis::Panorama p = lumis::loadPanorama(path);
    EXPECT_EQ(p.width(), 1024);
    EXPECT_EQ(p.height(), 512);
    EXPECT_EQ(p.rgb.type(), CV_32FC3);
    EXPECT_FALSE(p.isLowDynamicRange());
    EXPECT_EQ(p.clip_level, std::numeric_limits<float>::infinity());
    double max_value = 0.0;
    cv::minMaxLoc(p.rgb.reshape(1), nullptr, &max_value);
    EXPECT_GT(max_value, 1.0) << "HDR markers have radiance 10";

    // Markers of 1° radius at known lumis directions (direction_lumis in the JSON): the pixel
    // there must have the marker's colour, which checks the mapping and the channel order at once.
    struct Marker {
        const char* label;
        glm::dvec3 direction;
        cv::Vec3f colour;
    };
    const std::array<Marker, 5> markers = {{
        {"red (image centre, +Y)", {0.0, 1.0, 0.0}, {1, 0, 0}},
        {"green (u = 0.25, -X)", {-1.0, 0.0, 0.0}, {0, 1, 0}},
        {"blue (u = 0.75, +X)", {1.0, 0.0, 0.0}, {0, 0, 1}},
        {"cyan (near the seam)", {0.17101, -0.969846, 0.173648}, {0, 1, 1}},
        {"yellow (az -45, el -30)", {-0.612372, 0.612372, -0.5}, {1, 1, 0}},
    }};
    for (const Marker& m : markers) {
        const glm::dvec2 uv = lumis::equirect::uvFromDirection(m.direction);
        const int i = std::min(p.width() - 1, static_cast<int>(uv.x * p.width()));
        const int j = std::min(p.height() - 1, static_cast<int>(uv.y * p.height()));
        const cv::Vec3f v = rgbAt(p.rgb, i, j);
        for (int c = 0; c < 3; ++c) {
            if (m.colour[c] > 0.0f)
                EXPECT_GT(v[c], 2.0f) << m.label << " channel " << c;
            else
                EXPECT_LT(v[c], 0.5f) << m.label << " channel " << c;
        }
    }

    const lumis::Panorama ldr = lumis::loadPanorama(LUMIS_DATA_DIR "/panoramas/calib_markers.png");
    EXPECT_EQ(ldr.width(), 1024);
    EXPECT_EQ(ldr.height(), 512);
    EXPECT_TRUE(ldr.isLowDynamicRange());
    EXPECT_EQ(ldr.clip_level, 1.0f);
}

} // namespace
