// Light detection on analytic panoramas whose lights are known exactly (tests/support).
#include <lumis/core/error.hpp>
#include <lumis/core/image/color.hpp>
#include <lumis/core/lights/detect_incident_lights.hpp>
#include <lumis/core/sphere/equirect.hpp>
#include "support/synthetic_panorama.hpp"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace {

using lumis::Light;
using lumis::LightDetectionMode;
using lumis::LightDetectionOptions;
using lumis::LightEstimate;
using lumis::Panorama;
using lumis::test::angleBetweenDeg;
using lumis::test::Background;
using lumis::test::directionFromDegrees;
using lumis::test::DiscLight;
using lumis::test::renderSyntheticPanorama;
using lumis::test::SyntheticScene;

double luminance(const glm::dvec3& c) { return 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b; }
double discSolidAngle(double radius_deg)
{
    return 2.0 * lumis::equirect::kPi * (1.0 - std::cos(lumis::equirect::radians(radius_deg)));
}

// The detected light closest to `direction`, or nullptr.
const Light* nearest(const LightEstimate& est, const glm::dvec3& direction, double within_deg)
{
    const Light* best = nullptr;
    double best_angle = within_deg;
    for (const Light& l : est.lights) {
        const double a = angleBetweenDeg(l.direction, direction);
        if (a <= best_angle) {
            best_angle = a;
            best = &l;
        }
    }
    return best;
}

std::string describe(const LightEstimate& est)
{
    std::string s = std::to_string(est.lights.size()) + " lights:";
    for (const Light& l : est.lights)
        s += " (az " + std::to_string(l.azimuth_deg) + ", el " + std::to_string(l.elevation_deg) + ", r " +
             std::to_string(l.angular_radius_deg) + ", E " + std::to_string(l.irradiance) + ")";
    return s;
}

SyntheticScene sceneWith(std::vector<DiscLight> lights, Background bg = Background::Uniform, int width = 2048)
{
    SyntheticScene s;
    s.width = width;
    s.lights = std::move(lights);
    s.background_kind = bg;
    s.background = {0.5, 0.5, 0.5};
    return s;
}

// --- accuracy ------------------------------------------------------------------------------

struct AccuracyCase {
    double azimuth, elevation, radius;
    Background background;
};

std::string accuracyCaseName(const ::testing::TestParamInfo<AccuracyCase>& param)
{
    const AccuracyCase& c = param.param;
    const auto num = [](double v) {
        const std::string s = std::to_string(std::lround(std::abs(v) * 10));
        return v < 0 ? "m" + s : s;
    };
    static const char* const kNames[] = {"uniform", "noisy", "textured", "sky"};
    return "az" + num(c.azimuth) + "_el" + num(c.elevation) + "_r" + num(c.radius) + "_" +
           kNames[static_cast<int>(c.background)];
}

class DirectionAccuracy : public ::testing::TestWithParam<AccuracyCase> {};

TEST_P(DirectionAccuracy, WithinATenthOfADegreeAt2048)
{
    const AccuracyCase c = GetParam();
    const glm::dvec3 truth = directionFromDegrees(c.azimuth, c.elevation);
    const glm::dvec3 radiance(200.0, 180.0, 150.0);
    const Panorama pano = renderSyntheticPanorama(sceneWith({{truth, c.radius, radiance}}, c.background));
    const LightEstimate est = lumis::detectIncidentLights(pano);
    ASSERT_EQ(est.lights.size(), 1u) << describe(est);
    const Light& l = est.lights[0];
    EXPECT_LE(angleBetweenDeg(l.direction, truth), 0.1) << describe(est);
    // Irradiance is the radiance integrated over the disc; the area is the disc's.
    const double omega = discSolidAngle(c.radius);
    EXPECT_NEAR(l.irradiance / (luminance(radiance) * omega), 1.0, 0.03) << describe(est);
    EXPECT_NEAR(l.solid_angle_sr / omega, 1.0, 0.08);
    EXPECT_NEAR(l.angular_radius_deg, c.radius, 0.04 * c.radius + 0.02);
    EXPECT_NEAR(l.intensity / luminance(radiance), 1.0, 0.1);
    EXPECT_FALSE(l.saturated);
    EXPECT_NEAR(glm::length(l.direction), 1.0, 1e-12);
    EXPECT_NEAR(l.azimuth_deg, lumis::equirect::degrees(lumis::equirect::azimuthOf(truth)),
                std::abs(c.elevation) > 89.9 ? 360.0 : 0.1 / std::cos(lumis::equirect::radians(c.elevation)) + 1e-9);
    EXPECT_NEAR(l.elevation_deg, c.elevation, 0.1);
}

