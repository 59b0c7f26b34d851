// Cube maps: the OpenGL face conventions, the world ↔ cube rotation, and the panorama → cube
// resampling (accuracy, continuity across face edges, energy of tiny lights, NaN input).
#include <lumis/core/environment/cube_map.hpp>
#include <lumis/core/environment/cube_map_builder.hpp>
#include <lumis/core/environment/cube_map_updater.hpp>
#include <lumis/core/error.hpp>
#include <lumis/core/sphere/equirect.hpp>
#include "support/synthetic_panorama.hpp"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <opencv2/core.hpp>

#include <cmath>
#include <limits>
#include <random>

namespace {

using lumis::CubeFace;
using lumis::CubeMap;
using lumis::CubeMapBuilder;
using lumis::CubeMapFormat;
using lumis::Panorama;

glm::dvec3 randomDirection(std::mt19937& rng)
{
    std::normal_distribution<double> n;
    const glm::dvec3 d(n(rng), n(rng), n(rng));
    return glm::normalize(d);
}

// Bilinear panorama lookup in a world direction (wrapping the seam, clamping the poles).
glm::dvec3 samplePanorama(const Panorama& p, const glm::dvec3& d)
{
    const glm::dvec2 uv = lumis::equirect::uvFromDirection(d);
    const double x = uv.x * p.width() - 0.5;
    const double y = std::clamp(uv.y * p.height() - 0.5, 0.0, p.height() - 1.0);
    const int x0 = static_cast<int>(std::floor(x));
    const int y0 = static_cast<int>(y);
    const int y1 = std::min(y0 + 1, p.height() - 1);
    const int xa = (x0 % p.width() + p.width()) % p.width(), xb = (xa + 1) % p.width();
    const double fx = x - x0, fy = y - y0;
    const auto at = [&](int i, int j) {
        const cv::Vec3f v = p.rgb.at<cv::Vec3f>(j, i);
        return glm::dvec3(v[0], v[1], v[2]);
    };
    return (1 - fy) * ((1 - fx) * at(xa, y0) + fx * at(xb, y0)) + fy * ((1 - fx) * at(xa, y1) + fx * at(xb, y1));
}

Panorama texturedRoom(int width)
{
    lumis::test::SyntheticScene s;
    s.width = width;
    s.background_kind = lumis::test::Background::Textured;
    s.background = {0.5, 0.4, 0.3};
    return lumis::test::renderSyntheticPanorama(s);
}

TEST(CubeMapConventions, OpenGlFaceTableRoundTrips)
{
    for (int f = 0; f < lumis::kCubeFaces; ++f) {
        for (const double s : {0.05, 0.3, 0.5, 0.81}) {
            for (const double t : {0.1, 0.5, 0.77}) {
                double s2 = -1, t2 = -1;
                const CubeFace face = lumis::cubeFaceOf(lumis::cubeFaceDirection(static_cast<CubeFace>(f), s, t), s2, t2);
                EXPECT_EQ(static_cast<int>(face), f);
                EXPECT_NEAR(s2, s, 1e-12);
                EXPECT_NEAR(t2, t, 1e-12);
            }
        }
    }
    // The centres of the faces are the cube axes, in OpenGL order.
    const glm::dvec3 axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (int f = 0; f < 6; ++f)
        EXPECT_EQ(lumis::cubeFaceDirection(static_cast<CubeFace>(f), 0.5, 0.5), axes[f]);
    // OpenGL's table: on +X, s grows towards −Z and t towards −Y; on +Y, t grows towards +Z.
    EXPECT_EQ(lumis::cubeFaceDirection(CubeFace::PositiveX, 1.0, 1.0), glm::dvec3(1, -1, -1));
    EXPECT_EQ(lumis::cubeFaceDirection(CubeFace::PositiveY, 1.0, 1.0), glm::dvec3(1, 1, 1));
    EXPECT_EQ(lumis::cubeFaceDirection(CubeFace::NegativeZ, 0.0, 0.0), glm::dvec3(1, 1, -1));
}

TEST(CubeMapConventions, WorldUpIsTheCubesPositiveYAndThePanoramaCentreIsNegativeZ)
{
    double s = 0, t = 0;
    EXPECT_EQ(lumis::cubeFaceOf(lumis::worldToCube({0, 0, 1}), s, t), CubeFace::PositiveY);  // zenith
    EXPECT_EQ(lumis::cubeFaceOf(lumis::worldToCube({0, 1, 0}), s, t), CubeFace::NegativeZ);  // image centre
    EXPECT_EQ(lumis::cubeFaceOf(lumis::worldToCube({0, -1, 0}), s, t), CubeFace::PositiveZ); // the seam
    EXPECT_EQ(lumis::cubeFaceOf(lumis::worldToCube({1, 0, 0}), s, t), CubeFace::PositiveX);
    std::mt19937 rng(3);
    for (int k = 0; k < 100; ++k) {
        const glm::dvec3 d = randomDirection(rng);
        EXPECT_NEAR(glm::length(lumis::cubeToWorld(lumis::worldToCube(d)) - d), 0.0, 1e-15);
        // A rotation: lengths and handedness are kept.
        const glm::dvec3 e = randomDirection(rng);
        EXPECT_NEAR(glm::dot(lumis::worldToCube(glm::cross(d, e)),
                             glm::cross(lumis::worldToCube(d), lumis::worldToCube(e))),
                    glm::length(glm::cross(d, e)) * glm::length(glm::cross(d, e)), 1e-12);
    }
}

TEST(CubeMapConventions, TexelSolidAnglesSumToFourPi)
{
    for (const int n : {1, 3, 16, 255}) {
        double sum = 0.0;
        for (int r = 0; r < n; ++r)
            for (int c = 0; c < n; ++c)
                sum += lumis::cubeTexelSolidAngle(c, r, n);
        EXPECT_NEAR(6.0 * sum, 4.0 * lumis::equirect::kPi, 1e-12) << n;
    }
    // dΩ = da db / (1 + a² + b²)^{3/2}: a corner texel (a = b = −1 + 1/256) subtends
    // (1 + 2·0.9961²)^{3/2} ≈ 5.155 times less than a centre texel (a = b = −1/256).
    const double a = -1.0 + 1.0 / 256, c = -1.0 / 256;
    const double expected = std::pow((1 + 2 * a * a) / (1 + 2 * c * c), 1.5);
    EXPECT_NEAR(lumis::cubeTexelSolidAngle(127, 127, 256) / lumis::cubeTexelSolidAngle(0, 0, 256), expected, 1e-3);
}

TEST(CubeMapBuilder, SamplingTheCubeEqualsSamplingThePanorama)
{
    const Panorama pano = texturedRoom(2048);
    CubeMapBuilder builder;
    for (const int n : {256, 512}) {
        CubeMap cube;
        builder.build(pano, n, CubeMapFormat::Float, cube);
        std::mt19937 rng(7);
        double max_error = 0.0, sum = 0.0;
        const int samples = 20000;
        for (int k = 0; k < samples; ++k) {
            const glm::dvec3 d = randomDirection(rng);
            const glm::dvec3 a = lumis::sampleCubeMap(cube, d), b = samplePanorama(pano, d);
            const double e = glm::length(a - b) / glm::length(b);
            max_error = std::max(max_error, e);
            sum += e;
        }
        RecordProperty("max_relative_error_" + std::to_string(n), std::to_string(max_error));
        RecordProperty("mean_relative_error_" + std::to_string(n), std::to_string(sum / samples));
        EXPECT_LT(max_error, 0.01) << n;
        EXPECT_LT(sum / samples, 0.001) << n;
    }
}

TEST(CubeMapBuilder, NoSeamAcrossFaceEdges)
{
    // Directions on the edges between faces, looked up in each of the two faces.
    const Panorama pano = texturedRoom(2048);
    CubeMapBuilder builder;
    CubeMap cube;
    builder.build(pano, 256, CubeMapFormat::Float, cube);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-0.95, 0.95);
    double worst = 0.0;
    for (int k = 0; k < 5000; ++k) {
        // A point just on either side of an edge |x| = |y| of cube space (and the other axis pairs).
        const int axis = k % 3;
        glm::dvec3 d(0.0);
        const double a = u(rng), sx = (k & 4) ? 1.0 : -1.0, sy = (k & 8) ? 1.0 : -1.0;
        d[axis] = sx;
        d[(axis + 1) % 3] = sy;
        d[(axis + 2) % 3] = a;
        const glm::dvec3 eps_a = glm::normalize(d + glm::dvec3(axis == 0 ? 1e-4 * sx : 0, axis == 1 ? 1e-4 * sx : 0, axis == 2 ? 1e-4 * sx : 0));
        glm::dvec3 other = d;
        other[(axis + 1) % 3] += 1e-4 * sy;
        const glm::dvec3 eps_b = glm::normalize(other);
        const glm::dvec3 va = lumis::sampleCubeMap(cube, lumis::cubeToWorld(eps_a));
        const glm::dvec3 vb = lumis::sampleCubeMap(cube, lumis::cubeToWorld(eps_b));
        worst = std::max(worst, glm::length(va - vb) / glm::length(va + vb) * 2.0);
    }
    // Across an edge the two faces agree as well as two neighbouring texels inside a face do.
    RecordProperty("worst_edge_difference", std::to_string(worst));
    EXPECT_LT(worst, 0.02);
}

