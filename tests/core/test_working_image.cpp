// The block-averaged working copy every estimator starts from: it must keep the map's flux
// (solid-angle-weighted means, exact near the poles), keep the brightest pixel of each block,
// and drop and count NaN/Inf pixels.
#include <lumis/core/image/detail/working_image.hpp>
#include <lumis/core/sphere/equirect.hpp>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include <cmath>
#include <limits>

namespace {

double flux(const cv::Mat& rgb, int channel)
{
    double sum = 0.0;
    for (int j = 0; j < rgb.rows; ++j) {
        double row = 0.0;
        for (int i = 0; i < rgb.cols; ++i)
            row += rgb.at<cv::Vec3f>(j, i)[channel];
        sum += row * lumis::equirect::pixelSolidAngle(j, rgb.cols, rgb.rows);
    }
    return sum;
}

TEST(WorkingImage, ScaleDividesTheHeight)
{
    EXPECT_EQ(lumis::workingScale(2048, 1024, 0), 1);
    EXPECT_EQ(lumis::workingScale(2048, 1024, 1024), 2);
    EXPECT_EQ(lumis::workingScale(2048, 1024, 300), 8); // 7 does not divide 1024
    EXPECT_EQ(lumis::workingScale(3840, 1920, 1024), 4);
    EXPECT_EQ(lumis::workingScale(1000, 500, 4000), 1);
}

TEST(WorkingImage, KeepsTheFluxAndThePeaks)
{
    cv::Mat rgb(512, 1024, CV_32FC3);
    cv::randu(rgb, cv::Scalar::all(0.0), cv::Scalar::all(1.0));
    rgb.at<cv::Vec3f>(0, 17) = {5000.0f, 0.0f, 0.0f};   // a tiny light on the top row
    rgb.at<cv::Vec3f>(511, 700) = {0.0f, 3000.0f, 0.0f}; // and one on the bottom row
    for (const int scale : {1, 2, 4, 8, 16}) {
        lumis::WorkingImage w;
        lumis::buildWorkingImage(rgb, scale, w);
        ASSERT_EQ(w.mean_rgb.cols, 1024 / scale);
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(flux(w.mean_rgb, c) / flux(rgb, c), 1.0, 1e-5) << "scale " << scale << " channel " << c;
        // The block holding the light keeps its luminance as its peak.
        EXPECT_NEAR(w.peak_luminance.at<float>(0, 17 / scale), 0.2126f * 5000.0f, 1.0f);
        EXPECT_NEAR(w.peak_luminance.at<float>(511 / scale, 700 / scale), 0.7152f * 3000.0f, 1.0f);
        EXPECT_EQ(w.nonfinite, 0);
    }
}

TEST(WorkingImage, DropsAndCountsNonFinitePixels)
{
    cv::Mat rgb(64, 128, CV_32FC3, cv::Scalar::all(2.0));
    rgb.at<cv::Vec3f>(3, 5) = {std::numeric_limits<float>::quiet_NaN(), 1.0f, 1.0f};
    rgb.at<cv::Vec3f>(40, 100) = {1.0f, std::numeric_limits<float>::infinity(), 1.0f};
    rgb.at<cv::Vec3f>(41, 100) = {1.0f, 1.0f, -std::numeric_limits<float>::infinity()};
    for (const int scale : {1, 4}) {
        lumis::WorkingImage w;
        lumis::buildWorkingImage(rgb, scale, w);
        EXPECT_EQ(w.nonfinite, 3);
        EXPECT_TRUE(cv::checkRange(w.mean_rgb));
        EXPECT_TRUE(cv::checkRange(w.peak_luminance));
        if (scale == 4) { // the block of the bad pixel averages its 15 good ones
            EXPECT_NEAR(w.mean_rgb.at<cv::Vec3f>(0, 1)[0], 2.0f, 1e-5f);
        }
    }
}

} // namespace
