// The polarization mosaic: the super-pixel layout, the forward model, half-resolution round trips
// (exact), bilinear demosaicing (exact at the samples, within the bilinear error bound on smooth
// images, wrapping at the seam), 8-bit sRGB decoding, NaN containment, captures for computeStokes
// (2:1 kept), and the errors.
#include <lumis/core/error.hpp>
#include <lumis/core/image/color.hpp>
#include <lumis/core/polarization/mosaic.hpp>
#include "support/error_text.hpp"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <numbers>
#include <string>

namespace {

using lumis::DemosaicMode;
using lumis::MosaicImages;

using lumis::test::contains;
using lumis::test::errorOf;

MosaicImages randomImages(int w, int h, int type, int seed)
{
    cv::setRNGSeed(seed);
    MosaicImages images;
    for (cv::Mat& m : images) {
        m.create(h, w, type);
        cv::randu(m, cv::Scalar::all(0.0), cv::Scalar::all(4.0));
    }
    return images;
}

int countNaN(const cv::Mat& m)
{
    int n = 0;
    for (int y = 0; y < m.rows; ++y)
        for (int x = 0; x < m.cols; ++x)
            n += std::isnan(m.at<float>(y, x));
    return n;
}

TEST(Mosaic, SuperPixelLayout)
{
    EXPECT_EQ(lumis::mosaicAngleDeg(0, 0), 90.0);
    EXPECT_EQ(lumis::mosaicAngleDeg(1, 0), 45.0);
    EXPECT_EQ(lumis::mosaicAngleDeg(0, 1), 135.0);
    EXPECT_EQ(lumis::mosaicAngleDeg(1, 1), 0.0);
    EXPECT_EQ(lumis::mosaicAngleDeg(6, 4), 90.0);
    EXPECT_EQ(lumis::mosaicAngleDeg(-1, -1), 0.0);
    for (int a = 0; a < 4; ++a) {
        const lumis::MosaicOffset o = lumis::mosaicOffset(a);
        EXPECT_EQ(lumis::mosaicAngleDeg(o.x, o.y), lumis::kMosaicAnglesDeg[static_cast<std::size_t>(a)]);
    }
    EXPECT_TRUE(contains(errorOf([] { lumis::mosaicOffset(4); }), "angle index 4"));
}

TEST(Mosaic, ForwardModelSamplesEachAngleAtItsPixels)
{
    MosaicImages images;
    for (std::size_t a = 0; a < 4; ++a)
        images[a] = cv::Mat(6, 8, CV_32FC1, cv::Scalar(lumis::kMosaicAnglesDeg[a] + 1.0));
    const cv::Mat mosaic = lumis::makeMosaic(images);
    ASSERT_EQ(mosaic.type(), CV_32FC1);
    for (int y = 0; y < 6; ++y)
        for (int x = 0; x < 8; ++x)
            EXPECT_EQ(mosaic.at<float>(y, x), lumis::mosaicAngleDeg(x, y) + 1.0) << x << "," << y;
}

TEST(Mosaic, HalfResolutionRoundTripIsExact)
{
    for (int type : {CV_32FC1, CV_32FC3}) {
        // Four W×W/2 panoramas, each value repeated over its super-pixel: a 2W×W mosaic.
        const int w = 64;
        const MosaicImages half = randomImages(w, w / 2, type, 1);
        MosaicImages full;
        for (std::size_t a = 0; a < 4; ++a)
            cv::resize(half[a], full[a], cv::Size(2 * w, w), 0, 0, cv::INTER_NEAREST);
        const cv::Mat mosaic = lumis::makeMosaic(full);
        ASSERT_EQ(mosaic.size(), cv::Size(2 * w, w));
        const MosaicImages out = lumis::demosaicPolarization(mosaic, DemosaicMode::HalfResolution);
        for (std::size_t a = 0; a < 4; ++a) {
            ASSERT_EQ(out[a].size(), cv::Size(w, w / 2)); // still 2:1
            ASSERT_EQ(out[a].type(), type);
            EXPECT_EQ(cv::norm(out[a], half[a], cv::NORM_INF), 0.0) << a;
        }
    }
}

TEST(Mosaic, HalfResolutionTakesEachSuperPixelsOwnSample)
{
    const MosaicImages full = randomImages(16, 8, CV_32FC3, 2);
    const MosaicImages out = lumis::demosaicPolarization(lumis::makeMosaic(full), DemosaicMode::HalfResolution);
    for (int a = 0; a < 4; ++a) {
        const lumis::MosaicOffset o = lumis::mosaicOffset(a);
        const std::size_t as = static_cast<std::size_t>(a);
        for (int j = 0; j < 4; ++j)
            for (int i = 0; i < 8; ++i)
                EXPECT_EQ(out[as].at<cv::Vec3f>(j, i), full[as].at<cv::Vec3f>(2 * j + o.y, 2 * i + o.x));
    }
}

TEST(Mosaic, BilinearIsExactAtTheSamples)
{
    const MosaicImages full = randomImages(32, 16, CV_32FC3, 3);
    const MosaicImages out = lumis::demosaicPolarization(lumis::makeMosaic(full), DemosaicMode::Bilinear);
    for (std::size_t a = 0; a < 4; ++a) {
        ASSERT_EQ(out[a].size(), full[a].size());
        for (int y = 0; y < 16; ++y)
            for (int x = 0; x < 32; ++x)
                if (lumis::mosaicAngleDeg(x, y) == lumis::kMosaicAnglesDeg[a]) {
                    EXPECT_EQ(out[a].at<cv::Vec3f>(y, x), full[a].at<cv::Vec3f>(y, x));
                }
    }
}

TEST(Mosaic, BilinearOnSmoothImagesIsWithinTheInterpolationBound)
{
    // f = 1 + b sin(2π m x / W + φ) cos(π (y + ½) / H): periodic across the seam, flat at the poles.
    // Inside, bilinear interpolation over a spacing of 2 pixels errs by at most
    // (2²/8)(max|f_xx| + max|f_yy|). In the first and last rows, two of the angles have no sample
    // row beyond and take the row inside (mirrored): ½ max|f_xx| + max|f_y| over that one pixel.
    const int w = 256, h = 128;
    const double b = 0.3, kx = 2.0 * std::numbers::pi * 3.0 / w, ky = std::numbers::pi / h;
    const double bound = 0.5 * (b * kx * kx + b * ky * ky);
    const double edge_bound = 0.5 * b * kx * kx + b * ky * std::sin(1.5 * ky);
    MosaicImages truth;
    for (std::size_t a = 0; a < 4; ++a) {
        truth[a].create(h, w, CV_32FC1);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                truth[a].at<float>(y, x) = static_cast<float>(1.0 + b * std::sin(kx * x + 0.7 * static_cast<double>(a)) *
                                                                        std::cos(ky * (y + 0.5)));
    }
    const MosaicImages out = lumis::demosaicPolarization(lumis::makeMosaic(truth), DemosaicMode::Bilinear);
    const cv::Range inside(1, h - 1);
    for (std::size_t a = 0; a < 4; ++a) {
        const double err = cv::norm(out[a].rowRange(inside), truth[a].rowRange(inside), cv::NORM_INF);
        EXPECT_LE(err, bound + 1e-6) << a;
        EXPECT_GT(err, 0.5 * bound) << a; // it is interpolating, not copying
        EXPECT_LE(cv::norm(out[a], truth[a], cv::NORM_INF), edge_bound + 1e-6) << a;
    }
    EXPECT_LT(bound, 1e-3);      // within 10⁻³ of a unit-level image with 85-pixel waves
    EXPECT_LT(edge_bound, 1.1e-3);
}

TEST(Mosaic, BilinearWrapsAtTheSeam)
{
    // Only the 45° samples of the last column are lit. Pixel (0, 0) lies between the 45° samples at
    // columns W−1 (across the seam) and 1.
    cv::Mat mosaic(4, 8, CV_32FC1, cv::Scalar(0.0));
    mosaic.at<float>(0, 7) = 1.0f;
    mosaic.at<float>(2, 7) = 1.0f;
    EXPECT_EQ(lumis::demosaicPolarization(mosaic, DemosaicMode::Bilinear)[1].at<float>(0, 0), 0.5f);
    EXPECT_EQ(lumis::demosaicPolarization(mosaic, DemosaicMode::Bilinear, false)[1].at<float>(0, 0), 0.0f);
    // Rows are mirrored at the poles: row 3 lies below the last 45° row (2) and takes it whole.
    EXPECT_EQ(lumis::demosaicPolarization(mosaic, DemosaicMode::Bilinear)[1].at<float>(3, 7), 1.0f);
}

TEST(Mosaic, EightBitIsDecodedFromSrgbBeforeInterpolating)
{
    cv::Mat mosaic(4, 8, CV_8UC3, cv::Scalar::all(0));
    mosaic.at<cv::Vec3b>(0, 1) = {255, 128, 64}; // a 45° sample
    mosaic.at<cv::Vec3b>(0, 3) = {255, 255, 255};
    const MosaicImages half = lumis::demosaicPolarization(mosaic, DemosaicMode::HalfResolution);
    ASSERT_EQ(half[1].type(), CV_32FC3);
    EXPECT_FLOAT_EQ(half[1].at<cv::Vec3f>(0, 0)[0], 1.0f);
    EXPECT_FLOAT_EQ(half[1].at<cv::Vec3f>(0, 0)[1], lumis::color::srgbToLinear(128.0f / 255.0f));
    EXPECT_FLOAT_EQ(half[1].at<cv::Vec3f>(0, 0)[2], lumis::color::srgbToLinear(64.0f / 255.0f));
    const MosaicImages full = lumis::demosaicPolarization(mosaic, DemosaicMode::Bilinear);
    // Between the 45° samples at columns 1 and 3: the mean of the linear values, not of the codes.
    EXPECT_FLOAT_EQ(full[1].at<cv::Vec3f>(0, 2)[1], 0.5f * (lumis::color::srgbToLinear(128.0f / 255.0f) + 1.0f));
    cv::Mat grey(2, 4, CV_8UC1, cv::Scalar(188));
    EXPECT_FLOAT_EQ(lumis::demosaicPolarization(grey, DemosaicMode::Bilinear)[3].at<float>(1, 2),
                    lumis::color::srgbToLinear(188.0f / 255.0f));
}

TEST(Mosaic, NaNStaysWithItsAngleAndNeighbours)
{
    cv::Mat mosaic(16, 32, CV_32FC1, cv::Scalar(0.5));
    mosaic.at<float>(6, 9) = NAN; // a 45° sample (x odd, y even)
    const MosaicImages full = lumis::demosaicPolarization(mosaic, DemosaicMode::Bilinear);
    const MosaicImages half = lumis::demosaicPolarization(mosaic, DemosaicMode::HalfResolution);
    for (std::size_t a = 0; a < 4; ++a) {
        const int expected_full = a == 1 ? 9 : 0; // the 3×3 pixels that interpolate from it
        EXPECT_EQ(countNaN(full[a]), expected_full) << a;
        EXPECT_EQ(countNaN(half[a]), a == 1 ? 1 : 0) << a;
    }
    EXPECT_TRUE(std::isnan(half[1].at<float>(3, 4)));
}

TEST(Mosaic, CapturesForTheStokesFit)
{
    // A fully polarized scene at 30° through the mosaic, one value per super-pixel: the half-
    // resolution captures give the Stokes vector exactly (the closed form).
    const int w = 32;
    MosaicImages full;
    for (std::size_t a = 0; a < 4; ++a) {
        const double gain = 0.5 * (1.0 + std::cos(2.0 * (lumis::kMosaicAnglesDeg[a] - 30.0) * std::numbers::pi / 180.0));
        full[a] = cv::Mat(w, 2 * w, CV_32FC1, cv::Scalar(2.0 * gain));
    }
    const std::vector<lumis::PolarizedCapture> caps =
        lumis::demosaicToCaptures(lumis::makeMosaic(full), DemosaicMode::HalfResolution, "mono.pfm");
    ASSERT_EQ(caps.size(), 4u);
    for (std::size_t a = 0; a < 4; ++a) {
        EXPECT_EQ(caps[a].analyser_deg, lumis::kMosaicAnglesDeg[a]);
        EXPECT_EQ(caps[a].image.width(), w);
        EXPECT_EQ(caps[a].image.height(), w / 2);
        EXPECT_EQ(caps[a].image.rgb.type(), CV_32FC3); // grey replicated
        EXPECT_FALSE(caps[a].image.isLowDynamicRange());
    }
    EXPECT_EQ(caps[1].image.source, "mono.pfm (analyser 45°)");
    const lumis::StokesImage s = lumis::computeStokes(caps);
    EXPECT_NEAR(s.dolp(5, 5), 1.0, 1e-6);
    EXPECT_NEAR(s.aolpDeg(5, 5), 30.0, 1e-4);
    EXPECT_NEAR(s.s0.at<cv::Vec3f>(5, 5)[1], 2.0f, 1e-6);

    cv::Mat ldr(8, 16, CV_8UC3, cv::Scalar::all(255));
    const std::vector<lumis::PolarizedCapture> ldr_caps = lumis::demosaicToCaptures(ldr, DemosaicMode::Bilinear, "cam.png");
    EXPECT_EQ(ldr_caps[0].image.clip_level, 1.0f);
    EXPECT_EQ(lumis::computeStokes(ldr_caps).saturated.at<uchar>(3, 3), 255);
    const std::string square = errorOf([] {
        lumis::demosaicToCaptures(cv::Mat(8, 8, CV_32FC3, cv::Scalar::all(1.0)), DemosaicMode::HalfResolution, "sq.exr");
    });
    EXPECT_TRUE(contains(square, "sq.exr (analyser 0°)")) << square;
    EXPECT_TRUE(contains(square, "twice as wide")) << square;
}

TEST(Mosaic, ReusesBuffers)
{
    const cv::Mat mosaic = lumis::makeMosaic(randomImages(16, 8, CV_32FC3, 4));
    MosaicImages out;
    lumis::demosaicPolarization(mosaic, DemosaicMode::Bilinear, out);
    const uchar* data = out[2].data;
    lumis::demosaicPolarization(mosaic, DemosaicMode::Bilinear, out);
    EXPECT_EQ(out[2].data, data);
}

TEST(Mosaic, Errors)
{
    EXPECT_TRUE(contains(errorOf([] { lumis::demosaicPolarization(cv::Mat(), DemosaicMode::Bilinear); }), "is empty"));
    const std::string odd_w = errorOf([] { lumis::demosaicPolarization(cv::Mat(4, 7, CV_32FC1), DemosaicMode::Bilinear); });
    EXPECT_TRUE(contains(odd_w, "is 7x4: width and height must be even")) << odd_w;
    EXPECT_TRUE(contains(errorOf([] { lumis::demosaicPolarization(cv::Mat(3, 8, CV_32FC3), DemosaicMode::HalfResolution); }),
                         "is 8x3"));
    const std::string type = errorOf([] { lumis::demosaicPolarization(cv::Mat(4, 8, CV_16UC3), DemosaicMode::Bilinear); });
    EXPECT_TRUE(contains(type, "CV_16UC3")) << type;

    MosaicImages images = randomImages(8, 4, CV_32FC3, 5);
    MosaicImages sizes = images;
    sizes[2] = cv::Mat(4, 6, CV_32FC3);
    const std::string size = errorOf([&] { lumis::makeMosaic(sizes); });
    EXPECT_TRUE(contains(size, "mosaic input 2 (90°) is 6x4 CV_32FC3 but mosaic input 0 (0°) is 8x4")) << size;
    MosaicImages types = images;
    types[3] = cv::Mat(4, 8, CV_32FC1);
    EXPECT_TRUE(contains(errorOf([&] { lumis::makeMosaic(types); }), "mosaic input 3 (135°) is 8x4 CV_32FC1"));
    MosaicImages bytes = images;
    bytes[1] = cv::Mat(4, 8, CV_8UC3);
    EXPECT_TRUE(contains(errorOf([&] { lumis::makeMosaic(bytes); }), "input 1 (45°) has type CV_8UC3"));
    MosaicImages empty = images;
    empty[0] = cv::Mat();
    EXPECT_TRUE(contains(errorOf([&] { lumis::makeMosaic(empty); }), "input 0 (0°) is empty"));
    const std::string odd = errorOf([] { lumis::makeMosaic(randomImages(7, 4, CV_32FC1, 6)); });
    EXPECT_TRUE(contains(odd, "7x4: width and height must be even")) << odd;
}

} // namespace
