// Order-2 spherical harmonics (docs/conventions.md, "Spherical harmonics"): projection against
// closed forms (constant, band-limited, a small disc), irradiance against brute-force cosine
// integration of the path-traced panoramas, and a Cycles render of a diffuse sphere.
#include <lumis/core/environment/spherical_harmonics.hpp>
#include <lumis/core/error.hpp>
#include <lumis/core/image/image_io.hpp>
#include <lumis/core/sphere/equirect.hpp>
#include <lumis/core/sphere/detail/equirect_grid.hpp>
#include "support/random_vec3.hpp"
#include "support/synthetic_panorama.hpp"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace {

using glm::dvec3;
using lumis::SphericalHarmonics;
namespace eq = lumis::equirect;
constexpr double kPi = eq::kPi;
constexpr double kY00 = 0.28209479177387814, kY1 = 0.48860251190291992, kY22 = 0.54627421529603953;

lumis::ShProjectionOptions fullResolution() { return {0}; }
lumis::ShProjectionOptions maxWidth(int w) { return {w}; }

dvec3 randomDirection(std::mt19937_64& rng)
{
    std::normal_distribution<double> n(0.0, 1.0);
    for (;;) {
        const dvec3 d = lumis::test::drawVec3([&] { return n(rng); });
        if (glm::length(d) > 1e-6)
            return glm::normalize(d);
    }
}

double relativeError(const dvec3& got, const dvec3& want) { return glm::length(got - want) / glm::length(want); }

// Brute-force E(n) = Σ L max(0, n·ω) ΔΩ over every pixel (pixel centres, exact solid angles).
dvec3 bruteForceIrradiance(const cv::Mat& rgb, const lumis::EquirectGrid& grid, const dvec3& n)
{
    dvec3 e(0.0);
    for (int j = 0; j < rgb.rows; ++j) {
        const auto* row = rgb.ptr<cv::Vec3f>(j);
        dvec3 row_sum(0.0);
        for (int i = 0; i < rgb.cols; ++i)
            row_sum += std::max(0.0, glm::dot(n, grid.direction(i, j))) * dvec3(row[i][0], row[i][1], row[i][2]);
        e += grid.solidAngle(j) * row_sum;
    }
    return e;
}

double maxDeviation(const SphericalHarmonics& a, const SphericalHarmonics& b)
{
    double worst = 0.0;
    for (std::size_t k = 0; k < 9; ++k)
        for (int c = 0; c < 3; ++c)
            worst = std::max(worst, std::abs(a.coefficients[k][c] - b.coefficients[k][c]));
    return worst;
}

cv::Mat renderFunction(int width, const auto& radiance) // radiance(direction) -> dvec3
{
    cv::Mat m(width / 2, width, CV_32FC3);
    for (int j = 0; j < m.rows; ++j)
        for (int i = 0; i < m.cols; ++i) {
            const dvec3 l = radiance(eq::directionFromPixel(i, j, m.cols, m.rows));
            m.at<cv::Vec3f>(j, i) = {static_cast<float>(l.x), static_cast<float>(l.y), static_cast<float>(l.z)};
        }
    return m;
}

// ---- 1. A constant environment ---------------------------------------------------------------

