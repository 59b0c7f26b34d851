// Reading images: the sRGB decode of 8- and 16-bit files, colour helpers, RGB channel order in
// memory, and gray, gray + alpha, RGBA and JPEG files all becoming three linear channels.
#include <lumis/core/image/color.hpp>
#include <lumis/core/image/image_io.hpp>
#include "support/image_test_files.hpp"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace {

using namespace lumis::test;

// The IEC 61966-2-1 decode in double precision, the reference for the float tables.
double srgbDecodeReference(double c)
{
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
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

} // namespace