INSTANTIATE_TEST_SUITE_P(
    Lights, DirectionAccuracy,
    ::testing::Values(AccuracyCase{37.3, 23.7, 1.0, Background::Uniform},
                      AccuracyCase{-121.0, -35.0, 1.0, Background::Noisy},
                      AccuracyCase{64.0, 12.0, 1.0, Background::Textured},
                      AccuracyCase{-10.0, 45.0, 3.0, Background::Textured},
                      AccuracyCase{150.0, 5.0, 10.0, Background::Noisy},
                      AccuracyCase{180.0, 20.0, 2.0, Background::Textured},   // centred on the seam
                      AccuracyCase{-179.9, -3.0, 1.5, Background::Uniform},   // straddling the seam
                      AccuracyCase{20.0, 80.0, 2.0, Background::Textured},
                      AccuracyCase{-70.0, -80.0, 2.0, Background::Noisy},
                      AccuracyCase{110.0, 89.0, 1.0, Background::Uniform},
                      AccuracyCase{-30.0, -89.0, 3.0, Background::Textured},
                      AccuracyCase{0.0, 90.0, 2.0, Background::Noisy},        // exactly the zenith
                      AccuracyCase{0.0, -90.0, 1.0, Background::Uniform}),    // exactly the nadir
    accuracyCaseName);

TEST(LightDetection, SeamLightIsFoundOnceWithTheRightDirection)
{
    const glm::dvec3 truth = directionFromDegrees(180.0, 10.0); // along −Y, on u = 0 ≡ 1
    const Panorama pano = renderSyntheticPanorama(sceneWith({{truth, 4.0, {100, 90, 80}}}, Background::Textured));
    const LightEstimate sphere = lumis::detectIncidentLights(pano);
    ASSERT_EQ(sphere.lights.size(), 1u) << describe(sphere);
    EXPECT_LE(angleBetweenDeg(sphere.lights[0].direction, truth), 0.1);

    // The thesis pipeline works in pixel space: it sees two half lights at the two edges.
    LightDetectionOptions thesis;
    thesis.mode = LightDetectionMode::Thesis;
    thesis.thesis_static_threshold = 250;
    const LightEstimate t = lumis::detectIncidentLights(pano, thesis);
    int halves = 0;
    for (const Light& l : t.lights)
        if (angleBetweenDeg(l.direction, truth) < 5.0) {
            ++halves;
            EXPECT_GT(angleBetweenDeg(l.direction, truth), 1.0); // each half's centroid is off
        }
    EXPECT_EQ(halves, 2) << describe(t);
}

TEST(LightDetection, LightAroundThePoleIsOneLight)
{
    // A 6° disc centred 2° from the zenith covers the pole: in the panorama it is a band
    // across the whole top row.
    const glm::dvec3 truth = directionFromDegrees(-45.0, 88.0);
    const Panorama pano = renderSyntheticPanorama(sceneWith({{truth, 6.0, {300, 300, 300}}}, Background::Noisy));
    const LightEstimate est = lumis::detectIncidentLights(pano);
    ASSERT_EQ(est.lights.size(), 1u) << describe(est);
    EXPECT_LE(angleBetweenDeg(est.lights[0].direction, truth), 0.1);
    EXPECT_NEAR(est.lights[0].angular_radius_deg, 6.0, 0.3);
}

TEST(LightDetection, OneOrTwoPixelLightIsFound)
{
    // 0.1° radius at 2048×1024 (a pixel is 0.176°): covers one or two pixels.
    for (const double radius : {0.1, 0.15}) {
        const glm::dvec3 truth = directionFromDegrees(73.1, -12.4);
        const glm::dvec3 radiance(2e4, 2e4, 2e4); // a compact, bright lamp
        const Panorama pano = renderSyntheticPanorama(sceneWith({{truth, radius, radiance}}, Background::Noisy));
        const LightEstimate est = lumis::detectIncidentLights(pano);
        ASSERT_EQ(est.lights.size(), 1u) << "radius " << radius << ": " << describe(est);
        // A light smaller than a pixel is located to a fraction of a pixel.
        EXPECT_LE(angleBetweenDeg(est.lights[0].direction, truth), 0.05) << radius;
        EXPECT_NEAR(est.lights[0].irradiance / (luminance(radiance) * discSolidAngle(radius)), 1.0, 0.05);
        EXPECT_LT(est.lights[0].shadow_softness, 0.05); // hard shadows
    }
}