TEST(SphericalHarmonics, ConstantEnvironmentIsBandZeroOnlyAndGivesPiLIrradiance)
{
    const dvec3 l(static_cast<double>(0.37f), static_cast<double>(1.3f), static_cast<double>(2.9f));
    std::mt19937_64 rng(7);
    // 2048 and 1024: the quarter-fold fast path; 258 x 129 (odd height): the generic path.
    for (const int width : {2048, 1024, 258}) {
        const cv::Mat map(width / 2, width, CV_32FC3, cv::Scalar(l.x, l.y, l.z));
        SphericalHarmonics sh = lumis::projectToSh(map, fullResolution());
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(sh.coefficients[0][c], l[c] * kY00 * 4.0 * kPi, 1e-9 * l[c] * kY00 * 4.0 * kPi) << width;
        SphericalHarmonics higher = sh;
        higher.coefficients[0] = dvec3(0.0);
        EXPECT_LT(maxDeviation(higher, {}), 1e-9) << "bands 1 and 2 at width " << width;
        for (int t = 0; t < 50; ++t) {
            const dvec3 n = randomDirection(rng);
            EXPECT_LT(relativeError(lumis::shIrradiance(sh, n), kPi * l), 1e-9) << width;
            EXPECT_LT(relativeError(lumis::shRadiance(sh, n), l), 1e-9) << width;
        }
    }
    // Block-averaged: the float block means round the constant by an ulp or so.
    const cv::Mat map(1024, 2048, CV_32FC3, cv::Scalar(l.x, l.y, l.z));
    const SphericalHarmonics sh = lumis::projectToSh(map, maxWidth(256));
    EXPECT_LT(relativeError(lumis::shIrradiance(sh, {0, 0, 1}), kPi * l), 1e-6);
    for (std::size_t k = 1; k < 9; ++k)
        EXPECT_LT(glm::length(sh.coefficients[k]), 1e-6) << k;
}

// ---- 2. A small disc light -------------------------------------------------------------------

// ∫ over a cap of angular radius r around d of Y_lm = Y_lm(d) · 2π ∫_{cos r}^1 P_l(t) dt (Funk–Hecke).
SphericalHarmonics discSh(const dvec3& d, double radius, const dvec3& radiance)
{
    const double c = std::cos(radius);
    const std::array<double, 3> band = {2 * kPi * (1 - c), kPi * (1 - c * c), kPi * c * (1 - c * c)};
    const std::array<double, 9> y = lumis::shBasis(d);
    SphericalHarmonics sh;
    for (std::size_t k = 0; k < 9; ++k)
        sh.coefficients[k] = radiance * (y[k] * band[k == 0 ? 0 : k < 4 ? 1 : 2]);
    return sh;
}

struct DiscErrors {
    double full, reduced, reduced_l00; // max deviation / |L00|
};

DiscErrors discErrors(const dvec3& d)
{
    const dvec3 radiance(5000.0, 3000.0, 1000.0);
    lumis::test::SyntheticScene scene;
    scene.width = 2048;
    scene.background = dvec3(0.0);
    scene.supersampling = 64; // the default 4 azimuth samples quantise edge pixels: ~1 % of the flux
    scene.lights = {{d, 0.5, radiance}};
    const cv::Mat map = lumis::test::renderSyntheticPanorama(scene).rgb;
    const SphericalHarmonics want = discSh(d, eq::radians(0.5), radiance);
    const double l00 = glm::length(want.coefficients[0]);
    const SphericalHarmonics reduced = lumis::projectToSh(map, maxWidth(256));
    return {maxDeviation(lumis::projectToSh(map, fullResolution()), want) / l00, maxDeviation(reduced, want) / l00,
            glm::length(reduced.coefficients[0] - want.coefficients[0]) / l00};
}

