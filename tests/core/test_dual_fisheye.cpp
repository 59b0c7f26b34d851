// Dual-fisheye cameras: the equidistant lens model against closed-form answers, round trips over
// whole image circles, calibration files (and each bad one), and a simulated THETA S stitched
// back into the panorama it saw (PSNR, light directions), with a lens rotated by 1° to show the
// checks can fail.
#include "core/capture/dual_fisheye.hpp"
#include "core/error.hpp"
#include "core/image/color.hpp"
#include "core/image/panorama.hpp"
#include "core/lights/detect_incident_lights.hpp"
#include "core/sphere/equirect.hpp"
#include "support/synthetic_panorama.hpp"
#include "support/temp_dir.hpp"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <string>
#include <vector>

namespace {

using lumis::DualFisheyeCalibration;
using lumis::DualFisheyeStitcher;
using lumis::FisheyeLens;
using lumis::equirect::kPi;
using lumis::test::angleBetweenDeg;
using lumis::test::directionFromDegrees;

constexpr double kHalfPi = kPi / 2.0;

void expectPixel(const glm::dvec2& got, double x, double y, double tol = 1e-9)
{
    EXPECT_NEAR(got.x, x, tol);
    EXPECT_NEAR(got.y, y, tol);
}

FisheyeLens tiltedLens()
{
    return {400.25, 300.75, 280.0, 220.0, 37.0, -12.0, 23.0};
}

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

// --- the lens model ----------------------------------------------------------------------------

TEST(DualFisheyeLens, CentrePixelSeesTheAxis)
{
    const DualFisheyeCalibration c = lumis::defaultThetaS(1280, 720);
    const FisheyeLens lenses[] = {c.lens[0], c.lens[1], tiltedLens()};
    const glm::dvec3 axes[] = {{0, 1, 0}, {0, -1, 0}, directionFromDegrees(37.0, -12.0)};
    for (int k = 0; k < 3; ++k) {
        const lumis::FisheyePoint p = lumis::projectToFisheye(lenses[k], axes[k]);
        expectPixel(p.pixel, lenses[k].centre_x, lenses[k].centre_y);
        EXPECT_NEAR(p.theta, 0.0, 1e-12);
        const glm::dvec3 d = lumis::fisheyePixelToDirection(lenses[k], {lenses[k].centre_x, lenses[k].centre_y});
        EXPECT_LT(angleBetweenDeg(d, axes[k]), 1e-9) << "lens " << k;
        // Exactly behind the axis: θ = π, still a finite pixel.
        const lumis::FisheyePoint back = lumis::projectToFisheye(lenses[k], -axes[k]);
        EXPECT_NEAR(back.theta, kPi, 1e-12);
        EXPECT_TRUE(std::isfinite(back.pixel.x) && std::isfinite(back.pixel.y));
    }
}

TEST(DualFisheyeLens, CircleEdgeIsHalfTheFieldOfView)
{
    for (const FisheyeLens& lens : {lumis::defaultThetaS().lens[0], lumis::defaultThetaS().lens[1], tiltedLens()}) {
        const glm::dvec3 axis = lumis::fisheyePixelToDirection(lens, {lens.centre_x, lens.centre_y});
        for (int a = 0; a < 16; ++a) {
            const double phi = 2.0 * kPi * a / 16.0;
            const glm::dvec2 edge(lens.centre_x + lens.radius * std::cos(phi), lens.centre_y + lens.radius * std::sin(phi));
            const glm::dvec3 d = lumis::fisheyePixelToDirection(lens, edge);
            EXPECT_NEAR(angleBetweenDeg(d, axis), lens.fov_deg / 2.0, 1e-9);
            const lumis::FisheyePoint p = lumis::projectToFisheye(lens, d);
            EXPECT_NEAR(p.theta, lumis::equirect::radians(lens.fov_deg / 2.0), 1e-12);
            expectPixel(p.pixel, edge.x, edge.y);
        }
    }
}

TEST(DualFisheyeLens, KnownDirectionsLandWhereTheHeaderSays)
{
    // An upright lens (roll 0) looking along +Y: +Z up, +X right, 45° up at f·π/4 above the centre.
    const FisheyeLens upright{640.0, 360.0, 300.0, 190.0, 0.0, 0.0, 0.0};
    const double f = 300.0 / lumis::equirect::radians(95.0);
    EXPECT_NEAR(lumis::focalLength(upright), f, 1e-12);
    expectPixel(lumis::projectToFisheye(upright, {0, 0, 1}).pixel, 640.0, 360.0 - f * kHalfPi);
    expectPixel(lumis::projectToFisheye(upright, {1, 0, 0}).pixel, 640.0 + f * kHalfPi, 360.0);
    expectPixel(lumis::projectToFisheye(upright, directionFromDegrees(0.0, 45.0)).pixel, 640.0, 360.0 - f * kPi / 4.0);
    EXPECT_NEAR(lumis::projectToFisheye(upright, {0, 0, 1}).theta, kHalfPi, 1e-12);

    // THETA S: front lens turned clockwise (+Z right, +X down), back lens anticlockwise (+Z left,
    // +X down, −X up).
    const DualFisheyeCalibration c = lumis::defaultThetaS(1280, 720);
    const FisheyeLens& front = c.lens[0];
    const FisheyeLens& back = c.lens[1];
    EXPECT_DOUBLE_EQ(front.centre_x, 959.5);
    EXPECT_DOUBLE_EQ(back.centre_x, 319.5);
    const double ft = lumis::focalLength(front) * kHalfPi;
    expectPixel(lumis::projectToFisheye(front, {0, 0, 1}).pixel, 959.5 + ft, 359.5);
    expectPixel(lumis::projectToFisheye(front, {1, 0, 0}).pixel, 959.5, 359.5 + ft);
    expectPixel(lumis::projectToFisheye(back, {0, 0, 1}).pixel, 319.5 - ft, 359.5);
    expectPixel(lumis::projectToFisheye(back, {1, 0, 0}).pixel, 319.5, 359.5 + ft);
    expectPixel(lumis::projectToFisheye(back, {-1, 0, 0}).pixel, 319.5, 359.5 - ft);

    // A pitched lens looks up: its axis is at elevation pitch, its picture's up leans back.
    const FisheyeLens pitched{640.0, 360.0, 300.0, 190.0, 90.0, 30.0, 0.0};
    expectPixel(lumis::projectToFisheye(pitched, directionFromDegrees(90.0, 30.0)).pixel, 640.0, 360.0);
    expectPixel(lumis::projectToFisheye(pitched, directionFromDegrees(90.0, 60.0)).pixel, 640.0, 360.0 - f * kPi / 6.0);
}

TEST(DualFisheyeLens, RotationIsProper)
{
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> angle(-180.0, 180.0);
    for (int n = 0; n < 50; ++n) {
        const FisheyeLens lens{0, 0, 1, 190, angle(rng), angle(rng) / 2.0, angle(rng)};
        const glm::dmat3 m = lumis::lensToCamera(lens);
        const glm::dmat3 should_be_identity = glm::transpose(m) * m;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                EXPECT_NEAR(should_be_identity[i][j], i == j ? 1.0 : 0.0, 1e-12);
        EXPECT_NEAR(glm::determinant(m), 1.0, 1e-12);
    }
}

TEST(DualFisheyeLens, RoundTripsAcrossTheWholeCircle)
{
    for (const FisheyeLens& lens : {lumis::defaultThetaS().lens[0], lumis::defaultThetaS().lens[1], tiltedLens()}) {
        double worst_px = 0.0;
        for (int ri = 0; ri <= 40; ++ri)
            for (int a = 0; a < 72; ++a) {
                const double r = lens.radius * ri / 40.0;
                const double phi = 2.0 * kPi * a / 72.0;
                const glm::dvec2 px(lens.centre_x + r * std::cos(phi), lens.centre_y + r * std::sin(phi));
                const glm::dvec3 d = lumis::fisheyePixelToDirection(lens, px);
                ASSERT_NEAR(glm::length(d), 1.0, 1e-12);
                const glm::dvec2 back = lumis::projectToFisheye(lens, d).pixel;
                worst_px = std::max(worst_px, glm::length(back - px));
            }
        EXPECT_LT(worst_px, 1e-9);

        // Direction → pixel → direction, everywhere but the antipode of the axis.
        std::mt19937 rng(11);
        std::normal_distribution<double> n;
        double worst_deg = 0.0;
        for (int i = 0; i < 2000; ++i) {
            const glm::dvec3 d = glm::normalize(glm::dvec3(n(rng), n(rng), n(rng)));
            const lumis::FisheyePoint p = lumis::projectToFisheye(lens, d);
            if (p.theta > lumis::equirect::radians(179.0))
                continue;
            worst_deg = std::max(worst_deg, angleBetweenDeg(lumis::fisheyePixelToDirection(lens, p.pixel), d));
        }
        EXPECT_LT(worst_deg, 1e-9);
    }
}

// --- calibration files ---------------------------------------------------------------------

DualFisheyeCalibration oddCalibration()
{
    DualFisheyeCalibration c = lumis::defaultThetaS(1280, 720);
    c.lens[0] = {958.123456789, 361.25, 301.5, 191.75, 0.3, -0.45, 89.125};
    c.lens[1] = {318.987654321, 358.5, 299.25, 189.5, 179.6, 0.2, -90.375};
    c.blend_band_deg = 7.5;
    return c;
}

std::vector<double> fieldsOf(const DualFisheyeCalibration& c)
{
    std::vector<double> v{static_cast<double>(c.width), static_cast<double>(c.height), c.blend_band_deg};
    for (const FisheyeLens& l : c.lens)
        v.insert(v.end(), {l.centre_x, l.centre_y, l.radius, l.fov_deg, l.yaw_deg, l.pitch_deg, l.roll_deg});
    return v;
}

TEST(DualFisheyeCalibration, RoundTripsThroughYamlAndJson)
{
    const lumis::test::TempDir dir;
    for (const char* name : {"theta.yml", "theta.yaml", "theta.json"}) {
        const std::string path = dir.file(name);
        lumis::writeDualFisheyeCalibration(path, oddCalibration());
        EXPECT_EQ(fieldsOf(lumis::readDualFisheyeCalibration(path)), fieldsOf(oddCalibration())) << name; // bit-exact
    }
}

const char* kValidYaml = R"(%YAML:1.0
---
projection: equidistant
width: 1280
height: 720
blend_band_deg: 10
lenses:
  - { centre_x: 959.5, centre_y: 359.5, radius: 300.5, fov_deg: 190, yaw_deg: 0, pitch_deg: 0, roll_deg: 90 }
  - { centre_x: 319.5, centre_y: 359.5, radius: 301.5, fov_deg: 191, yaw_deg: 180, pitch_deg: 0, roll_deg: -90 }
)";

