// computeStokes: the 0/45/90/135 closed form, round trips from known S0/DoLP/AoLP (DoLP 0 and 1,
// AoLP at the 0/180 wrap) at 4, 3 and 6 angles, the residual variance and the noise gains against
// the added noise, NaN/Inf and saturation, buffer reuse, threads, and every error.
#include <lumis/core/error.hpp>
#include <lumis/core/image/color.hpp>
#include <lumis/core/polarization/stokes.hpp>
#include "support/error_text.hpp"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>

#include <cmath>
#include <numbers>
#include <random>
#include <string>

namespace {

using lumis::PolarizedCapture;

double rad(double deg) { return deg * std::numbers::pi / 180.0; }

using lumis::test::contains;
using lumis::test::errorOf;

// Known polarization per pixel; every channel shares the DoLP and AoLP.
struct Truth {
    cv::Mat s0;         // CV_32FC3
    cv::Mat dolp, aolp; // CV_64F, degrees
};

Truth makeTruth(int w, std::uint32_t seed)
{
    const int h = w / 2;
    Truth t{cv::Mat(h, w, CV_32FC3), cv::Mat(h, w, CV_64F), cv::Mat(h, w, CV_64F)};
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const int k = (x + y * w) % 7;
            t.s0.at<cv::Vec3f>(y, x) = {static_cast<float>(0.01 + 10 * u(rng)), static_cast<float>(0.01 + 10 * u(rng)),
                                        static_cast<float>(0.01 + 10 * u(rng))};
            t.dolp.at<double>(y, x) = k == 0 ? 0.0 : (k == 1 || k == 2 ? 1.0 : u(rng));
            t.aolp.at<double>(y, x) = k == 2 ? 179.9995 : (k == 3 ? 0.0004 : (k == 4 ? 90.0 : 180.0 * u(rng)));
        }
    return t;
}

std::vector<PolarizedCapture> capture(const Truth& t, const std::vector<double>& angles, double sigma = 0.0,
                                      std::uint32_t seed = 1)
{
    std::mt19937 rng(seed);
    std::normal_distribution<double> noise(0.0, 1.0);
    std::vector<PolarizedCapture> out;
    for (double a : angles) {
        cv::Mat img(t.s0.size(), CV_32FC3);
        for (int y = 0; y < img.rows; ++y)
            for (int x = 0; x < img.cols; ++x) {
                const double gain = 0.5 * (1.0 + t.dolp.at<double>(y, x) * std::cos(2.0 * rad(a - t.aolp.at<double>(y, x))));
                for (int c = 0; c < 3; ++c)
                    img.at<cv::Vec3f>(y, x)[c] =
                        static_cast<float>(gain * t.s0.at<cv::Vec3f>(y, x)[c] + (sigma > 0.0 ? sigma * noise(rng) : 0.0));
            }
        out.push_back({a, lumis::makePanorama(img, "capture at " + std::to_string(a))});
    }
    return out;
}

float luma(const cv::Vec3f& c) { return lumis::color::luminance(c[0], c[1], c[2]); }

TEST(Stokes, FourAnglesReduceToTheClosedForm)
{
    const lumis::StokesLeastSquares fit = lumis::stokesLeastSquares({0.0, 45.0, 90.0, 135.0});
    EXPECT_EQ(fit.pinv[0], (std::vector<double>{0.5, 0.5, 0.5, 0.5}));
    EXPECT_EQ(fit.pinv[1], (std::vector<double>{1.0, 0.0, -1.0, 0.0}));
    EXPECT_EQ(fit.pinv[2], (std::vector<double>{0.0, 1.0, 0.0, -1.0}));
    EXPECT_EQ(fit.noise_gain, (std::array<double, 3>{1.0, 2.0, 2.0}));

    // Any four images, physical or not; 34 wide so that the last two pixels of each row take the
    // scalar path after the SIMD one.
    std::vector<PolarizedCapture> caps;
    for (int k = 0; k < 4; ++k) {
        cv::Mat img(17, 34, CV_32FC3);
        cv::randu(img, cv::Scalar::all(-1.0), cv::Scalar::all(5.0));
        caps.push_back({45.0 * k, lumis::makePanorama(img, "random")});
    }
    const lumis::StokesImage s = lumis::computeStokes(caps);
    for (int y = 0; y < 17; ++y)
        for (int x = 0; x < 34; ++x) {
            const cv::Vec3f i0 = caps[0].image.rgb.at<cv::Vec3f>(y, x), i45 = caps[1].image.rgb.at<cv::Vec3f>(y, x),
                            i90 = caps[2].image.rgb.at<cv::Vec3f>(y, x), i135 = caps[3].image.rgb.at<cv::Vec3f>(y, x);
            for (int c = 0; c < 3; ++c)
                EXPECT_EQ(s.s0.at<cv::Vec3f>(y, x)[c], (i0[c] + i45[c] + i90[c] + i135[c]) / 2.0f);
            EXPECT_FLOAT_EQ(s.s1.at<float>(y, x), luma(i0) - luma(i90));
            EXPECT_FLOAT_EQ(s.s2.at<float>(y, x), luma(i45) - luma(i135));
        }
}

