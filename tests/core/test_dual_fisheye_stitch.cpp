// The dual-fisheye stitcher: constant frames, bad frames and settings, unseen directions, the
// blend band's cross-fade and the forward model's orientation; and a simulated THETA S stitched
// back into the panorama it saw (PSNR, light directions), with a lens rotated by 1° to show the
// checks can fail.
#include <lumis/core/capture/dual_fisheye.hpp>
#include <lumis/core/error.hpp>
#include <lumis/core/image/color.hpp>
#include <lumis/core/image/panorama.hpp>
#include <lumis/core/lights/detect_incident_lights.hpp>
#include <lumis/core/sphere/equirect.hpp>
#include "support/synthetic_panorama.hpp"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

using lumis::DualFisheyeCalibration;
using lumis::DualFisheyeStitcher;
using lumis::equirect::kPi;
using lumis::test::angleBetweenDeg;
using lumis::test::directionFromDegrees;

float encodeDisplay(float linear) { return lumis::color::linearToSrgb(std::clamp(linear, 0.0f, 1.0f)); }

// PSNR of what a viewer sees: both CV_32FC3 images clipped to [0, 1] and sRGB-encoded, peak 1,
// every pixel counted alike.
double displayPsnr(const cv::Mat& a, const cv::Mat& b)
{
    double squared = 0.0;
    for (int y = 0; y < a.rows; ++y) {
        const auto* pa = a.ptr<cv::Vec3f>(y);
        const auto* pb = b.ptr<cv::Vec3f>(y);
        for (int x = 0; x < a.cols; ++x)
            for (int c = 0; c < 3; ++c) {
                const double d = encodeDisplay(pa[x][c]) - encodeDisplay(pb[x][c]);
                squared += d * d;
            }
    }
    const double mse = squared / (3.0 * static_cast<double>(a.total()));
    return 10.0 * std::log10(1.0 / mse);
}

// The 8-bit sRGB stream a camera would send, and its decode.
cv::Mat toSrgb8(const cv::Mat& linear)
{
    cv::Mat out(linear.size(), CV_8UC3);
    for (int y = 0; y < linear.rows; ++y)
        for (int x = 0; x < linear.cols; ++x)
            for (int c = 0; c < 3; ++c)
                out.at<cv::Vec3b>(y, x)[c] = cv::saturate_cast<uchar>(255.0f * encodeDisplay(linear.at<cv::Vec3f>(y, x)[c]));
    return out;
}

cv::Mat fromSrgb8(const cv::Mat& srgb)
{
    cv::Mat out(srgb.size(), CV_32FC3);
    for (int y = 0; y < srgb.rows; ++y)
        for (int x = 0; x < srgb.cols; ++x)
            for (int c = 0; c < 3; ++c)
                out.at<cv::Vec3f>(y, x)[c] = lumis::color::srgbToLinear(srgb.at<cv::Vec3b>(y, x)[c] / 255.0f);
    return out;
}

void writeDebugImage(const std::string& name, const cv::Mat& linear_rgb)
{
    const char* prefix = std::getenv("LUMIS_FISHEYE_DEBUG"); // e.g. /tmp/fisheye_
    if (prefix == nullptr)
        return;
    cv::Mat bgr;
    cv::cvtColor(toSrgb8(linear_rgb), bgr, cv::COLOR_RGB2BGR);
    cv::imwrite(std::string(prefix) + name + ".png", bgr);
}

// --- the stitcher ----------------------------------------------------------------------------

TEST(DualFisheyeStitcher, ConstantFrameStaysConstantAndBuffersAreReused)
{
    DualFisheyeStitcher stitcher(lumis::defaultThetaS(), 1024);
    EXPECT_EQ(stitcher.unseenPixels(), 0);
    EXPECT_GT(stitcher.blendPixels(), 0);
    EXPECT_EQ(stitcher.height(), 512);

    const cv::Mat dual_f(720, 1280, CV_32FC3, cv::Scalar(0.25, 0.5, 4.0));
    cv::Mat pano;
    stitcher.stitch(dual_f, pano);
    ASSERT_EQ(pano.type(), CV_32FC3);
    ASSERT_EQ(pano.size(), cv::Size(1024, 512));
    double lo = 0.0, hi = 0.0;
    cv::minMaxLoc(pano.reshape(1, 0).col(2), &lo, &hi); // the blue channel: weights sum to 1
    EXPECT_NEAR(lo, 4.0, 1e-5);
    EXPECT_NEAR(hi, 4.0, 1e-5);
    const uchar* data = pano.data;
    stitcher.stitch(dual_f, pano);
    EXPECT_EQ(pano.data, data);

    const cv::Mat dual_8(720, 1280, CV_8UC3, cv::Scalar(10, 128, 250));
    cv::Mat pano8;
    stitcher.stitch(dual_8, pano8);
    ASSERT_EQ(pano8.type(), CV_8UC3);
    cv::Mat diff;
    cv::absdiff(pano8, cv::Scalar(10, 128, 250), diff);
    EXPECT_EQ(cv::countNonZero(diff.reshape(1, 0)), 0);
}