TEST(SphericalHarmonics, NarrowDiscMatchesTheClosedForm)
{
    std::mt19937_64 rng(2024);
    double worst_full = 0.0, worst_reduced = 0.0;
    for (int trial = 0; trial < 8; ++trial) {
        const dvec3 d = randomDirection(rng);
        const DiscErrors e = discErrors(d);
        EXPECT_LT(e.full, 0.005);
        // max_width 256 spreads the disc over its 8 x 8 block (1.4°): the flux is kept (the rows
        // of a block are weighted by solid angle), but moving a light by up to the block's
        // half-diagonal (1°) changes band 2 by up to |∇Y2| · 1° ≈ 6.7 % of |L00| (band 1: 3 %).
        // Measured over 40 random directions: at most 2.4 %.
        EXPECT_LT(e.reduced, 0.04);
        EXPECT_LT(e.reduced_l00, 1e-4);
        worst_full = std::max(worst_full, e.full);
        worst_reduced = std::max(worst_reduced, e.reduced);
    }
    // A disc centred on a working pixel (and at the poles / the seam) is where the block is.
    for (const dvec3& d : {eq::directionFromPixel(37, 20, 256, 128), eq::directionFromPixel(200, 100, 256, 128),
                           eq::directionFromPixel(0, 64, 256, 128), dvec3(0, 0, 1), dvec3(0, -1, 0)}) {
        const DiscErrors e = discErrors(d);
        EXPECT_LT(e.full, 0.005);
        EXPECT_LT(e.reduced, 0.01);
        EXPECT_LT(e.reduced_l00, 1e-4);
        worst_full = std::max(worst_full, e.full);
    }
    std::cout << "disc, max deviation / |L00|: " << worst_full << " at 2048, " << worst_reduced
              << " at max_width 256 (random directions)\n";

    SphericalHarmonics point; // addToSh: the same light as a point
    const dvec3 d(0.6, -0.48, 0.64), radiance(2.0, 1.0, 0.5);
    lumis::addToSh(point, d, radiance, 2 * kPi * (1 - std::cos(eq::radians(0.5))));
    const SphericalHarmonics want = discSh(d, eq::radians(0.5), radiance);
    EXPECT_LT(maxDeviation(point, want) / glm::length(want.coefficients[0]), 1e-4);
}

// ---- 3. A band-limited function ---------------------------------------------------------------

TEST(SphericalHarmonics, BandLimitedFunctionIsRecoveredExactly)
{
    const dvec3 a(2.0, 1.5, 1.0), b(0.7, -0.4, 0.2), c(0.5, 0.3, -0.6);
    const cv::Mat map = renderFunction(2048, [&](const dvec3& w) { return a + b * w.z + c * (w.x * w.x - w.y * w.y); });
    SphericalHarmonics want;
    want.coefficients[0] = a * (4 * kPi * kY00);
    want.coefficients[2] = b / kY1;  // z = Y10 / kY1 and ∫ Y10² = 1
    want.coefficients[8] = c / kY22; // x² − y² = Y22 / kY22
    const SphericalHarmonics got = lumis::projectToSh(map, fullResolution());
    // Every coefficient, every channel, within 1e-5 of |L00| (the pixel-centre samples of a
    // function that varies inside the pixel cost O(Δ²) ≈ 1e-6).
    EXPECT_LT(maxDeviation(got, want) / glm::length(want.coefficients[0]), 1e-5);
}

// ---- 4. Irradiance on the path-traced rooms --------------------------------------------------

// The order-2 clamped-cosine kernel Σ_l Â_l (2l+1)/4π P_l(c) = 1/4 + c/2 + 5/16 P2(c) differs
// from max(0, c) by at most 3/32 (at c = 0, the terminator), so for any L ≥ 0 and every normal
// |E_SH − E| ≤ 3/32 ∫L dω per channel: a bound with no tuning. The mean relative error depends on
// how much of the flux sits in small lamps; the bounds below are the measured means + ~25 %.
struct RoomBound {
    const char* name;
    double mean; // bound on the mean over 64 random normals of |ΔE| / |E|
};
constexpr RoomBound kRoomBounds[] = {{"calib_markers", 0.065}, {"glossy_floor_white_walls", 0.065},
    {"mirror_floor", 0.045}, {"no_light_uniform_sky", 1e-3}, {"seam_lamp", 0.47}, {"sun_high", 0.07},
    {"two_lamps_warm_cool", 0.07}, {"zenith_lamp", 0.33}, {"forest", 0.065}};