TEST(CubeMapBuilder, OnePixelLightIsNeitherLostNorDoubled)
{
    const int w = 1024, h = 512;
    CubeMapBuilder builder;
    for (const auto& [i, j] : {std::pair{300, 200}, std::pair{0, 255}, std::pair{1023, 100}, std::pair{700, 0},
                               std::pair{17, 511}, std::pair{512, 256}}) {
        cv::Mat rgb(h, w, CV_32FC3, cv::Scalar::all(0));
        rgb.at<cv::Vec3f>(j, i) = {1e4f, 1e4f, 1e4f};
        const Panorama pano = lumis::makePanorama(rgb, "one pixel");
        CubeMap cube;
        builder.build(pano, 16, CubeMapFormat::Float, cube); // much coarser than the source
        double energy = 0.0;
        int lit = 0;
        for (int f = 0; f < 6; ++f)
            for (int r = 0; r < 16; ++r)
                for (int c = 0; c < 16; ++c) {
                    const float v = cube.faces[static_cast<std::size_t>(f)].at<cv::Vec3f>(r, c)[0];
                    lit += v > 0.0f ? 1 : 0;
                    energy += v * lumis::cubeTexelSolidAngle(c, r, 16);
                }
        EXPECT_EQ(lit, 1) << i << "," << j;
        EXPECT_NEAR(energy / (1e4 * lumis::equirect::pixelSolidAngle(j, w, h)), 1.0, 0.05) << i << "," << j;
    }
}