std::string replaced(std::string text, const std::string& from, const std::string& to)
{
    const std::size_t at = text.find(from);
    if (at == std::string::npos)
        ADD_FAILURE() << "'" << from << "' is not in the template";
    else
        text.replace(at, from.size(), to);
    return text;
}

// Reading `text` throws a lumis::Error whose message names the file and contains `expected`.
void expectReadError(const lumis::test::TempDir& dir, const std::string& text, const std::string& expected,
                     const char* name = "bad.yml")
{
    const std::string path = dir.file(name);
    std::ofstream(path) << text;
    try {
        lumis::readDualFisheyeCalibration(path);
        ADD_FAILURE() << "no error for a file that should give '" << expected << "'";
    } catch (const lumis::Error& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find(path), std::string::npos) << what;
        EXPECT_NE(what.find(expected), std::string::npos) << what;
    }
}

TEST(DualFisheyeCalibration, EachBadFileNamesTheFileAndTheKey)
{
    const lumis::test::TempDir dir;
    {
        const std::string path = dir.file("valid.yml");
        std::ofstream(path) << kValidYaml;
        EXPECT_DOUBLE_EQ(lumis::readDualFisheyeCalibration(path).lens[1].radius, 301.5);
    }
    const std::string missing = dir.file("missing.yml");
    try {
        lumis::readDualFisheyeCalibration(missing);
        ADD_FAILURE() << "no error for a missing file";
    } catch (const lumis::Error& e) {
        EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
    }
    expectReadError(dir, "%YAML:1.0\nwidth: [1280, \nheight: {", "not a readable");
    expectReadError(dir, "{ \"width\": 1280, \"lenses\": [ {", "not a readable", "bad.json");
    expectReadError(dir, "{ \"width\": 1280, \"height\": 720 }", "missing key 'blend_band_deg'", "short.json");
    expectReadError(dir, replaced(kValidYaml, "width: 1280\n", ""), "missing key 'width'");
    expectReadError(dir, replaced(kValidYaml, "blend_band_deg: 10\n", ""), "missing key 'blend_band_deg'");
    expectReadError(dir, replaced(kValidYaml, "radius: 301.5, ", ""), "missing key 'lenses[1].radius'");
    expectReadError(dir, replaced(kValidYaml, ", roll_deg: 90", ""), "missing key 'lenses[0].roll_deg'");
    expectReadError(dir, replaced(kValidYaml, "radius: 300.5", "radius: wide"), "'lenses[0].radius' must be a number");
    expectReadError(dir, replaced(kValidYaml, "radius: 301.5", "radius: -3"), "lenses[1].radius must be a positive");
    expectReadError(dir, replaced(kValidYaml, "fov_deg: 190", "fov_deg: 180"), "lenses[0].fov_deg must be in (180, 250]");
    expectReadError(dir, replaced(kValidYaml, "fov_deg: 191", "fov_deg: 251"), "lenses[1].fov_deg must be in (180, 250]");
    expectReadError(dir, replaced(kValidYaml, "width: 1280", "width: 0"), "width and height must be positive");
    expectReadError(dir, replaced(kValidYaml, "height: 720", "height: 720.5"), "'height' must be a whole number");
    expectReadError(dir, replaced(kValidYaml, "centre_x: 959.5", "centre_x: 1500"), "lens 0 centre");
    expectReadError(dir, replaced(kValidYaml, "blend_band_deg: 10", "blend_band_deg: 0"), "blend_band_deg must be in");
    expectReadError(dir, replaced(kValidYaml, "projection: equidistant", "projection: stereographic"), "'projection'");
    expectReadError(dir, kValidYaml + std::string("  - { centre_x: 1 }\n"), "exactly two lenses");
    expectReadError(dir, replaced(kValidYaml, "lenses:", "lens:"), "missing key 'lenses'");
}

TEST(DualFisheyeCalibration, WritingAnInvalidCalibrationThrows)
{
    const lumis::test::TempDir dir;
    DualFisheyeCalibration c = lumis::defaultThetaS();
    c.lens[1].radius = -1.0;
    EXPECT_THROW(lumis::writeDualFisheyeCalibration(dir.file("c.yml"), c), lumis::Error);
    EXPECT_THROW(lumis::writeDualFisheyeCalibration(dir.file("no/such/dir/c.yml"), lumis::defaultThetaS()), lumis::Error);
    EXPECT_THROW(lumis::defaultThetaS(0, 720), lumis::Error);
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