TEST(DualFisheyeStitcher, RejectsWrongFramesAndSettings)
{
    DualFisheyeStitcher stitcher(lumis::defaultThetaS(), 512);
    cv::Mat pano;
    try {
        stitcher.stitch(cv::Mat(360, 640, CV_8UC3, cv::Scalar::all(0)), pano);
        ADD_FAILURE() << "no error for a frame of the wrong size";
    } catch (const lumis::Error& e) {
        EXPECT_NE(std::string(e.what()).find("640×360 but the calibration is for 1280×720"), std::string::npos) << e.what();
    }
    EXPECT_THROW(stitcher.stitch(cv::Mat(720, 1280, CV_8UC1, cv::Scalar::all(0)), pano), lumis::Error);
    EXPECT_THROW(DualFisheyeStitcher(lumis::defaultThetaS(), 1023), lumis::Error);
    DualFisheyeCalibration bad = lumis::defaultThetaS();
    bad.lens[0].fov_deg = 170.0;
    EXPECT_THROW(DualFisheyeStitcher(bad, 512), lumis::Error);
}

TEST(DualFisheyeStitcher, DirectionsNeitherLensSeesAreBlackAndCounted)
{
    DualFisheyeCalibration c = lumis::defaultThetaS();
    c.lens[1].yaw_deg = 90.0; // both lenses on one side: a large part of the sphere is unseen
    DualFisheyeStitcher stitcher(c, 512);
    cv::Mat pano;
    stitcher.stitch(cv::Mat(720, 1280, CV_32FC3, cv::Scalar::all(1.0)), pano);
    cv::Mat gray;
    cv::cvtColor(pano, gray, cv::COLOR_RGB2GRAY);
    const long long black = static_cast<long long>(gray.total()) - cv::countNonZero(gray);
    EXPECT_GT(stitcher.unseenPixels(), 10000);
    EXPECT_EQ(black, stitcher.unseenPixels());
}

TEST(DualFisheyeStitcher, BlendWeightsCrossFadeOverTheBand)
{
    // Front circle (right half) all 1, back circle all 3: along the equator, θ from the front
    // axis is |azimuth|, and with the band equal to the 10° overlap the value is the closed-form
    // cross-fade 1 + 2·smoothstep((θ − 85°) / 10°): 1 up to 85°, 3 beyond 95°.
    cv::Mat dual(720, 1280, CV_32FC3, cv::Scalar::all(3.0));
    dual(cv::Rect(640, 0, 640, 720)).setTo(cv::Scalar::all(1.0));
    const DualFisheyeStitcher stitcher(lumis::defaultThetaS(), 1024);
    cv::Mat pano;
    stitcher.stitch(dual, pano);
    double worst = 0.0;
    for (int j : {255, 256}) // the two rows either side of the equator (el = ±0.18°)
        for (int i = 0; i < pano.cols; ++i) {
            const glm::dvec3 d = lumis::equirect::directionFromPixel(i, j, pano.cols, pano.rows);
            const double theta = lumis::equirect::degrees(std::acos(d.y));
            const double t = std::clamp((theta - 85.0) / 10.0, 0.0, 1.0);
            const double expected = 1.0 + 2.0 * t * t * (3.0 - 2.0 * t);
            worst = std::max(worst, std::abs(pano.at<cv::Vec3f>(j, i)[0] - expected));
            if (theta < 85.0 || theta > 95.0) {
                ASSERT_EQ(pano.at<cv::Vec3f>(j, i)[0], theta < 85.0 ? 1.0f : 3.0f) << i;
            }
        }
    EXPECT_LT(worst, 1e-5);
}