TEST(CubeMapBuilder, Srgb8FormatAndConstantMaps)
{
    const Panorama pano = lumis::makePanorama(cv::Mat(256, 512, CV_32FC3, cv::Scalar(0.5, 0.25, 2.0)), "constant");
    CubeMapBuilder builder;
    CubeMap f32, u8;
    builder.build(pano, 64, CubeMapFormat::Float, f32);
    builder.build(pano, 64, CubeMapFormat::Srgb8, u8);
    for (int f = 0; f < 6; ++f) {
        cv::Scalar mean, dev;
        cv::meanStdDev(f32.faces[static_cast<std::size_t>(f)], mean, dev);
        EXPECT_NEAR(mean[0], 0.5, 1e-5);
        EXPECT_NEAR(mean[2], 2.0, 1e-5);
        EXPECT_LT(dev[0], 1e-5);
        ASSERT_EQ(u8.faces[static_cast<std::size_t>(f)].type(), CV_8UC3);
        const cv::Vec3b p = u8.faces[static_cast<std::size_t>(f)].at<cv::Vec3b>(10, 20);
        EXPECT_EQ(p[0], 188); // sRGB(0.5)
        EXPECT_EQ(p[1], 137); // sRGB(0.25)
        EXPECT_EQ(p[2], 255); // clipped
    }
}

TEST(CubeMapBuilder, NanAndInfPixelsGiveFiniteFaces)
{
    Panorama pano = texturedRoom(1024);
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    for (int j = 0; j < pano.height(); j += 5)
        for (int i = j % 7; i < pano.width(); i += 13)
            pano.rgb.at<cv::Vec3f>(j, i) = {nan, inf, -inf};
    CubeMapBuilder builder;
    for (const int n : {32, 1024}) { // area-averaged and bilinear texels
        CubeMap cube;
        builder.build(pano, n, CubeMapFormat::Float, cube);
        for (const cv::Mat& face : cube.faces)
            EXPECT_TRUE(cv::checkRange(face)) << n;
    }
}

TEST(CubeMapBuilder, BadInputIsAClearError)
{
    CubeMapBuilder builder;
    CubeMap cube;
    const Panorama pano = lumis::makePanorama(cv::Mat(64, 128, CV_32FC3, cv::Scalar::all(1)), "p");
    EXPECT_THROW(builder.build(pano, 0, CubeMapFormat::Float, cube), lumis::Error);
    Panorama bad;
    bad.rgb = cv::Mat(10, 30, CV_32FC3);
    EXPECT_THROW(builder.build(bad, 16, CubeMapFormat::Float, cube), lumis::Error);
}

TEST(CubeMapUpdater, RebuildsOnlyWhatChangedOrIsDue)
{
    lumis::CubeMapUpdateOptions options;
    options.size = 32;
    options.rebuild_interval = 10;
    lumis::CubeMapUpdater updater(options);
    Panorama pano = texturedRoom(512);
    CubeMap cube;
    EXPECT_EQ(updater.update(pano, cube).facesRebuilt(), 6); // first frame
    for (int k = 1; k < 10; ++k)
        EXPECT_EQ(updater.update(pano, cube).facesRebuilt(), 0) << k; // nothing changed
    EXPECT_EQ(updater.update(pano, cube).facesRebuilt(), 6);           // frame 10: due

    // Light a lamp straight up: only the +Y face (the ceiling) shows it.
    lumis::test::SyntheticScene s;
    s.width = 512;
    s.background_kind = lumis::test::Background::Textured;
    s.background = {0.5, 0.4, 0.3};
    s.lights = {{{0.0, 0.0, 1.0}, 20.0, {50, 50, 50}}};
    const Panorama lit = lumis::test::renderSyntheticPanorama(s);
    const lumis::CubeMapUpdate u = updater.update(lit, cube);
    EXPECT_TRUE(u.rebuilt[static_cast<std::size_t>(CubeFace::PositiveY)]);
    EXPECT_EQ(u.facesRebuilt(), 1);
    // And the rebuilt face shows it.
    EXPECT_GT(lumis::sampleCubeMap(cube, {0.0, 0.0, 1.0}).r, 40.0);
}

} // namespace