TEST(LightDetection, TwoColouredLightsKeepTheirOwnColours)
{
    const glm::dvec3 warm_dir = directionFromDegrees(-60.0, 30.0), cool_dir = directionFromDegrees(100.0, 40.0);
    const glm::dvec3 warm(250.0, 96.5, 23.75), cool(144.0, 154.8, 180.0); // ~2700 K and ~7500 K
    const Panorama pano = renderSyntheticPanorama(
        sceneWith({{warm_dir, 3.0, warm}, {cool_dir, 2.0, cool}}, Background::Textured));
    const LightEstimate est = lumis::detectIncidentLights(pano);
    ASSERT_EQ(est.lights.size(), 2u) << describe(est);
    for (const auto& [dir, radiance] : {std::pair{warm_dir, warm}, std::pair{cool_dir, cool}}) {
        const Light* l = nearest(est, dir, 0.1);
        ASSERT_NE(l, nullptr) << describe(est);
        const glm::dvec3 chroma_true = radiance / (radiance.r + radiance.g + radiance.b);
        const glm::dvec3 chroma = l->color / (l->color.r + l->color.g + l->color.b);
        for (int k = 0; k < 3; ++k)
            EXPECT_NEAR(chroma[k], chroma_true[k], 0.02 * chroma_true[k] + 1e-4) << "channel " << k;
        EXPECT_DOUBLE_EQ(std::max({l->color.r, l->color.g, l->color.b}), 1.0);
    }
}

TEST(LightDetection, VeryDifferentLightsInOneMapAreAllFound)
{
    // A 0.25° sun, a 20° softbox and a 3° lamp: peak radiances 1e5, 10 and 300. A threshold
    // relative to the brightest pixel would keep only the sun.
    const glm::dvec3 sun = directionFromDegrees(30.0, 60.0), softbox = directionFromDegrees(-100.0, 25.0),
                     lamp = directionFromDegrees(140.0, 10.0);
    const Panorama pano = renderSyntheticPanorama(sceneWith(
        {{sun, 0.25, {1e5, 0.95e5, 0.9e5}}, {softbox, 20.0, {10, 10, 10}}, {lamp, 3.0, {300, 250, 200}}},
        Background::Textured));
    const LightEstimate est = lumis::detectIncidentLights(pano);
    ASSERT_EQ(est.lights.size(), 3u) << describe(est);
    const Light* s = nearest(est, sun, 0.05);
    const Light* b = nearest(est, softbox, 0.1);
    const Light* l = nearest(est, lamp, 0.1);
    ASSERT_TRUE(s && b && l) << describe(est);
    EXPECT_LT(s->shadow_softness, 0.05);
    EXPECT_GT(b->shadow_softness, 0.99);
    EXPECT_NEAR(b->angular_radius_deg, 20.0, 0.5);
    EXPECT_NEAR(l->angular_radius_deg, 3.0, 0.1);
    // Ordered by irradiance, strongest first.
    for (std::size_t k = 1; k < est.lights.size(); ++k)
        EXPECT_GE(est.lights[k - 1].irradiance, est.lights[k].irradiance);
}

// --- things that are not lights --------------------------------------------------------------

TEST(LightDetection, SkyGradientOvercastAndTexturedRoomAreNotLights)
{
    for (const Background bg : {Background::SkyGradient, Background::Uniform, Background::Textured, Background::Noisy}) {
        const Panorama pano = renderSyntheticPanorama(sceneWith({}, bg));
        const LightEstimate est = lumis::detectIncidentLights(pano);
        EXPECT_TRUE(est.lights.empty()) << "background " << static_cast<int>(bg) << ": " << describe(est);
    }
}