TEST(SphericalHarmonics, IrradianceMatchesBruteForceOnThePathTracedPanoramas)
{
    std::vector<std::string> files;
    for (const auto& e : std::filesystem::directory_iterator(std::string(LUMIS_DATA_DIR) + "/panoramas"))
        if (e.path().extension() == ".exr")
            files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
    files.push_back(std::string(LUMIS_DATA_DIR) + "/environments/forest.exr");
    ASSERT_EQ(files.size(), 9u);

    std::mt19937_64 rng(99);
    for (const std::string& file : files) {
        const std::string name = std::filesystem::path(file).stem().string();
        const RoomBound* bound = std::find_if(std::begin(kRoomBounds), std::end(kRoomBounds),
                                              [&](const RoomBound& b) { return name == b.name; });
        ASSERT_NE(bound, std::end(kRoomBounds)) << "no bound for " << name;
        const cv::Mat map = lumis::loadPanorama(file).rgb;
        const lumis::EquirectGrid grid(map.cols, map.rows);
        const SphericalHarmonics sh = lumis::projectToSh(map, fullResolution());
        const SphericalHarmonics sh256 = lumis::projectToSh(map, maxWidth(256));
        const dvec3 flux = sh.coefficients[0] / kY00; // ∫ L dω
        double sum = 0.0, max = 0.0, sum256 = 0.0, worst_kernel = 0.0;
        constexpr int kNormals = 64;
        for (int t = 0; t < kNormals; ++t) {
            const dvec3 n = randomDirection(rng);
            const dvec3 e = bruteForceIrradiance(map, grid, n);
            const dvec3 e_sh = lumis::shIrradiance(sh, n);
            const double err = relativeError(e_sh, e);
            sum += err;
            max = std::max(max, err);
            sum256 += relativeError(lumis::shIrradiance(sh256, n), e);
            for (int c = 0; c < 3; ++c)
                worst_kernel = std::max(worst_kernel, std::abs(e_sh[c] - e[c]) / flux[c]);
        }
        std::cout << name << ": SH irradiance relative error mean " << sum / kNormals << ", max " << max
                  << ", max |dE| / flux " << worst_kernel << " (max_width 256: mean " << sum256 / kNormals << ")\n";
        EXPECT_LT(worst_kernel, 3.0 / 32.0 + 1e-3) << name; // + the brute force's own discretisation
        EXPECT_LT(sum / kNormals, bound->mean) << name;
        EXPECT_LT(sum256 / kNormals, bound->mean) << name;
    }
}

// ---- 5. A Cycles render of a diffuse sphere lit by forest.exr --------------------------------

// (x, y, z)_lumis = (−y, x, z)_blender (data/README.shared.md, "Axes").
dvec3 lumisFromBlender(const dvec3& b) { return {-b.y, b.x, b.z}; }

