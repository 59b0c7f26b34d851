// GGX specular prefilter (split sum, n = v = r): a constant environment stays constant, the mean
// radiance is kept, a tiny light's lobe sits on the light and widens with roughness like the
// closed-form GGX kernel (also at a face centre and a cube corner), the result agrees with a
// brute-force convolution and converges with more samples, level 0 is the input, face views
// into larger images work, buffers are reused, bad input throws.
#include <lumis/core/environment/specular_prefilter.hpp>

#include <lumis/core/environment/cube_map_builder.hpp>
#include <lumis/core/error.hpp>
#include "support/synthetic_panorama.hpp"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <string>
#include <vector>

namespace {

using lumis::CubeFace;
using lumis::CubeMap;
using lumis::PrefilteredCubeMap;
using lumis::SpecularPrefilter;
using lumis::SpecularPrefilterOptions;
using lumis::test::Background;
using lumis::test::SyntheticScene;

constexpr double kPi = 3.14159265358979323846;
constexpr int kFaces = lumis::kCubeFaces;

double degrees(double radians) { return radians * 180.0 / kPi; }

CubeMap constantCube(int size, cv::Vec3f value, int type = CV_32FC3)
{
    CubeMap cube;
    cube.size = size;
    for (cv::Mat& face : cube.faces)
        face = cv::Mat(size, size, type, cv::Scalar(value[0], value[1], value[2]));
    return cube;
}

CubeMap cubeOf(const SyntheticScene& scene, int size)
{
    CubeMap cube;
    lumis::CubeMapBuilder().build(lumis::test::renderSyntheticPanorama(scene), size, lumis::CubeMapFormat::Float, cube);
    return cube;
}

CubeMap texturedCube(int size)
{
    SyntheticScene scene;
    scene.width = 1024;
    scene.background_kind = Background::Textured;
    scene.background = {0.6, 0.5, 0.4};
    scene.seed = 7;
    return cubeOf(scene, size);
}

// Unit cube-space direction of texel (c, r) of face f of an n×n face.
glm::dvec3 texelDirection(int f, int c, int r, int n)
{
    return glm::normalize(lumis::cubeFaceDirection(static_cast<CubeFace>(f), (c + 0.5) / n, (r + 0.5) / n));
}

// Calls fn(face, c, r, value) for every texel of the cube.
void forEachTexel(const CubeMap& cube, const std::function<void(int, int, int, const cv::Vec3f&)>& fn)
{
    for (int f = 0; f < kFaces; ++f)
        for (int r = 0; r < cube.size; ++r)
            for (int c = 0; c < cube.size; ++c)
                fn(f, c, r, cube.faces[static_cast<std::size_t>(f)].at<cv::Vec3f>(r, c));
}

// Σ texel · solid angle / 4π, per channel.
cv::Vec3d solidAngleMean(const CubeMap& cube)
{
    cv::Vec3d sum(0, 0, 0);
    forEachTexel(cube, [&](int, int c, int r, const cv::Vec3f& v) {
        sum += cv::Vec3d(v[0], v[1], v[2]) * lumis::cubeTexelSolidAngle(c, r, cube.size);
    });
    return sum / (4.0 * kPi);
}

double ggxD(double cos_h, double alpha)
{
    const double a2 = alpha * alpha, d = cos_h * cos_h * (a2 - 1.0) + 1.0;
    return a2 / (kPi * d * d);
}

// Half-max angle (degrees) of the prefilter's kernel in l around n: K(θ) ∝ cos θ · D(θ/2), since
// pdf(l) = D(h)/4 and each sample is weighted by n·l (h bisects n and l).
double ggxKernelHalfWidthDeg(double alpha)
{
    const auto k = [&](double theta) { return std::cos(theta) * ggxD(std::cos(theta / 2), alpha) / ggxD(1.0, alpha); };
    double lo = 0.0, hi = kPi / 2;
    for (int i = 0; i < 60; ++i)
        (k(0.5 * (lo + hi)) > 0.5 ? lo : hi) = 0.5 * (lo + hi);
    return degrees(lo);
}

// Twice D's own half-max angle in h (the rule of thumb); NaN where D never halves (α ≥ 2^(−1/4)).
double twiceDHalfWidthDeg(double alpha)
{
    const double a2 = alpha * alpha, cos2 = (1.0 - std::sqrt(2.0) * a2) / (1.0 - a2);
    return cos2 > 0.0 && cos2 <= 1.0 ? 2.0 * degrees(std::acos(std::sqrt(cos2))) : std::nan("");
}

// Brute-force reference of the same kernel over every texel of `cube` (cube-space unit n).
cv::Vec3d referenceFiltered(const CubeMap& cube, const glm::dvec3& n, double alpha)
{
    cv::Vec3d sum(0, 0, 0);
    double weight = 0.0;
    forEachTexel(cube, [&](int f, int c, int r, const cv::Vec3f& v) {
        const glm::dvec3 l = texelDirection(f, c, r, cube.size);
        const double n_dot_l = glm::dot(n, l);
        if (n_dot_l <= 0.0)
            return;
        const double w = n_dot_l * ggxD(glm::dot(n, glm::normalize(n + l)), alpha) *
                         lumis::cubeTexelSolidAngle(c, r, cube.size);
        sum += cv::Vec3d(v[0], v[1], v[2]) * w;
        weight += w;
    });
    return sum / weight;
}

PrefilteredCubeMap prefilter(const CubeMap& cube, int levels, int samples = 16)
{
    PrefilteredCubeMap out;
    SpecularPrefilter().build(cube, SpecularPrefilterOptions{levels, samples}, out);
    return out;
}

std::string errorOf(const CubeMap& cube, SpecularPrefilterOptions options)
{
    PrefilteredCubeMap out;
    try {
        SpecularPrefilter().build(cube, options, out);
    } catch (const lumis::Error& e) {
        return e.what();
    }
    return "";
}

TEST(SpecularPrefilter, ConstantEnvironmentStaysConstantAtEveryLevel)
{
    const cv::Vec3f value(0.25f, 1.5f, 40.0f);
    const PrefilteredCubeMap out = prefilter(constantCube(64, value), 7); // down to 1×1
    ASSERT_EQ(out.levels.size(), 7u);
    for (std::size_t k = 0; k < out.levels.size(); ++k) {
        EXPECT_EQ(out.levels[k].size, 64 >> k);
        EXPECT_DOUBLE_EQ(out.roughness[k], static_cast<double>(k) / 6.0);
        double worst = 0.0;
        forEachTexel(out.levels[k], [&](int, int, int, const cv::Vec3f& v) {
            for (int ch = 0; ch < 3; ++ch)
                worst = std::max(worst, std::abs(v[ch] / value[ch] - 1.0));
        });
        EXPECT_LT(worst, 1e-4) << "level " << k;
    }
}

TEST(SpecularPrefilter, KeepsTheMeanRadianceOfASmoothEnvironment)
{
    const CubeMap cube = texturedCube(128);
    const cv::Vec3d mean = solidAngleMean(cube);
    const PrefilteredCubeMap out = prefilter(cube, 6);
    for (std::size_t k = 1; k < out.levels.size(); ++k) {
        const cv::Vec3d level_mean = solidAngleMean(out.levels[k]);
        std::printf("  level %zu (r = %.2f): mean / input mean = %.4f %.4f %.4f\n", k, out.roughness[k],
                    level_mean[0] / mean[0], level_mean[1] / mean[1], level_mean[2] / mean[2]);
        for (int ch = 0; ch < 3; ++ch)
            EXPECT_NEAR(level_mean[ch] / mean[ch], 1.0, 0.03) << "level " << k << " channel " << ch;
    }
}

// Where a point light can be placed by filtered importance sampling: every sample reads a source
// mip at lod = max(0, ½·log2(Ωs/Ωp) + 1), coarsest for the least likely and finest (lod_min) for
// the most likely sample (pdf = D(n)/4 = 1/(4πα²)). A light inside a box-filtered mip texel is
// known only to that texel, so the peak may sit up to half its diagonal away, plus one texel of the
// output level. (Texel diagonals are taken at a face centre, where they are largest.)
double peakToleranceDeg(double alpha, int samples, int base, int level_size)
{
    const double omega_p = 4.0 * kPi / (6.0 * base * base);
    const double omega_s = 4.0 * kPi * alpha * alpha / samples;
    const double lod_min = std::max(0.0, 0.5 * std::log2(omega_s / omega_p) + 1.0);
    const int mip_size = std::max(1, base >> std::min(static_cast<int>(lod_min), 30));
    const auto diagonal = [](int n) { return degrees(std::sqrt(2.0) * 2.0 / n); };
    return diagonal(level_size) + 0.5 * diagonal(mip_size);
}

// A 1° light of radiance 1000 on black (1024-wide panorama, cube base 128, 5 levels): the peak of
// every level is on the light, and the half-max lobe (area-equivalent radius of the texels
// ≥ peak/2) widens with roughness like the closed-form GGX kernel. Three places: a generic one, a
// face centre (on a texel corner of every mip: the box pyramid splits the light four ways at every
// level, the widest case) and a cube corner (three faces meet).
TEST(SpecularPrefilter, TinyLightLobeIsOnTheLightAndWidensLikeGgx)
{
    struct Place {
        const char* name;
        double azimuth, elevation;
    };
    const std::vector<Place> places = {{"generic", 30.0, 20.0}, {"face centre", 0.0, 0.0},
                                       {"cube corner", 45.0, 35.2643897}};
    // measured / kernel half-width. With 16 samples each reads a source mip 2–3 levels coarser than
    // the output (e.g. 16² for the 64² level 1), which adds about one coarse texel of blur (×2 on
    // a texel corner, at the face centre) and makes the lobe a lumpy sum of a few footprints
    // (8 at r = 1, where half of them fall below the horizon): 0.75 … 2.25. With 256 samples the
    // footprints are 4× smaller (2 mip levels finer) and the lobe matches the kernel within 25 %.
    struct Run {
        int samples;
        double low, high;
    };
    for (const Run run : {Run{16, 0.75, 2.25}, Run{256, 0.75, 1.25}}) {
        for (const Place& place : places) {
            SCOPED_TRACE(std::string(place.name) + " light, " + std::to_string(run.samples) + " samples");
            const glm::dvec3 light = lumis::test::directionFromDegrees(place.azimuth, place.elevation);
            SyntheticScene scene;
            scene.width = 1024;
            scene.background = {0, 0, 0};
            scene.lights = {{light, 1.0, {1000, 1000, 1000}}};
            const PrefilteredCubeMap out = prefilter(cubeOf(scene, 128), 5, run.samples);
            const glm::dvec3 light_cube = lumis::worldToCube(light);

            double previous_width = 0.0;
            for (std::size_t k = 0; k < out.levels.size(); ++k) {
                const CubeMap& level = out.levels[k];
                double peak = -1.0;
                glm::dvec3 peak_direction{};
                forEachTexel(level, [&](int f, int c, int r, const cv::Vec3f& v) {
                    if (v[0] + v[1] + v[2] > peak) {
                        peak = v[0] + v[1] + v[2];
                        peak_direction = texelDirection(f, c, r, level.size);
                    }
                });
                double half_solid_angle = 0.0;
                forEachTexel(level, [&](int, int c, int r, const cv::Vec3f& v) {
                    if (v[0] + v[1] + v[2] >= 0.5 * peak)
                        half_solid_angle += lumis::cubeTexelSolidAngle(c, r, level.size);
                });
                const double width = degrees(std::acos(1.0 - half_solid_angle / (2.0 * kPi)));
                const double offset = lumis::test::angleBetweenDeg(peak_direction, light_cube);
                EXPECT_GT(width, previous_width) << "level " << k;
                previous_width = width;
                if (k == 0) {
                    EXPECT_LE(offset, degrees(std::sqrt(2.0) * 2.0 / level.size)); // within one texel
                    EXPECT_NEAR(width, 1.0, 0.5);                                   // the disc itself
                    continue;
                }
                const double alpha = out.roughness[k] * out.roughness[k];
                const double predicted = ggxKernelHalfWidthDeg(alpha);
                const double tolerance = peakToleranceDeg(alpha, run.samples, 128, level.size);
                std::printf("  %-11s N=%3d level %zu (%2d², r=%.2f, α=%.4f): half-max radius %5.2f° vs GGX kernel "
                            "%5.2f° (×%.2f; 2×D half-width %5.2f°), peak %5.2f° off (≤ %5.2f°)\n",
                            place.name, run.samples, k, level.size, out.roughness[k], alpha, width, predicted,
                            width / predicted, twiceDHalfWidthDeg(alpha), offset, tolerance);
                EXPECT_LE(offset, tolerance) << "level " << k;
                EXPECT_GT(width, run.low * predicted) << "level " << k;
                EXPECT_LT(width, run.high * predicted) << "level " << k;
            }
        }
    }
}

// Against a brute-force convolution with the same kernel over every source texel: 16 filtered
// samples are close, and 256 are closer.
TEST(SpecularPrefilter, AgreesWithBruteForceConvolutionAndConverges)
{
    const CubeMap cube = texturedCube(64);
    const PrefilteredCubeMap few = prefilter(cube, 5, 16);
    const PrefilteredCubeMap many = prefilter(cube, 5, 256);
    std::mt19937 gen(3);
    for (std::size_t k = 1; k < few.levels.size(); ++k) {
        const int n = few.levels[k].size;
        const double alpha = few.roughness[k] * few.roughness[k];
        double error_few = 0.0, error_many = 0.0;
        constexpr int kProbes = 60;
        for (int i = 0; i < kProbes; ++i) {
            const int f = static_cast<int>(gen() % kFaces), c = static_cast<int>(gen() % static_cast<unsigned>(n));
            const int r = static_cast<int>(gen() % static_cast<unsigned>(n));
            const cv::Vec3d ref = referenceFiltered(cube, texelDirection(f, c, r, n), alpha);
            const auto relative = [&](const PrefilteredCubeMap& p) {
                const cv::Vec3f v = p.levels[k].faces[static_cast<std::size_t>(f)].at<cv::Vec3f>(r, c);
                return (v[0] + v[1] + v[2]) / (ref[0] + ref[1] + ref[2]) - 1.0;
            };
            error_few += relative(few) * relative(few);
            error_many += relative(many) * relative(many);
        }
        error_few = std::sqrt(error_few / kProbes);
        error_many = std::sqrt(error_many / kProbes);
        std::printf("  level %zu (r = %.2f): RMS relative error vs brute force: 16 samples %.4f, 256 samples %.4f\n",
                    k, few.roughness[k], error_few, error_many);
        EXPECT_LT(error_few, 0.05) << "level " << k;
        EXPECT_LT(error_many, error_few) << "level " << k;
    }
}

TEST(SpecularPrefilter, RoughnessZeroLevelIsTheInputExactly)
{
    const CubeMap cube = texturedCube(32);
    const PrefilteredCubeMap out = prefilter(cube, 3);
    EXPECT_EQ(out.roughness[0], 0.0);
    ASSERT_EQ(out.levels[0].size, 32);
    for (std::size_t f = 0; f < kFaces; ++f) {
        EXPECT_EQ(cv::norm(out.levels[0].faces[f], cube.faces[f], cv::NORM_INF), 0.0);
        EXPECT_NE(out.levels[0].faces[f].data, cube.faces[f].data); // a copy: the caller may reuse its cube
    }
}

TEST(SpecularPrefilter, OneLevelIsJustTheInput)
{
    const CubeMap cube = texturedCube(16);
    const PrefilteredCubeMap out = prefilter(cube, 1);
    ASSERT_EQ(out.levels.size(), 1u);
    ASSERT_EQ(out.roughness.size(), 1u);
    for (std::size_t f = 0; f < kFaces; ++f)
        EXPECT_EQ(cv::norm(out.levels[0].faces[f], cube.faces[f], cv::NORM_INF), 0.0);
}

// Faces that are views into larger images (rows not continuous) give the same result.
TEST(SpecularPrefilter, AcceptsFacesThatAreViewsIntoLargerImages)
{
    const CubeMap cube = texturedCube(32);
    CubeMap views = cube;
    for (std::size_t f = 0; f < kFaces; ++f) {
        cv::Mat canvas(40, 50, CV_32FC3, cv::Scalar::all(-1.0));
        cube.faces[f].copyTo(canvas(cv::Rect(7, 3, 32, 32)));
        views.faces[f] = canvas(cv::Rect(7, 3, 32, 32));
        ASSERT_FALSE(views.faces[f].isContinuous());
    }
    const PrefilteredCubeMap expected = prefilter(cube, 5), actual = prefilter(views, 5);
    for (std::size_t k = 0; k < expected.levels.size(); ++k)
        for (std::size_t f = 0; f < kFaces; ++f)
            EXPECT_EQ(cv::norm(actual.levels[k].faces[f], expected.levels[k].faces[f], cv::NORM_INF), 0.0)
                << "level " << k << " face " << f;
}

TEST(SpecularPrefilter, ReusesBuffersAndAcceptsItsOwnLevelZeroAsInput)
{
    const CubeMap cube = texturedCube(32);
    SpecularPrefilter filter;
    PrefilteredCubeMap out;
    filter.build(cube, {}, out);
    std::vector<const uchar*> buffers;
    std::vector<cv::Mat> first;
    for (const CubeMap& level : out.levels)
        for (const cv::Mat& face : level.faces) {
            buffers.push_back(face.data);
            first.push_back(face.clone());
        }
    filter.build(out.levels[0], {}, out); // aliased input
    std::size_t i = 0;
    for (const CubeMap& level : out.levels)
        for (const cv::Mat& face : level.faces) {
            EXPECT_EQ(face.data, buffers[i]);
            EXPECT_EQ(cv::norm(face, first[i], cv::NORM_INF), 0.0);
            ++i;
        }
}

TEST(SpecularPrefilter, BlinnPhongExponentMatchesTheGgxLobe)
{
    EXPECT_GE(PrefilteredCubeMap::blinnPhongExponent(0.0), 1e12);
    EXPECT_DOUBLE_EQ(PrefilteredCubeMap::blinnPhongExponent(1.0), 0.0);
    EXPECT_DOUBLE_EQ(PrefilteredCubeMap::blinnPhongExponent(0.5), 2.0 / (0.25 * 0.25) - 2.0); // α = 0.25
    double previous = PrefilteredCubeMap::blinnPhongExponent(0.0);
    for (double r = 0.05; r <= 1.0; r += 0.05) {
        const double n = PrefilteredCubeMap::blinnPhongExponent(r);
        EXPECT_LT(n, previous);
        previous = n;
    }
}

TEST(SpecularPrefilter, RejectsUnsuitableCubesAndOptions)
{
    const auto expectError = [](const CubeMap& cube, SpecularPrefilterOptions options, const std::string& mention) {
        const std::string message = errorOf(cube, options);
        EXPECT_NE(message.find(mention), std::string::npos) << "message: '" << message << "'";
    };
    const cv::Vec3f grey(0.5f, 0.5f, 0.5f);
    expectError(constantCube(48, grey), {3, 16}, "not a power of two");
    expectError(constantCube(16, grey, CV_8UC3), {3, 16}, "CV_32FC3");
    expectError(constantCube(16, grey), {6, 16}, "at most 5 levels");
    expectError(constantCube(16, grey), {0, 16}, "options.levels");
    expectError(constantCube(16, grey), {3, 0}, "options.samples");
    expectError(CubeMap{}, {3, 16}, "empty");
    expectError(CubeMap{32768, {}}, {3, 16}, "exceeds 16384"); // checked before any face is read
    CubeMap wrong_face = constantCube(16, grey);
    wrong_face.faces[3] = cv::Mat(8, 16, CV_32FC3, cv::Scalar::all(0.5));
    expectError(wrong_face, {3, 16}, "face -Y is 16x8");
    PrefilteredCubeMap out;
    EXPECT_THROW(SpecularPrefilter().build(constantCube(64, grey), {8, 16}, out), lumis::Error);
    EXPECT_NO_THROW(SpecularPrefilter().build(constantCube(64, grey), {7, 1}, out)); // 1 sample, down to 1×1
}

} // namespace