TEST(LightDetection, HighContrastTextureGivesNoSpuriousLightsButTheThesisRuleDoes)
{
    SyntheticScene scene = sceneWith({}, Background::Textured);
    scene.texture_contrast = 30.0; // a strongly textured room
    const Panorama pano = renderSyntheticPanorama(scene);
    const LightEstimate sphere = lumis::detectIncidentLights(pano);
    EXPECT_TRUE(sphere.lights.empty()) << describe(sphere);

    LightDetectionOptions thesis;
    thesis.mode = LightDetectionMode::Thesis;
    thesis.max_lights = 1000;
    const LightEstimate t = lumis::detectIncidentLights(pano, thesis);
    EXPECT_GE(t.lights.size(), 3u) << "the histogram-median rule marks bright texture as lights";
}

TEST(LightDetection, LitWallHotSpotIsNotALight)
{
    // A wall lit by a lamp just outside the view: a broad inverse-square bright patch with no
    // edge (modelled as a sum of concentric discs, i.e. a smooth falloff), 20× the room.
    std::vector<DiscLight> rings;
    const glm::dvec3 centre = directionFromDegrees(40.0, 30.0);
    for (int k = 1; k <= 24; ++k) {
        const double r = 0.5 * k; // nested discs, later (smaller) ones win: a radial profile
        const double rho = r / 4.0;
        const double value = 0.5 + 10.0 / ((1.0 + rho * rho) * (1.0 + rho * rho));
        rings.push_back({centre, 12.5 - r + 0.5, {value, value, value}});
    }
    // Reverse so the smallest, brightest disc is drawn last.
    std::vector<DiscLight> ordered;
    for (int k = 0; k < static_cast<int>(rings.size()); ++k) {
        DiscLight d = rings[static_cast<std::size_t>(k)];
        const double rr = 12.5 - 0.5 * k;
        const double rho = rr / 4.0;
        const double value = 0.5 + 10.0 / ((1.0 + rho * rho) * (1.0 + rho * rho));
        d.angular_radius_deg = rr;
        d.radiance = {value, value, value};
        ordered.push_back(d);
    }
    const Panorama pano = renderSyntheticPanorama(sceneWith(ordered, Background::Noisy));
    const LightEstimate est = lumis::detectIncidentLights(pano);
    EXPECT_TRUE(est.lights.empty()) << describe(est);
}

// --- hard input ----------------------------------------------------------------------------

TEST(LightDetection, AllBlackGivesNoLights)
{
    const Panorama pano = lumis::makePanorama(cv::Mat(512, 1024, CV_32FC3, cv::Scalar::all(0)), "black");
    for (const LightDetectionMode mode : {LightDetectionMode::Sphere, LightDetectionMode::Thesis}) {
        LightDetectionOptions o;
        o.mode = mode;
        const LightEstimate est = lumis::detectIncidentLights(pano, o);
        EXPECT_TRUE(est.lights.empty());
        EXPECT_EQ(est.nonfinite_pixels, 0);
    }
}

TEST(LightDetection, UniformMapsGiveNoLights)
{
    for (const float value : {1e-6f, 0.5f, 1.0f, 3e4f}) {
        const Panorama pano = lumis::makePanorama(cv::Mat(512, 1024, CV_32FC3, cv::Scalar::all(value)), "uniform");
        const LightEstimate est = lumis::detectIncidentLights(pano);
        EXPECT_TRUE(est.lights.empty()) << value;
        EXPECT_NEAR(est.background_luminance / value, 1.0, 0.03);
    }
}

TEST(LightDetection, LightOnBlackBackgroundIsFound)
{
    SyntheticScene s = sceneWith({{directionFromDegrees(12.0, 34.0), 2.0, {5, 5, 5}}});
    s.background = {0.0, 0.0, 0.0};
    const LightEstimate est = lumis::detectIncidentLights(renderSyntheticPanorama(s));
    ASSERT_EQ(est.lights.size(), 1u) << describe(est);
    EXPECT_LE(angleBetweenDeg(est.lights[0].direction, directionFromDegrees(12.0, 34.0)), 0.1);
}