TEST(SphericalHarmonics, ShadesTheDiffuseSphereRenderLikeCycles)
{
    const std::string dir = std::string(LUMIS_DATA_DIR) + "/shading/";
    std::ifstream json_file(dir + "sphere_diffuse_forest.json");
    ASSERT_TRUE(json_file) << "missing " << dir << "sphere_diffuse_forest.json";
    const nlohmann::json meta = nlohmann::json::parse(json_file);
    const auto& cam = meta.at("camera");
    const auto& k = cam.at("intrinsics").at("K_opencv");
    const double fx = k[0][0].get<double>(), fy = k[1][1].get<double>();
    const double cx = k[0][2].get<double>(), cy = k[1][2].get<double>();
    // OpenCV pose in Blender's world: x_cam = R X + t; the camera centre is −Rᵀt.
    glm::dmat3 r_world_to_cam; // glm is column-major: r_world_to_cam[col][row]
    const auto& r = cam.at("extrinsics").at("opencv_R_world_to_cam");
    for (int row = 0; row < 3; ++row)
        for (int col = 0; col < 3; ++col)
            r_world_to_cam[col][row] = r[row][col].get<double>();
    const auto& tj = cam.at("extrinsics").at("opencv_t_world_to_cam");
    const dvec3 t(tj[0].get<double>(), tj[1].get<double>(), tj[2].get<double>());
    const glm::dmat3 cam_to_world = glm::transpose(r_world_to_cam);
    const dvec3 centre = lumisFromBlender(-(cam_to_world * t));
    const double albedo = meta.at("object").at("albedo_linear_rgb")[0].get<double>();

    // The Blender world texture is a valid lumis panorama as it is: the same pixel is the same
    // physical direction in both frames.
    const SphericalHarmonics sh =
        lumis::projectToSh(lumis::loadPanorama(std::string(LUMIS_DATA_DIR) + "/environments/forest.exr").rgb,
                           fullResolution());
    const cv::Mat render = lumis::readLinearImage(dir + "sphere_diffuse_forest.exr").rgb;

    std::vector<double> errors;
    for (int row = 0; row < render.rows; ++row)
        for (int col = 0; col < render.cols; ++col) {
            const dvec3 ray_cam((col - cx) / fx, (row - cy) / fy, 1.0);
            const dvec3 ray = glm::normalize(lumisFromBlender(cam_to_world * ray_cam));
            // |centre + s ray|² = 1 (unit sphere at the origin).
            const double b = glm::dot(centre, ray);
            const double disc = b * b - (glm::dot(centre, centre) - 1.0);
            if (disc <= 0.0)
                continue;
            const dvec3 n = centre + (-b - std::sqrt(disc)) * ray;
            if (glm::dot(n, -ray) < 0.1)
                continue; // the silhouette, where the pixel filter mixes in the background
            const dvec3 shaded = albedo / kPi * lumis::shIrradiance(sh, n);
            const cv::Vec3f p = render.at<cv::Vec3f>(row, col);
            errors.push_back(relativeError(shaded, dvec3(p[0], p[1], p[2])));
        }
    ASSERT_GT(errors.size(), 50000u) << "the sphere should fill much of the view: is the pose right?";
    std::sort(errors.begin(), errors.end());
    double mean = 0.0;
    for (double e : errors)
        mean += e / static_cast<double>(errors.size());
    const double median = errors[errors.size() / 2];
    std::cout << "diffuse sphere: " << errors.size() << " pixels, relative error median " << median << ", mean "
              << mean << ", max " << errors.back() << "\n";
    EXPECT_LT(median, 0.03);
    EXPECT_LT(mean, 0.04);
}

// ---- 6. NaN / Inf ----------------------------------------------------------------------------

TEST(SphericalHarmonics, NonFinitePixelsCountAsBlackAndAreCounted)
{
    cv::Mat map(512, 1024, CV_32FC3);
    cv::randu(map, cv::Scalar::all(0.0), cv::Scalar::all(3.0));
    cv::Mat zeroed = map.clone();
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    // Poles, the seam, neighbours inside one working block, and a whole block.
    const std::vector<std::array<int, 2>> bad = {{0, 0},     {1023, 0}, {0, 511},  {512, 256}, {513, 256},
                                                 {512, 257}, {700, 10}, {3, 300},  {1020, 400}};
    int count = 0;
    for (std::size_t p = 0; p < bad.size(); ++p) {
        const auto [i, j] = bad[p];
        cv::Vec3f& v = map.at<cv::Vec3f>(j, i);
        v[static_cast<int>(p % 3)] = p % 2 == 0 ? nan : (p % 4 == 1 ? inf : -inf);
        zeroed.at<cv::Vec3f>(j, i) = cv::Vec3f(0, 0, 0);
        ++count;
    }
    for (int j = 64; j < 72; ++j) // an 8 x 8 block, all bad
        for (int i = 128; i < 136; ++i) {
            map.at<cv::Vec3f>(j, i) = cv::Vec3f(inf, -inf, 1.0f);
            zeroed.at<cv::Vec3f>(j, i) = cv::Vec3f(0, 0, 0);
            ++count;
        }
    for (const int max_width : {0, 256, 128}) {
        long long nonfinite = -1;
        const SphericalHarmonics got = lumis::projectToSh(map, maxWidth(max_width), &nonfinite);
        const SphericalHarmonics want = lumis::projectToSh(zeroed, maxWidth(max_width));
        EXPECT_EQ(nonfinite, count) << "max_width " << max_width;
        for (std::size_t k = 0; k < 9; ++k)
            for (int c = 0; c < 3; ++c) {
                ASSERT_TRUE(std::isfinite(got.coefficients[k][c]));
                EXPECT_NEAR(got.coefficients[k][c], want.coefficients[k][c], 1e-6) << k << " at " << max_width;
            }
    }
    long long none = -1;
    lumis::projectToSh(zeroed, maxWidth(256), &none);
    EXPECT_EQ(none, 0);
}

