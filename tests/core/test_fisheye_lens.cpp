// Dual-fisheye lenses: the equidistant lens model against closed-form answers and round trips
// over whole image circles; calibration files (round trips, and each bad one).
#include <lumis/core/capture/dual_fisheye.hpp>
#include <lumis/core/error.hpp>
#include <lumis/core/sphere/equirect.hpp>
#include "support/synthetic_panorama.hpp"
#include "support/temp_dir.hpp"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <string>
#include <vector>

namespace {

using lumis::DualFisheyeCalibration;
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

} // namespace