TEST(Stokes, NoiseGainsOfThreeEquallySpacedAngles)
{
    const lumis::StokesLeastSquares fit = lumis::stokesLeastSquares({0.0, 60.0, 120.0});
    EXPECT_NEAR(fit.noise_gain[0], 4.0 / 3.0, 1e-12);
    EXPECT_NEAR(fit.noise_gain[1], 8.0 / 3.0, 1e-12);
    EXPECT_NEAR(fit.noise_gain[2], 8.0 / 3.0, 1e-12);
    for (double p : fit.pinv[0])
        EXPECT_NEAR(p, 2.0 / 3.0, 1e-12); // S0 = (2/3) Σ I_k
}

void expectRoundTrip(const std::vector<double>& angles)
{
    const Truth t = makeTruth(66, 11); // 66 = 16·4 + 2: SIMD and scalar pixels
    const lumis::StokesImage s = lumis::computeStokes(capture(t, angles));
    EXPECT_EQ(s.angles, static_cast<int>(angles.size()));
    EXPECT_EQ(s.analyser_deg, angles);
    EXPECT_EQ(s.residual_var.empty(), angles.size() < 4);
    int wraps = 0;
    for (int y = 0; y < t.s0.rows; ++y)
        for (int x = 0; x < t.s0.cols; ++x) {
            const cv::Vec3f s0 = t.s0.at<cv::Vec3f>(y, x);
            const double p = t.dolp.at<double>(y, x), aolp = t.aolp.at<double>(y, x), y0 = luma(s0);
            for (int c = 0; c < 3; ++c)
                EXPECT_NEAR(s.s0.at<cv::Vec3f>(y, x)[c], s0[c], 2e-6 * s0[c] + 1e-6);
            EXPECT_NEAR(s.s1.at<float>(y, x), y0 * p * std::cos(2.0 * rad(aolp)), 2e-6 * y0);
            EXPECT_NEAR(s.s2.at<float>(y, x), y0 * p * std::sin(2.0 * rad(aolp)), 2e-6 * y0);
            EXPECT_NEAR(s.dolp(x, y), p, 3e-6);
            if (p > 0.0) {
                const double d = std::abs(s.aolpDeg(x, y) - aolp);
                EXPECT_LT(std::min(d, 180.0 - d), 3e-4 / p) << x << "," << y;
                EXPECT_GE(s.aolpDeg(x, y), 0.0);
                EXPECT_LT(s.aolpDeg(x, y), 180.0);
                wraps += aolp > 179.0 || aolp < 1.0;
            }
            if (!s.residual_var.empty()) {
                EXPECT_LT(s.residual_var.at<float>(y, x), 1e-10 * y0 * y0);
            }
            EXPECT_EQ(s.saturated.at<uchar>(y, x), 0);
        }
    EXPECT_GT(wraps, 100); // the wrap cases were there
}

TEST(Stokes, RoundTripAtFourAngles) { expectRoundTrip({0.0, 45.0, 90.0, 135.0}); }
TEST(Stokes, RoundTripAtThreeArbitraryAngles) { expectRoundTrip({10.0, 73.0, 141.0}); }
TEST(Stokes, RoundTripAtSixArbitraryAngles) { expectRoundTrip({-20.0, 5.0, 33.0, 87.5, 120.0, 370.0}); }