// Centroid of the pixels brighter than `level`.
glm::dvec2 brightCentroid(const cv::Mat& image, float level, const cv::Rect& roi)
{
    glm::dvec2 sum(0.0);
    double weight = 0.0;
    for (int y = roi.y; y < roi.y + roi.height; ++y)
        for (int x = roi.x; x < roi.x + roi.width; ++x) {
            const float v = image.at<cv::Vec3f>(y, x)[1];
            if (v > level) {
                sum += static_cast<double>(v) * glm::dvec2(x, y);
                weight += v;
            }
        }
    return weight > 0.0 ? sum / weight : glm::dvec2(-1.0);
}

TEST(DualFisheyeStitcher, ForwardModelPutsLightsWhereTheLensesSeeThem)
{
    // Up-front light (az 0, el 60): the front circle shows +Z to the right, so 60° (f·π/3) right
    // of its centre. Low back light (az 180, el −45): the back circle shows +Z to the left, so
    // 45° right of its centre.
    lumis::test::SyntheticScene scene;
    scene.width = 1024;
    scene.lights = {{directionFromDegrees(0.0, 60.0), 1.5, {100, 100, 100}},
                    {directionFromDegrees(180.0, -45.0), 1.5, {100, 100, 100}}};
    const lumis::Panorama pano = lumis::test::renderSyntheticPanorama(scene);
    const DualFisheyeCalibration c = lumis::defaultThetaS();
    const cv::Mat dual = lumis::renderDualFisheye(pano.rgb, c);
    const double f = lumis::focalLength(c.lens[0]);
    const glm::dvec2 front = brightCentroid(dual, 10.0f, cv::Rect(640, 0, 640, 720));
    const glm::dvec2 back = brightCentroid(dual, 10.0f, cv::Rect(0, 0, 640, 720));
    EXPECT_NEAR(front.x, 959.5 + f * kPi / 3.0, 0.25);
    EXPECT_NEAR(front.y, 359.5, 0.25);
    EXPECT_NEAR(back.x, 319.5 + f * kPi / 4.0, 0.25);
    EXPECT_NEAR(back.y, 359.5, 0.25);
    std::printf("[ orientation ] light centroids off by (%.3f, %.3f) and (%.3f, %.3f) px\n",
                front.x - (959.5 + f * kPi / 3.0), front.y - 359.5, back.x - (319.5 + f * kPi / 4.0), back.y - 359.5);

    // To look at (LUMIS_FISHEYE_DEBUG=/tmp/fisheye_): a bright sky above a dark ground, the two
    // lights on it; in the front (right) circle the sky is on the right, in the back one on the left.
    scene.background_kind = lumis::test::Background::SkyGradient;
    writeDebugImage("orientation_dual", lumis::renderDualFisheye(lumis::test::renderSyntheticPanorama(scene).rgb, c));
}

// --- acceptance: a simulated THETA S stitched back -------------------------------------------

struct TruthLight {
    const char* where;
    lumis::test::DiscLight light;
};

// A textured room; lights at both lens centres (one on the panorama seam), in the blend band
// around ±X and near both poles (the poles lie on the band too), and a small one in between.
const std::vector<TruthLight>& truthLights()
{
    static const std::vector<TruthLight> lights = {
        {"front, lens 0 centre", {directionFromDegrees(0.0, 10.0), 2.0, {120, 110, 100}}},
        {"back, lens 1 centre, panorama seam", {directionFromDegrees(180.0, -15.0), 1.5, {150, 150, 170}}},
        {"+X, middle of the band", {directionFromDegrees(90.0, 5.0), 1.5, {200, 180, 160}}},
        {"-X, band", {directionFromDegrees(-91.0, -30.0), 2.0, {100, 110, 120}}},
        {"near the zenith, band", {directionFromDegrees(60.0, 82.0), 2.0, {130, 120, 110}}},
        {"near the nadir, band", {directionFromDegrees(-110.0, -80.0), 1.5, {160, 150, 140}}},
        {"small, lens 0", {directionFromDegrees(45.0, 40.0), 1.0, {300, 280, 260}}},
    };
    return lights;
}

struct Simulation {
    lumis::Panorama truth; // 2048 × 1024
    cv::Mat dual;          // 1280 × 720 CV_32FC3, nominal THETA S lenses
};

const Simulation& simulation()
{
    static const Simulation sim = [] {
        lumis::test::SyntheticScene scene;
        scene.width = 2048;
        scene.background_kind = lumis::test::Background::Textured;
        scene.background = {0.5, 0.5, 0.5};
        scene.seed = 7;
        for (const TruthLight& t : truthLights())
            scene.lights.push_back(t.light);
        Simulation s{lumis::test::renderSyntheticPanorama(scene), {}};
        s.dual = lumis::renderDualFisheye(s.truth.rgb, lumis::defaultThetaS(1280, 720));
        return s;
    }();
    return sim;
}