TEST(LightDetection, NanAndInfPixelsAreIgnoredAndCounted)
{
    const glm::dvec3 truth = directionFromDegrees(-20.0, 15.0);
    Panorama pano = renderSyntheticPanorama(sceneWith({{truth, 2.0, {100, 100, 100}}}, Background::Noisy));
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    long long poisoned = 0;
    for (int j = 0; j < pano.height(); j += 7)
        for (int i = (j * 13) % 11; i < pano.width(); i += 11, ++poisoned)
            pano.rgb.at<cv::Vec3f>(j, i)[static_cast<int>(poisoned % 3)] =
                (poisoned % 3 == 0) ? nan : (poisoned % 3 == 1 ? inf : -inf);
    // And one bad pixel in the middle of the light.
    const glm::dvec2 uv = lumis::equirect::uvFromDirection(truth);
    pano.rgb.at<cv::Vec3f>(static_cast<int>(uv.y * pano.height()), static_cast<int>(uv.x * pano.width())) = {nan, nan, nan};
    ++poisoned;
    for (const LightDetectionMode mode : {LightDetectionMode::Sphere, LightDetectionMode::Thesis}) {
        LightDetectionOptions o;
        o.mode = mode;
        const LightEstimate est = lumis::detectIncidentLights(pano, o);
        EXPECT_EQ(est.nonfinite_pixels, poisoned);
        ASSERT_GE(est.lights.size(), 1u);
        for (const Light& l : est.lights) {
            EXPECT_TRUE(std::isfinite(l.irradiance) && std::isfinite(l.intensity) && std::isfinite(l.direction.x));
        }
        if (mode == LightDetectionMode::Sphere) {
            ASSERT_EQ(est.lights.size(), 1u) << describe(est);
            EXPECT_LE(angleBetweenDeg(est.lights[0].direction, truth), 0.1);
        }
    }
    const Panorama all_nan = lumis::makePanorama(cv::Mat(64, 128, CV_32FC3, cv::Scalar::all(nan)), "nan");
    const LightEstimate est = lumis::detectIncidentLights(all_nan);
    EXPECT_TRUE(est.lights.empty());
    EXPECT_EQ(est.nonfinite_pixels, 64 * 128);
}

TEST(LightDetection, SaturatedLdrLightsAreFoundAndFlagged)
{
    const glm::dvec3 a = directionFromDegrees(45.0, 30.0), b = directionFromDegrees(-135.0, 50.0);
    const Panorama hdr = renderSyntheticPanorama(sceneWith({{a, 3.0, {50, 40, 30}}, {b, 1.0, {20, 20, 30}}}, Background::Noisy));
    const Panorama ldr = lumis::test::toLowDynamicRange(hdr, 1.0);
    ASSERT_TRUE(ldr.isLowDynamicRange());
    const LightEstimate est = lumis::detectIncidentLights(ldr);
    ASSERT_EQ(est.lights.size(), 2u) << describe(est);
    for (const glm::dvec3& d : {a, b}) {
        const Light* l = nearest(est, d, 0.2);
        ASSERT_NE(l, nullptr) << describe(est);
        EXPECT_TRUE(l->saturated);
        EXPECT_LE(l->intensity, 1.0 + 1e-6); // a lower bound: the source clipped at 1
    }
    // The same map in HDR is not saturated.
    for (const Light& l : lumis::detectIncidentLights(hdr).lights)
        EXPECT_FALSE(l.saturated);
}

TEST(LightDetection, WorkingResolutionKeepsAccuracy)
{
    const glm::dvec3 truth = directionFromDegrees(-77.0, 33.0);
    const Panorama pano = renderSyntheticPanorama(sceneWith({{truth, 1.5, {100, 100, 100}}}, Background::Textured));
    for (const int working : {0, 1024, 512, 256, 128}) {
        LightDetectionOptions o;
        o.working_width = working;
        const LightEstimate est = lumis::detectIncidentLights(pano, o);
        ASSERT_EQ(est.lights.size(), 1u) << working << ": " << describe(est);
        EXPECT_EQ(est.working_width, working == 0 ? 2048 : working);
        // Regions are found at the working resolution, lights are measured at full resolution.
        EXPECT_LE(angleBetweenDeg(est.lights[0].direction, truth), 0.1) << working;
    }
}