void expectNoiseEstimates(const std::vector<double>& angles)
{
    // Independent N(0, σ²) per channel and capture: the luminance carries σ² Σ w_c².
    const double sigma = 0.02;
    const double var_y = sigma * sigma * (lumis::color::kLumaR * lumis::color::kLumaR +
                                          lumis::color::kLumaG * lumis::color::kLumaG + lumis::color::kLumaB * lumis::color::kLumaB);
    const Truth t = makeTruth(512, 5);
    const lumis::StokesImage s = lumis::computeStokes(capture(t, angles, sigma, 9));
    const lumis::StokesLeastSquares fit = lumis::stokesLeastSquares(angles);
    double res = 0.0, e1 = 0.0, e2 = 0.0;
    const double count = static_cast<double>(t.s0.total());
    for (int y = 0; y < t.s0.rows; ++y)
        for (int x = 0; x < t.s0.cols; ++x) {
            const double y0 = luma(t.s0.at<cv::Vec3f>(y, x)), p = t.dolp.at<double>(y, x), a = rad(t.aolp.at<double>(y, x));
            res += s.residual_var.at<float>(y, x);
            e1 += std::pow(s.s1.at<float>(y, x) - y0 * p * std::cos(2.0 * a), 2);
            e2 += std::pow(s.s2.at<float>(y, x) - y0 * p * std::sin(2.0 * a), 2);
        }
    // 131 072 pixels: the means are within ~0.5 % (K − 3 = 1 dof) of their expectations.
    EXPECT_NEAR(res / count, var_y, 0.03 * var_y);
    EXPECT_NEAR(e1 / count, fit.noise_gain[1] * var_y, 0.03 * fit.noise_gain[1] * var_y);
    EXPECT_NEAR(e2 / count, fit.noise_gain[2] * var_y, 0.03 * fit.noise_gain[2] * var_y);
}

TEST(Stokes, ResidualVarianceEstimatesTheNoiseAtFourAngles) { expectNoiseEstimates({0.0, 45.0, 90.0, 135.0}); }
TEST(Stokes, ResidualVarianceEstimatesTheNoiseAtSixAngles) { expectNoiseEstimates({0.0, 30.0, 60.0, 90.0, 120.0, 150.0}); }

TEST(Stokes, NonFiniteInputGivesANaNPixel)
{
    const Truth t = makeTruth(34, 2);
    std::vector<PolarizedCapture> caps = capture(t, {0.0, 45.0, 90.0, 135.0});
    caps[1].image.rgb.at<cv::Vec3f>(2, 3)[1] = NAN;
    caps[3].image.rgb.at<cv::Vec3f>(5, 5)[0] = INFINITY;
    caps[0].image.rgb.at<cv::Vec3f>(1, 7)[2] = -INFINITY;
    caps[2].image.rgb.at<cv::Vec3f>(9, 33)[0] = NAN;      // in the scalar tail
    caps[1].image.rgb.at<cv::Vec3f>(10, 32)[2] = INFINITY; // in the scalar tail
    const lumis::StokesImage s = lumis::computeStokes(caps);
    for (const cv::Point p : {cv::Point(3, 2), cv::Point(5, 5), cv::Point(7, 1), cv::Point(33, 9), cv::Point(32, 10)}) {
        for (int c = 0; c < 3; ++c)
            EXPECT_TRUE(std::isnan(s.s0.at<cv::Vec3f>(p)[c])) << p;
        EXPECT_TRUE(std::isnan(s.s1.at<float>(p))) << p;
        EXPECT_TRUE(std::isnan(s.s2.at<float>(p))) << p;
        EXPECT_TRUE(std::isnan(s.residual_var.at<float>(p))) << p;
        EXPECT_TRUE(std::isnan(s.dolp(p.x, p.y)));
        EXPECT_TRUE(std::isnan(s.aolpDeg(p.x, p.y)));
    }
    EXPECT_EQ(s.saturated.at<uchar>(5, 5), 255); // +Inf is an overflow: clipped
    EXPECT_EQ(s.saturated.at<uchar>(10, 32), 255);
    EXPECT_EQ(s.saturated.at<uchar>(2, 3), 0); // NaN is not
    EXPECT_EQ(s.saturated.at<uchar>(9, 33), 0);
    int nan_pixels = 0;
    for (int y = 0; y < s.s1.rows; ++y)
        for (int x = 0; x < s.s1.cols; ++x)
            nan_pixels += std::isnan(s.s1.at<float>(y, x));
    EXPECT_EQ(nan_pixels, 5);
    EXPECT_NEAR(s.dolp(4, 2), t.dolp.at<double>(2, 4), 3e-6); // the neighbour is untouched
}