struct Measured {
    double psnr_db = 0.0;
    std::vector<double> error_deg; // per truth light, to the nearest detected light (180 if none)
    std::size_t detected = 0;
};

Measured measure(const cv::Mat& stitched)
{
    Measured m;
    m.psnr_db = displayPsnr(stitched, simulation().truth.rgb);
    const lumis::LightEstimate est = lumis::detectIncidentLights(lumis::makePanorama(stitched.clone(), "stitched"));
    m.detected = est.lights.size();
    for (const TruthLight& t : truthLights()) {
        double best = 180.0;
        for (const lumis::Light& l : est.lights)
            best = std::min(best, angleBetweenDeg(l.direction, t.light.direction));
        m.error_deg.push_back(best);
    }
    return m;
}

Measured stitchAndMeasure(const DualFisheyeCalibration& calibration)
{
    DualFisheyeStitcher stitcher(calibration, 2048);
    cv::Mat stitched;
    stitcher.stitch(simulation().dual, stitched);
    return measure(stitched);
}

void report(const char* label, const Measured& m)
{
    std::printf("[ %s ] PSNR %.2f dB, %zu lights; errors (deg):", label, m.psnr_db, m.detected);
    for (double e : m.error_deg)
        std::printf(" %.3f", e);
    std::printf("\n");
}

TEST(DualFisheyeAcceptance, StitchedThetaSReproducesThePanoramaAndItsLights)
{
    const Simulation& sim = simulation();
    DualFisheyeStitcher stitcher(lumis::defaultThetaS(1280, 720), 2048);
    cv::Mat stitched;
    stitcher.stitch(sim.dual, stitched);
    EXPECT_EQ(stitcher.unseenPixels(), 0);
    writeDebugImage("dual", sim.dual);
    writeDebugImage("stitched", stitched);
    writeDebugImage("truth", sim.truth.rgb);

    const Measured m = measure(stitched);
    report("stitched", m);
    EXPECT_GT(m.psnr_db, 38.5); // measured 39.08 dB: the 1280×720 stream is coarser than the panorama
    EXPECT_EQ(m.detected, truthLights().size());
    for (std::size_t i = 0; i < truthLights().size(); ++i)
        EXPECT_LT(m.error_deg[i], 0.2) << truthLights()[i].where;
}

TEST(DualFisheyeAcceptance, EightBitStreamStitchesToo)
{
    const Simulation& sim = simulation();
    DualFisheyeStitcher stitcher(lumis::defaultThetaS(1280, 720), 2048);
    cv::Mat stitched8;
    stitcher.stitch(toSrgb8(sim.dual), stitched8);
    const double psnr = displayPsnr(fromSrgb8(stitched8), lumis::test::toLowDynamicRange(sim.truth).rgb);
    std::printf("[ 8-bit ] PSNR %.2f dB\n", psnr);
    EXPECT_GT(psnr, 42.5); // measured 43.04 dB (clipped lights hide their blur)
}

TEST(DualFisheyeAcceptance, LensRotatedByOneDegreeMovesItsLightsByOneDegree)
{
    DualFisheyeCalibration wrong = lumis::defaultThetaS(1280, 720);
    wrong.lens[1].yaw_deg += 1.0; // the stitcher believes the back lens is turned 1° about +Z
    const Measured good = stitchAndMeasure(lumis::defaultThetaS(1280, 720));
    const Measured bad = stitchAndMeasure(wrong);
    report("back lens 1° off", bad);
    // A light seen by the back lens alone moves by cos(el) · 1° (el = −15°: 0.966°).
    EXPECT_NEAR(bad.error_deg[1], std::cos(lumis::equirect::radians(15.0)), 0.1);
    EXPECT_LT(bad.error_deg[0], 0.2); // the front lens is still right
    // Lights on the band, in the middle of the cross-fade, show both lenses: about half of it.
    EXPECT_NEAR(bad.error_deg[2], 0.5, 0.15);
    EXPECT_NEAR(bad.error_deg[3], 0.5, 0.15);
    EXPECT_LT(bad.psnr_db, good.psnr_db - 0.5); // measured 39.08 → 38.34 dB
}

} // namespace
