// Extreme but finite radiance (issue 11): the projection and the light/ambient split are exact or
// explicitly saturated for every finite input, never NaN/Inf, and what was clamped is counted.
#include <lumis/core/environment/spherical_harmonics.hpp>
#include <lumis/core/image/panorama.hpp>
#include <lumis/core/image/detail/working_image.hpp>
#include <lumis/core/lights/detect_incident_lights.hpp>

#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>

namespace {

// L00 of a constant map c: c · Y00 · 4π = c · 2√π.
constexpr double kConstantL00 = 3.5449077018110318;

void expectFinite(const lumis::SphericalHarmonics& sh)
{
    for (const glm::dvec3& c : sh.coefficients)
        for (int k = 0; k < 3; ++k)
            EXPECT_TRUE(std::isfinite(c[k]));
}

TEST(HostileSh, ConstantMapsGiveTheClosedFormFromTinyToFloatMax)
{
    for (const float c : {1e-30f, 1.0f, 1e30f, 1e38f, 3e38f, FLT_MAX}) {
        for (const int width : {64, 1024}) { // every pixel, and the block-averaged path
            const cv::Mat map(width / 2, width, CV_32FC3, cv::Scalar(c, c, c));
            lumis::ShProjectionCounts counts;
            const lumis::SphericalHarmonics sh = lumis::projectToSh(map, {}, counts);
            expectFinite(sh);
            EXPECT_NEAR(sh.coefficients[0].r / (static_cast<double>(c) * kConstantL00), 1.0, 1e-6) << c << " " << width;
            for (std::size_t i = 1; i < 9; ++i)
                EXPECT_LT(std::abs(sh.coefficients[i].g), 1e-6 * static_cast<double>(c)) << c << " " << i;
            EXPECT_EQ(counts.nonfinite, 0) << c;
        }
    }
}

TEST(HostileSh, FiniteFloatMaxPixelIsNotCountedAsNonFinite)
{
    cv::Mat map(32, 64, CV_32FC3, cv::Scalar(1, 1, 1));
    map.at<cv::Vec3f>(10, 10) = {FLT_MAX, FLT_MAX, FLT_MAX};
    map.at<cv::Vec3f>(20, 30) = {NAN, 1.0f, 1.0f};
    long long nonfinite = 0;
    const lumis::SphericalHarmonics sh = lumis::projectToSh(map, {}, &nonfinite);
    EXPECT_EQ(nonfinite, 1); // the NaN, not the FLT_MAX
    expectFinite(sh);
    EXPECT_GT(sh.coefficients[0].r, 1e30);

    lumis::WorkingImage work;
    lumis::buildWorkingImage(map, 4, work);
    EXPECT_EQ(work.nonfinite, 1);
    EXPECT_GT(work.mean_rgb.at<cv::Vec3f>(2, 2)[0], 1e37f);
    EXPECT_TRUE(std::isfinite(work.max_luminance));
}

lumis::Panorama roomWith(float background, int x, int y, float value)
{
    cv::Mat map(256, 512, CV_32FC3, cv::Scalar(background, background, background));
    map.at<cv::Vec3f>(y, x) = {value, value, value};
    return lumis::makePanorama(map, "synthetic");
}

TEST(HostileSh, OneHugePixelLeavesTheClosedFormAmbient)
{
    for (const float value : {1e30f, 3e38f}) {
        const lumis::LightEstimate est = lumis::detectIncidentLights(roomWith(1.0f, 300, 100, value));
        ASSERT_EQ(est.lights.size(), 1u) << value;
        EXPECT_EQ(est.nonfinite_pixels, 0) << value;
        expectFinite(est.sh);
        expectFinite(est.ambient_sh);
        // Without the light the room is the constant 1: L00 = 2√π, the other bands 0.
        for (int c = 0; c < 3; ++c) {
            EXPECT_GE(est.ambient_sh.coefficients[0][c], 0.0) << value;
            EXPECT_NEAR(est.ambient_sh.coefficients[0][c], kConstantL00, 1e-5 * kConstantL00) << value;
            for (std::size_t i = 1; i < 9; ++i)
                EXPECT_NEAR(est.ambient_sh.coefficients[i][c], 0.0, 1e-5) << value << " " << i;
        }
    }
}

TEST(HostileSh, UniformlyHugeMapGivesFiniteSh)
{
    const lumis::Panorama pano = lumis::makePanorama(cv::Mat(256, 512, CV_32FC3, cv::Scalar(1e38, 1e38, 1e38)), "bright");
    const lumis::LightEstimate est = lumis::detectIncidentLights(pano);
    expectFinite(est.sh);
    expectFinite(est.ambient_sh);
    EXPECT_NEAR(est.sh.coefficients[0].r / (1e38 * kConstantL00), 1.0, 1e-5);
    EXPECT_TRUE(std::isfinite(est.total_irradiance));
    EXPECT_EQ(est.nonfinite_pixels, 0);
}

TEST(HostileSh, NegativePixelsAreCounted)
{
    cv::Mat map(256, 512, CV_32FC3, cv::Scalar(1, 1, 1));
    for (int k = 0; k < 5; ++k)
        map.at<cv::Vec3f>(50, 10 + 40 * k) = {1.0f, -0.5f, 1.0f};
    const lumis::LightEstimate est = lumis::detectIncidentLights(lumis::makePanorama(map, "ringing"));
    EXPECT_EQ(est.negative_pixels, 5);
    EXPECT_EQ(est.saturated_values, 0);

    // FLT_MAX everywhere: a weighted mean never leaves float's range, so nothing saturates.
    const lumis::LightEstimate all_max =
        lumis::detectIncidentLights(lumis::makePanorama(cv::Mat(256, 512, CV_32FC3, cv::Scalar(FLT_MAX, FLT_MAX, FLT_MAX)), "max"));
    expectFinite(all_max.sh);
    expectFinite(all_max.ambient_sh);
    EXPECT_NEAR(all_max.sh.coefficients[0].b / (static_cast<double>(FLT_MAX) * kConstantL00), 1.0, 1e-5);
    EXPECT_EQ(all_max.nonfinite_pixels, 0);
    EXPECT_EQ(all_max.saturated_values, 0);
}

} // namespace