TEST(Stokes, SaturationUsesEachCapturesClipLevel)
{
    const Truth t = makeTruth(34, 3);
    std::vector<PolarizedCapture> caps = capture(t, {0.0, 60.0, 120.0, 30.0});
    for (PolarizedCapture& c : caps)
        c.image.clip_level = 100.0f;
    caps[2].image.clip_level = 0.5f;
    cv::Mat& c2 = caps[2].image.rgb;
    c2.setTo(cv::Scalar::all(0.25));
    c2.at<cv::Vec3f>(4, 9)[2] = 0.5f;   // reaches its clip level
    c2.at<cv::Vec3f>(6, 9)[0] = 0.499f; // does not
    caps[0].image.rgb.at<cv::Vec3f>(8, 1) = {0.6f, 0.6f, 0.6f}; // above 0.5 but capture 0 clips at 100
    caps[1].image.rgb.at<cv::Vec3f>(9, 2)[1] = 100.0f;
    c2.at<cv::Vec3f>(11, 33)[1] = 0.75f; // in the scalar tail
    const lumis::StokesImage s = lumis::computeStokes(caps);
    EXPECT_EQ(s.clip_level, 0.5f);
    EXPECT_EQ(s.saturated.at<uchar>(11, 33), 255);
    EXPECT_EQ(s.saturated.at<uchar>(4, 9), 255);
    EXPECT_EQ(s.saturated.at<uchar>(6, 9), 0);
    EXPECT_EQ(s.saturated.at<uchar>(8, 1), 0);
    EXPECT_EQ(s.saturated.at<uchar>(9, 2), 255);
    EXPECT_EQ(cv::countNonZero(s.saturated), 3);
    const lumis::Panorama p = s.intensity("stokes S0");
    EXPECT_EQ(p.rgb.data, s.s0.data); // shared, not copied
    EXPECT_EQ(p.clip_level, 0.5f);
    EXPECT_EQ(p.source, "stokes S0");
}

TEST(Stokes, UnpolarizedColourKeepsItsChannels)
{
    cv::Mat half(8, 16, CV_32FC3, cv::Scalar(0.5, 2.0, 4.0));
    std::vector<PolarizedCapture> caps;
    for (double a : {0.0, 60.0, 120.0})
        caps.push_back({a, lumis::makePanorama(half.clone(), "grey")});
    const lumis::StokesImage s = lumis::computeStokes(caps);
    EXPECT_NEAR(s.s0.at<cv::Vec3f>(3, 3)[0], 1.0f, 1e-6);
    EXPECT_NEAR(s.s0.at<cv::Vec3f>(3, 3)[1], 4.0f, 1e-6);
    EXPECT_NEAR(s.s0.at<cv::Vec3f>(3, 3)[2], 8.0f, 1e-6);
    EXPECT_NEAR(s.dolp(3, 3), 0.0, 1e-6);
    cv::Mat black(8, 16, CV_32FC3, cv::Scalar::all(0.0));
    for (PolarizedCapture& c : caps)
        c.image.rgb = black;
    EXPECT_EQ(lumis::computeStokes(caps).dolp(0, 0), 0.0);
}

