// Writing linear images and reading them back: EXR and HDR keep HDR values, 8- and 16-bit PNG
// round trips within half a code step, and what an LDR write does to out-of-range values and NaN.
#include <lumis/core/image/image_io.hpp>
#include "support/image_test_files.hpp"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <array>
#include <cstddef>
#include <limits>
#include <string>

namespace {

using namespace lumis::test;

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

} // namespace