TEST(LightDetection, MaxLightsAndMinPowerOptions)
{
    std::vector<DiscLight> lights;
    for (int k = 0; k < 6; ++k)
        lights.push_back({directionFromDegrees(-150.0 + 60.0 * k, 10.0 * (k % 3)), 2.0,
                          glm::dvec3(50.0 * (k + 1))});
    const Panorama pano = renderSyntheticPanorama(sceneWith(lights, Background::Noisy, 1024));
    LightDetectionOptions o;
    EXPECT_EQ(lumis::detectIncidentLights(pano, o).lights.size(), 6u);
    o.max_lights = 2;
    const LightEstimate two = lumis::detectIncidentLights(pano, o);
    ASSERT_EQ(two.lights.size(), 2u);
    EXPECT_LE(angleBetweenDeg(two.lights[0].direction, lights[5].direction), 0.1); // the strongest
    o.max_lights = 16;
    o.min_power_fraction = 0.2; // only lights delivering ≥ 20 % of the map's irradiance
    for (const Light& l : lumis::detectIncidentLights(pano, o).lights)
        EXPECT_GE(l.irradiance, 0.2 * two.total_irradiance);
}

TEST(LightDetection, CloseLightsMergeWithinTheMergeAngle)
{
    // Two 1° discs whose edges are 0.6° apart.
    const glm::dvec3 a = directionFromDegrees(0.0, 0.0), b = directionFromDegrees(2.6, 0.0);
    const Panorama pano = renderSyntheticPanorama(sceneWith({{a, 1.0, {100, 100, 100}}, {b, 1.0, {100, 100, 100}}}));
    LightDetectionOptions o;
    o.merge_angle_deg = 0.3;
    EXPECT_EQ(lumis::detectIncidentLights(pano, o).lights.size(), 2u);
    o.merge_angle_deg = 1.0;
    const LightEstimate merged = lumis::detectIncidentLights(pano, o);
    ASSERT_EQ(merged.lights.size(), 1u) << describe(merged);
    EXPECT_LE(angleBetweenDeg(merged.lights[0].direction, directionFromDegrees(1.3, 0.0)), 0.1);
    EXPECT_NEAR(merged.lights[0].irradiance / (2 * 100 * discSolidAngle(1.0)), 1.0, 0.03);
}

TEST(LightDetection, DetectorReuseGivesIdenticalResults)
{
    const Panorama a = renderSyntheticPanorama(sceneWith({{directionFromDegrees(10, 10), 2.0, {80, 80, 80}}}, Background::Textured, 1024));
    const Panorama b = renderSyntheticPanorama(sceneWith({{directionFromDegrees(-90, 40), 1.0, {80, 80, 80}}}, Background::Noisy, 2048));
    lumis::LightDetector detector;
    const LightEstimate first = detector.detect(a);
    detector.detect(b); // a different size in between
    const LightEstimate again = detector.detect(a);
    ASSERT_EQ(first.lights.size(), again.lights.size());
    for (std::size_t k = 0; k < first.lights.size(); ++k) {
        EXPECT_EQ(first.lights[k].direction, again.lights[k].direction);
        EXPECT_EQ(first.lights[k].irradiance, again.lights[k].irradiance);
    }
}

TEST(LightDetection, BadOptionsAndPanoramasAreClearErrors)
{
    const Panorama pano = lumis::makePanorama(cv::Mat(64, 128, CV_32FC3, cv::Scalar::all(0.5)), "p");
    const auto expectError = [&](LightDetectionOptions o, const std::string& needle) {
        try {
            lumis::detectIncidentLights(pano, o);
            ADD_FAILURE() << "no error for " << needle;
        } catch (const lumis::Error& e) {
            EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
        }
    };
    LightDetectionOptions o;
    o.working_width = -5;
    expectError(o, "working_width");
    o = {};
    o.min_power_fraction = std::numeric_limits<double>::quiet_NaN();
    expectError(o, "min_power_fraction");
    o = {};
    o.merge_angle_deg = -1;
    expectError(o, "merge_angle_deg");
    o = {};
    o.max_lights = -1;
    expectError(o, "max_lights");
    o = {};
    o.detection_ratio = 0.5;
    expectError(o, "detection_ratio");

    Panorama bad;
    bad.rgb = cv::Mat(10, 30, CV_32FC3, cv::Scalar::all(0));
    bad.source = "hand-made";
    EXPECT_THROW(lumis::detectIncidentLights(bad), lumis::Error);
}

} // namespace