// ---- 7. The window ---------------------------------------------------------------------------

TEST(SphericalHarmonics, WindowScalesBandsBySincFactors)
{
    SphericalHarmonics sh;
    for (std::size_t k = 0; k < 9; ++k)
        sh.coefficients[k] = dvec3(1.0 + static_cast<double>(k), -2.0, 0.5);
    EXPECT_EQ(maxDeviation(lumis::windowSh(sh, 0.0), sh), 0.0);
    const auto sinc = [](double x) { return std::sin(kPi * x) / (kPi * x); };
    const std::array<double, 3> factor = {1.0, sinc(1.0 / 3.0), sinc(2.0 / 3.0)};
    EXPECT_NEAR(factor[1], 0.827, 5e-4);
    EXPECT_NEAR(factor[2], 0.414, 1e-3);
    for (const double strength : {1.0, 2.5}) {
        const SphericalHarmonics w = lumis::windowSh(sh, strength);
        for (std::size_t k = 0; k < 9; ++k) {
            const double f = std::pow(factor[k == 0 ? 0 : k < 4 ? 1 : 2], strength);
            for (int c = 0; c < 3; ++c)
                EXPECT_NEAR(w.coefficients[k][c], f * sh.coefficients[k][c], 1e-15) << k;
        }
    }
}

// ---- 8. Bad input ----------------------------------------------------------------------------

void expectErrorMentioning(const cv::Mat& m, const std::string& words)
{
    try {
        lumis::projectToSh(m);
        ADD_FAILURE() << "no error for a map that should be rejected (" << words << ")";
    } catch (const lumis::Error& e) {
        EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
}

TEST(SphericalHarmonics, RejectsMapsThatAreNotEquirectangularFloatRgb)
{
    expectErrorMentioning(cv::Mat(), "empty");
    expectErrorMentioning(cv::Mat(64, 128, CV_8UC3, cv::Scalar::all(1)), "CV_32FC3");
    expectErrorMentioning(cv::Mat(64, 128, CV_32FC1, cv::Scalar::all(1)), "CV_32FC3");
    expectErrorMentioning(cv::Mat(64, 192, CV_32FC3, cv::Scalar::all(1)), "192x64");
    expectErrorMentioning(cv::Mat(65, 128, CV_32FC3, cv::Scalar::all(1)), "width = 2 x height");
}

// ---- Arithmetic and threads -------------------------------------------------------------------

TEST(SphericalHarmonics, OperatorsAndConcurrentProjectionsAgree)
{
    const cv::Mat big = renderFunction(1024, [](const dvec3& w) { return dvec3(1.0 + w.x, 2.0 - w.z * w.y, 0.5); });
    const cv::Mat small = renderFunction(258, [](const dvec3& w) { return dvec3(1.0 + w.x, 2.0 - w.z * w.y, 0.5); });
    const SphericalHarmonics a = lumis::projectToSh(big, fullResolution());
    const SphericalHarmonics b = lumis::projectToSh(small, fullResolution());
    EXPECT_LT(maxDeviation(a, b), 2e-3); // the same function, sampled at two sizes

    SphericalHarmonics s = a;
    s += b;
    s -= a;
    EXPECT_LT(maxDeviation(s, b), 1e-12);
    s *= 2.0;
    s -= b;
    EXPECT_LT(maxDeviation(s, b), 1e-12);

    std::vector<SphericalHarmonics> results(4);
    cv::parallel_for_(cv::Range(0, 4), [&](const cv::Range& range) {
        for (int r = range.start; r < range.end; ++r)
            results[static_cast<std::size_t>(r)] = lumis::projectToSh(r % 2 == 0 ? big : small, fullResolution());
    });
    for (std::size_t r = 0; r < 4; ++r)
        EXPECT_EQ(maxDeviation(results[r], r % 2 == 0 ? a : b), 0.0) << r;
}

} // namespace
