// Differential rendering on the CPU: the closed-form cases of the composite.
#include <lumis/core/composite/differential_composite.hpp>
#include <lumis/core/error.hpp>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

namespace {

cv::Mat noise(int seed, float scale)
{
    cv::Mat m(48, 64, CV_32FC3);
    cv::theRNG().state = static_cast<std::uint64_t>(seed);
    cv::randu(m, cv::Scalar::all(0.0), cv::Scalar::all(scale));
    return m;
}

TEST(DifferentialComposite, WithoutVirtualObjectsTheCompositeIsTheCameraFrameExactly)
{
    const cv::Mat camera = noise(1, 1.0f), real = noise(2, 3.0f);
    const cv::Mat out = lumis::differentialComposite(camera, real, real, cv::Mat::zeros(camera.size(), CV_8UC1));
    EXPECT_EQ(cv::norm(out, camera, cv::NORM_INF), 0.0);
}

TEST(DifferentialComposite, RealPixelsChangeByWhatTheVirtualObjectsChange)
{
    const cv::Mat camera = noise(3, 1.0f), real = noise(4, 2.0f);
    cv::Mat with_virtual = real.clone();
    with_virtual(cv::Rect(10, 10, 20, 10)) *= 0.5; // a shadow the virtual object casts
    cv::Mat mask = cv::Mat::zeros(camera.size(), CV_8UC1);
    mask(cv::Rect(40, 20, 8, 8)).setTo(255); // the object itself
    with_virtual(cv::Rect(40, 20, 8, 8)).setTo(cv::Scalar(0.3, 0.2, 0.1));
    const cv::Mat out = lumis::differentialComposite(camera, with_virtual, real, mask);
    const cv::Vec3f shadowed = out.at<cv::Vec3f>(12, 15);
    const cv::Vec3f expected = camera.at<cv::Vec3f>(12, 15) - 0.5f * real.at<cv::Vec3f>(12, 15);
    for (int k = 0; k < 3; ++k)
        EXPECT_FLOAT_EQ(shadowed[k], std::max(0.0f, expected[k]));
    EXPECT_EQ(out.at<cv::Vec3f>(22, 42), cv::Vec3f(0.3f, 0.2f, 0.1f)); // object pixels: the render
    EXPECT_EQ(out.at<cv::Vec3f>(40, 60), camera.at<cv::Vec3f>(40, 60)); // untouched pixels
}

TEST(DifferentialComposite, CoverageBlendsEdgesAndBadInputIsAnError)
{
    const cv::Mat camera(4, 4, CV_32FC3, cv::Scalar::all(1.0)), real(4, 4, CV_32FC3, cv::Scalar::all(0.5));
    const cv::Mat with_virtual(4, 4, CV_32FC3, cv::Scalar::all(0.1));
    const cv::Mat coverage(4, 4, CV_32FC1, cv::Scalar(0.25));
    const cv::Mat out = lumis::differentialComposite(camera, with_virtual, real, coverage);
    EXPECT_FLOAT_EQ(out.at<cv::Vec3f>(1, 1)[0], 0.25f * 0.1f + 0.75f * (1.0f + 0.1f - 0.5f));
    EXPECT_THROW(lumis::differentialComposite(camera, with_virtual, real, cv::Mat(3, 4, CV_8UC1)), lumis::Error);
    EXPECT_THROW(lumis::differentialComposite(cv::Mat(4, 4, CV_8UC3), with_virtual, real, coverage), lumis::Error);
}

} // namespace