TEST(Stokes, ReusesBuffersAndIsThreadIndependent)
{
    const Truth t = makeTruth(128, 4);
    const std::vector<PolarizedCapture> four = capture(t, {0.0, 45.0, 90.0, 135.0}, 0.01, 2);
    const int threads = cv::getNumThreads();
    cv::setNumThreads(1);
    const lumis::StokesImage one = lumis::computeStokes(four);
    cv::setNumThreads(std::max(2, threads));
    lumis::StokesImage out;
    lumis::computeStokes(four, out);
    cv::setNumThreads(threads);
    EXPECT_EQ(cv::norm(one.s0, out.s0, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(one.s1, out.s1, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(one.residual_var, out.residual_var, cv::NORM_INF), 0.0);
    const uchar* s0 = out.s0.data;
    lumis::computeStokes(four, out);
    EXPECT_EQ(out.s0.data, s0);
    lumis::computeStokes(capture(t, {0.0, 60.0, 120.0}), out);
    EXPECT_TRUE(out.residual_var.empty()); // no stale residual from the 4-angle call
    EXPECT_EQ(out.angles, 3);
}

TEST(Stokes, Errors)
{
    const Truth t = makeTruth(32, 6);
    EXPECT_TRUE(contains(errorOf([] { lumis::computeStokes({}); }), "no captures"));
    const std::string two = errorOf([&] { lumis::computeStokes(capture(t, {0.0, 45.0})); });
    EXPECT_TRUE(contains(two, "3 or more distinct analyser angles")) << two;
    EXPECT_TRUE(contains(two, "got 2")) << two;
    const std::string repeat = errorOf([&] { lumis::computeStokes(capture(t, {0.0, 90.0, 180.0, 270.0})); });
    EXPECT_TRUE(contains(repeat, "got 2 from 4 captures")) << repeat;
    EXPECT_TRUE(contains(repeat, "capture 2 at 180° repeats capture 0 at 0°")) << repeat;
    const std::string singular = errorOf([&] { lumis::computeStokes(capture(t, {0.0, 0.001, 0.002})); });
    EXPECT_TRUE(contains(singular, "too close together")) << singular;
    EXPECT_TRUE(contains(singular, "singular")) << singular;
    EXPECT_NO_THROW(lumis::stokesLeastSquares({0.0, 1.0, 2.0})); // bad, but not singular
    EXPECT_TRUE(contains(errorOf([] { lumis::stokesLeastSquares({0.0, NAN, 90.0}); }), "capture 1 is not finite"));

    std::vector<PolarizedCapture> caps = capture(t, {0.0, 45.0, 90.0, 135.0});
    std::vector<PolarizedCapture> sizes = caps;
    sizes[2].image = lumis::makePanorama(cv::Mat(8, 16, CV_32FC3, cv::Scalar::all(1.0)), "small.exr");
    const std::string size = errorOf([&] { lumis::computeStokes(sizes); });
    EXPECT_TRUE(contains(size, "polarized capture 2 ('small.exr', analyser 90°) is 16x8")) << size;
    EXPECT_TRUE(contains(size, "capture 0 ('capture at 0.000000', analyser 0°) is 32x16")) << size;
    std::vector<PolarizedCapture> empty = caps;
    empty[1].image.rgb = cv::Mat();
    EXPECT_TRUE(contains(errorOf([&] { lumis::computeStokes(empty); }), "capture 1 ('capture at 45.000000', analyser 45°) is empty"));
    std::vector<PolarizedCapture> grey = caps;
    grey[3].image.rgb = cv::Mat(16, 32, CV_32FC1, cv::Scalar(1.0));
    EXPECT_TRUE(contains(errorOf([&] { lumis::computeStokes(grey); }), "must be linear RGB float (CV_32FC3), got CV_32FC1"));
    std::vector<PolarizedCapture> square = caps;
    for (PolarizedCapture& c : square)
        c.image.rgb = cv::Mat(16, 16, CV_32FC3, cv::Scalar::all(1.0));
    EXPECT_TRUE(contains(errorOf([&] { lumis::computeStokes(square); }), "twice as wide"));
    std::vector<PolarizedCapture> clip = caps;
    clip[0].image.clip_level = 0.0f;
    EXPECT_TRUE(contains(errorOf([&] { lumis::computeStokes(clip); }), "clip level must be positive"));

    const lumis::StokesImage s = lumis::computeStokes(caps);
    EXPECT_TRUE(contains(errorOf([&] { s.dolp(32, 0); }), "pixel (32, 0) is outside the 32x16 image"));
    EXPECT_TRUE(contains(errorOf([&] { s.aolpDeg(0, -1); }), "outside"));
}

} // namespace
