// The equirectangular mapping (docs/design.md, docs/conventions.md) against closed-form answers,
// pixel solid angles, the precomputed grid, and spherical caps against brute force.
#include <lumis/core/sphere/equirect.hpp>
#include <lumis/core/sphere/detail/equirect_grid.hpp>
#include <lumis/core/sphere/detail/spherical_cap.hpp>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace {

using glm::dvec2;
using glm::dvec3;
namespace eq = lumis::equirect;
constexpr double kPi = eq::kPi;

void expectDirNear(const dvec3& got, const dvec3& want, double tol, const std::string& what = "")
{
    EXPECT_NEAR(got.x, want.x, tol) << what;
    EXPECT_NEAR(got.y, want.y, tol) << what;
    EXPECT_NEAR(got.z, want.z, tol) << what;
}

// Angle between two directions, accurate at 0 and π (unlike acos of the dot product).
double angleBetween(const dvec3& a, const dvec3& b)
{
    return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

dvec3 randomDirection(std::mt19937_64& rng)
{
    std::normal_distribution<double> n(0.0, 1.0);
    for (;;) {
        const dvec3 d(n(rng), n(rng), n(rng));
        const double len = glm::length(d);
        if (len > 1e-6)
            return d / len;
    }
}

// --- Closed-form directions -----------------------------------------------------------------

TEST(EquirectMapping, AxesLandWhereDesignMdSays)
{
    constexpr double tol = 1e-15;
    expectDirNear(eq::directionFromUv(0.5, 0.5), {0, 1, 0}, tol, "image centre looks along +Y");
    expectDirNear(eq::directionFromUv(0.75, 0.5), {1, 0, 0}, tol, "u = 0.75 looks along +X");
    expectDirNear(eq::directionFromUv(0.25, 0.5), {-1, 0, 0}, tol, "u = 0.25 looks along -X");
    expectDirNear(eq::directionFromUv(0.0, 0.5), {0, -1, 0}, tol, "the seam u = 0 looks along -Y");
    expectDirNear(eq::directionFromUv(1.0, 0.5), {0, -1, 0}, tol, "the seam u = 1 looks along -Y");
    expectDirNear(eq::directionFromUv(1.0 - 1e-12, 0.5), {0, -1, 0}, 1e-11, "u -> 1 looks along -Y");
    expectDirNear(eq::directionFromUv(1e-12, 0.5), {0, -1, 0}, 1e-11, "u -> 0 looks along -Y");
    expectDirNear(eq::directionFromUv(0.5, 0.0), {0, 0, 1}, tol, "v = 0 is the zenith +Z");
    expectDirNear(eq::directionFromUv(0.3, 1e-12), {0, 0, 1}, 1e-11, "v -> 0 is +Z for any u");
    expectDirNear(eq::directionFromUv(0.5, 1.0), {0, 0, -1}, tol, "v = 1 is the nadir -Z");
    // Just either side of the seam, x has opposite signs: u slightly above 0 turns towards -X.
    EXPECT_LT(eq::directionFromUv(0.01, 0.5).x, 0.0);
    EXPECT_GT(eq::directionFromUv(0.99, 0.5).x, 0.0);
}

TEST(EquirectMapping, ObliqueDirections)
{
    const double s = std::sqrt(0.5);
    // (u, v) = (0.625, 0.25): az = +45° (between +Y and +X), el = +45°.
    expectDirNear(eq::directionFromUv(0.625, 0.25), {0.5, 0.5, s}, 1e-15);
    // (u, v) = (0.375, 0.75): az = -45° (between +Y and -X), el = -45°.
    expectDirNear(eq::directionFromUv(0.375, 0.75), {-0.5, 0.5, -s}, 1e-15);
    // (u, v) = (0.125, 1/3): az = -135°, el = 30°.
    expectDirNear(eq::directionFromUv(0.125, 1.0 / 3.0), {-0.5 * s * std::sqrt(3.0), -0.5 * s * std::sqrt(3.0), 0.5},
                  1e-15);
}

TEST(EquirectMapping, PixelCentresOfA2048x1024Panorama)
{
    constexpr int W = 2048, H = 1024;
    // Pixel (i, j) has u = (i + 0.5) / W: the image centre u = 0.5 is the corner shared by
    // pixels 1023 and 1024, i.e. fractional pixel coordinate i = 1023.5.
    expectDirNear(eq::directionFromPixel(1023.5, 511.5, W, H), {0, 1, 0}, 1e-15);
    expectDirNear(eq::directionFromPixel(1535.5, 511.5, W, H), {1, 0, 0}, 1e-15);
    expectDirNear(eq::directionFromPixel(511.5, 511.5, W, H), {-1, 0, 0}, 1e-15);
    expectDirNear(eq::directionFromPixel(-0.5, 511.5, W, H), {0, -1, 0}, 1e-15);
    expectDirNear(eq::directionFromPixel(1023.5, -0.5, W, H), {0, 0, 1}, 1e-15);
    expectDirNear(eq::directionFromPixel(1023.5, H - 0.5, W, H), {0, 0, -1}, 1e-15);
    // The top-left pixel centre: az = 2π(0.5/W − 0.5) ≈ −180°, el = π(0.5 − 0.5/H) ≈ 90°.
    const dvec3 d = eq::directionFromPixel(0, 0, W, H);
    EXPECT_NEAR(eq::azimuthOf(d), 2 * kPi * (0.5 / W - 0.5), 1e-12);
    EXPECT_NEAR(eq::elevationOf(d), kPi * (0.5 - 0.5 / H), 1e-12);
}

TEST(EquirectMapping, AzimuthAndElevationOfTheAxes)
{
    EXPECT_DOUBLE_EQ(eq::azimuthOf({0, 1, 0}), 0.0);
    EXPECT_DOUBLE_EQ(eq::azimuthOf({1, 0, 0}), kPi / 2);
    EXPECT_DOUBLE_EQ(eq::azimuthOf({-1, 0, 0}), -kPi / 2);
    EXPECT_DOUBLE_EQ(eq::azimuthOf({0, -1, 0}), kPi); // (−π, π]: the seam is +π
    EXPECT_DOUBLE_EQ(eq::azimuthOf({0, 0, 1}), 0.0);  // poles: zero by definition
    EXPECT_DOUBLE_EQ(eq::azimuthOf({0, 0, -1}), 0.0);
    // Signed zeros must not leave the range (−π, π] or give a pole an azimuth.
    EXPECT_DOUBLE_EQ(eq::azimuthOf({-0.0, -1, 0}), kPi);
    EXPECT_DOUBLE_EQ(eq::azimuthOf({-0.0, -1, 0.5}), kPi);
    EXPECT_DOUBLE_EQ(eq::azimuthOf({0.0, -0.0, 1}), 0.0);
    EXPECT_DOUBLE_EQ(eq::azimuthOf({-0.0, -0.0, -1}), 0.0);
    for (const dvec3& horizontal : {dvec3(1, 0, 0), dvec3(-1, 0, 0), dvec3(0, 1, 0), dvec3(0, -1, 0)})
        EXPECT_DOUBLE_EQ(eq::elevationOf(horizontal), 0.0);
    EXPECT_DOUBLE_EQ(eq::elevationOf({0, 0, 1}), kPi / 2);
    EXPECT_DOUBLE_EQ(eq::elevationOf({0, 0, -1}), -kPi / 2);
    EXPECT_DOUBLE_EQ(eq::elevationOf({0, 0, 5}), kPi / 2); // not unit length
    EXPECT_NEAR(eq::elevationOf({3, 4, 5}), kPi / 4, 1e-15);
    EXPECT_NEAR(eq::degrees(eq::azimuthOf({1, 1, 0})), 45.0, 1e-12);
    EXPECT_NEAR(eq::radians(180.0), kPi, 1e-15);
}

TEST(EquirectMapping, UvOfTheAxesAndTheSeam)
{
    const auto expectUv = [](const dvec3& d, double u, double v) {
        const dvec2 uv = eq::uvFromDirection(d);
        EXPECT_NEAR(uv.x, u, 1e-15) << d.x << ", " << d.y << ", " << d.z;
        EXPECT_NEAR(uv.y, v, 1e-15) << d.x << ", " << d.y << ", " << d.z;
    };
    expectUv({0, 1, 0}, 0.5, 0.5);
    expectUv({1, 0, 0}, 0.75, 0.5);
    expectUv({-1, 0, 0}, 0.25, 0.5);
    expectUv({0, -1, 0}, 0.0, 0.5); // the seam is u = 0, never u = 1
    expectUv({0, 0, 1}, 0.5, 0.0);
    expectUv({0, 0, -1}, 0.5, 1.0);
    // Either side of the seam, and signed zeros on it: u stays in [0, 1).
    for (const dvec3& d : {dvec3(0.0, -1, 0), dvec3(-0.0, -1, 0), dvec3(1e-300, -1, 0), dvec3(-1e-300, -1, 0),
                           dvec3(1e-17, -1, 0.3), dvec3(-1e-17, -1, -0.3)}) {
        const double u = eq::uvFromDirection(d).x;
        EXPECT_GE(u, 0.0);
        EXPECT_LT(u, 1.0);
        EXPECT_TRUE(u < 1e-15 || u > 1.0 - 1e-15) << u;
    }
}

TEST(EquirectMapping, DirectionUvRoundTripsIncludingPolesAndSeam)
{
    std::mt19937_64 rng(7);
    std::vector<dvec3> dirs;
    for (int k = 0; k < 20000; ++k)
        dirs.push_back(randomDirection(rng));
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (int k = 0; k < 2000; ++k) {
        const double e = std::pow(10.0, -1.0 - 14.0 * (unit(rng) + 1.0) / 2.0); // 1e-1 .. 1e-15
        // Near the poles.
        dirs.push_back(glm::normalize(dvec3(e * unit(rng), e * unit(rng), k % 2 ? 1.0 : -1.0)));
        // Near the seam (−Y), on both sides.
        dirs.push_back(glm::normalize(dvec3(e * unit(rng), -1.0, unit(rng))));
    }
    for (const dvec3& d : dirs) {
        const dvec2 uv = eq::uvFromDirection(d);
        ASSERT_GE(uv.x, 0.0);
        ASSERT_LT(uv.x, 1.0);
        ASSERT_GE(uv.y, 0.0);
        ASSERT_LE(uv.y, 1.0);
        const dvec3 back = eq::directionFromUv(uv.x, uv.y);
        ASSERT_LT(angleBetween(back, d), 1e-14) << d.x << ", " << d.y << ", " << d.z;
        ASSERT_NEAR(glm::length(back), 1.0, 1e-15);
    }
}

TEST(EquirectMapping, PixelDirectionUvRoundTrips)
{
    constexpr int W = 2048, H = 1024;
    std::mt19937_64 rng(8);
    std::uniform_real_distribution<double> ri(-0.5, W - 0.5), rj(-0.5, H - 0.5);
    for (int k = 0; k < 20000; ++k) {
        double i = ri(rng), j = rj(rng);
        if (k < 200) // hard rows and columns: the pole rows and the seam columns
            j = (k % 4 == 0) ? 0.0 : (k % 4 == 1) ? H - 1.0 : j;
        if (k >= 200 && k < 400)
            i = (k % 2 == 0) ? 0.0 : W - 1.0;
        const dvec2 uv = eq::uvFromDirection(eq::directionFromPixel(i, j, W, H));
        const double u = (i + 0.5) / W, v = (j + 0.5) / H;
        ASSERT_NEAR(uv.y, v, 1e-13) << i << ", " << j;
        double du = std::abs(uv.x - u);
        du = std::min(du, 1.0 - du); // u = 0 and u = 1 are the same column line
        ASSERT_LT(du, 1e-12) << i << ", " << j;
    }
}

// --- Pixel solid angles ----------------------------------------------------------------------

TEST(EquirectSolidAngle, SumsToFourPi)
{
    const int sizes[][2] = {{2, 1}, {4, 2}, {6, 3}, {5, 3}, {7, 4}, {10, 5}, {64, 32},
                            {1023, 511}, {1024, 512}, {2048, 1024}, {8192, 4096}};
    for (const auto& s : sizes) {
        const int w = s[0], h = s[1];
        double sum = 0.0;
        for (int j = 0; j < h; ++j)
            sum += w * eq::pixelSolidAngle(j, w, h);
        EXPECT_NEAR(sum / (4 * kPi), 1.0, 1e-12) << w << "x" << h;
    }
}

TEST(EquirectSolidAngle, MatchesTheMidpointFormOfDesignMd)
{
    // Exact (2π/W)(sin el_top − sin el_bottom) = (2π/W)·2 sin(Δ/2) cos el, Δ = π/H; the midpoint
    // form (2π/W)(π/H) cos el is larger by the factor (Δ/2)/sin(Δ/2) ≈ 1 + Δ²/24 in every row:
    // 1.6e-6 at H = 512, 3.9e-7 at H = 1024.
    for (int h : {512, 1024}) {
        const int w = 2 * h;
        const double delta = kPi / h;
        const double expected = delta * delta / 24.0;
        for (int j = 0; j < h; ++j) {
            const double el = kPi * (0.5 - (j + 0.5) / h);
            const double midpoint = (2 * kPi / w) * (kPi / h) * std::cos(el);
            const double exact = eq::pixelSolidAngle(j, w, h);
            const double rel = (midpoint - exact) / exact;
            ASSERT_NEAR(rel, expected, 1e-3 * expected + 1e-12) << "H = " << h << ", row " << j;
            ASSERT_LT(rel, h == 512 ? 2e-6 : 1e-6) << "H = " << h << ", row " << j;
        }
    }
}

TEST(EquirectSolidAngle, SymmetricAboutTheHorizonAndLargestThere)
{
    constexpr int W = 14, H = 7;
    for (int j = 0; j < H; ++j)
        EXPECT_NEAR(eq::pixelSolidAngle(j, W, H), eq::pixelSolidAngle(H - 1 - j, W, H), 1e-15);
    for (int j = 0; j < H / 2; ++j)
        EXPECT_LT(eq::pixelSolidAngle(j, W, H), eq::pixelSolidAngle(j + 1, W, H));
}

// --- The precomputed grid --------------------------------------------------------------------

TEST(EquirectGrid, MatchesTheMappingForEveryPixel)
{
    lumis::EquirectGrid grid;
    const int sizes[][2] = {{16, 8}, {6, 3}, {7, 5}, {2, 1}};
    for (const auto& s : sizes) {
        const int w = s[0], h = s[1];
        grid.resize(w, h);
        ASSERT_EQ(grid.width(), w);
        ASSERT_EQ(grid.height(), h);
        for (int j = 0; j < h; ++j) {
            EXPECT_DOUBLE_EQ(grid.solidAngle(j), eq::pixelSolidAngle(j, w, h));
            const double el = kPi * (0.5 - (j + 0.5) / h);
            EXPECT_NEAR(grid.sinElevation(j), std::sin(el), 1e-15);
            EXPECT_NEAR(grid.cosElevation(j), std::cos(el), 1e-15);
            for (int i = 0; i < w; ++i) {
                expectDirNear(grid.direction(i, j), eq::directionFromPixel(i, j, w, h), 1e-15,
                              std::to_string(w) + "x" + std::to_string(h) + " pixel " + std::to_string(i) +
                                  ", " + std::to_string(j));
                const double az = 2 * kPi * ((i + 0.5) / w - 0.5);
                EXPECT_NEAR(grid.sinAzimuth(i), std::sin(az), 1e-15);
                EXPECT_NEAR(grid.cosAzimuth(i), std::cos(az), 1e-15);
            }
        }
    }
    // Back to an earlier size: the tables follow.
    grid.resize(16, 8);
    expectDirNear(grid.direction(15, 7), eq::directionFromPixel(15, 7, 16, 8), 1e-15);
    const lumis::EquirectGrid constructed(6, 3);
    expectDirNear(constructed.direction(5, 2), eq::directionFromPixel(5, 2, 6, 3), 1e-15);
}

// --- Spherical caps against brute force -------------------------------------------------------

struct CapCase {
    dvec3 centre; // need not be unit length
    double radius;
    std::string what;
};

// Compares sphericalCapSpans with the brute-force set {pixels whose centre is within `radius`},
// allowing disagreement only within `slack` radians of the boundary. Returns the pixel count.
int checkCapAgainstBruteForce(const lumis::EquirectGrid& grid, const CapCase& c, double slack = 1e-9)
{
    const int w = grid.width(), h = grid.height();
    std::vector<lumis::RowSpan> spans;
    spans.push_back({-1, -1, -1}); // must be cleared
    lumis::sphericalCapSpans(grid, c.centre, c.radius, spans);

    std::vector<int> hits(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 0);
    std::vector<bool> row_seen(static_cast<std::size_t>(h), false);
    for (const lumis::RowSpan& s : spans) {
        EXPECT_GE(s.row, 0) << c.what;
        EXPECT_LT(s.row, h) << c.what;
        EXPECT_GE(s.first, 0) << c.what;
        EXPECT_LT(s.first, w) << c.what;
        EXPECT_GE(s.count, 1) << c.what;
        EXPECT_LE(s.count, w) << c.what;
        if (s.row < 0 || s.row >= h || s.first < 0 || s.first >= w || s.count < 1 || s.count > w)
            return -1;
        EXPECT_FALSE(row_seen[static_cast<std::size_t>(s.row)]) << c.what << ": row " << s.row << " twice";
        row_seen[static_cast<std::size_t>(s.row)] = true;
    }
    lumis::forEachPixel(spans, w, [&](int i, int j) { ++hits[static_cast<std::size_t>(j * w + i)]; });

    const dvec3 centre = glm::normalize(c.centre);
    int inside = 0, mismatches = 0;
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
            const int n = hits[static_cast<std::size_t>(j * w + i)];
            EXPECT_LE(n, 1) << c.what << ": pixel (" << i << ", " << j << ") listed " << n << " times";
            const double dist = angleBetween(centre, grid.direction(i, j));
            const bool want = dist <= c.radius;
            inside += n > 0;
            if (want != (n > 0) && std::abs(dist - c.radius) > slack && mismatches++ < 5)
                ADD_FAILURE() << c.what << " (grid " << w << "x" << h << ", radius " << c.radius
                              << "): pixel (" << i << ", " << j << ") at distance " << dist
                              << (want ? " is missing" : " should not be listed");
        }
    return inside;
}

std::vector<CapCase> hardCapCases()
{
    const double d = kPi / 180.0;
    std::vector<CapCase> cases = {
        {{0, 0, 1}, 10 * d, "centred exactly on the north pole"},
        {{0, 0, -1}, 10 * d, "centred exactly on the south pole"},
        {{0, 0, 1}, 90 * d, "northern hemisphere"},
        {{0, 0, -1}, 179 * d, "almost everything, from the south pole"},
        {{0, 0, 1}, 0.5 * d, "tiny cap on the north pole"},
        {{0.3, 0.2, 2.0}, 25 * d, "contains the north pole, off centre"},
        {{-0.1, 0.4, -1.5}, 30 * d, "contains the south pole, off centre"},
        {eq::directionFromAngles(1.0, kPi / 2 - 1e-12), 5 * d, "a hair off the north pole"},
        {eq::directionFromAngles(-2.0, -kPi / 2 + 1e-9), 20 * d, "a hair off the south pole"},
        {{0, -1, 0}, 5 * d, "centred on the seam"},
        {{0.02, -1, 0.1}, 20 * d, "crossing the seam from the +X side"},
        {{-0.02, -1, -0.3}, 20 * d, "crossing the seam from the -X side"},
        {{0, -1, 0.9}, 60 * d, "crossing the seam and the north pole"},
        {{1, 0, 0}, 90 * d, "hemisphere around +X"},
        {{0, 1, 0}, 179.9 * d, "everything but a speck behind"},
        {{0, 1, 0}, kPi, "radius exactly pi"},
        {{0.2, 0.3, 0.4}, 4.0, "radius above pi"},
        {{0.2, 0.3, 0.4}, 0.0, "radius zero off-grid"},
        {{0.2, 0.3, 0.4}, 1e-6, "tiny radius off-grid"},
        {{0, 1, 0}, 1e-5, "tiny radius at the image centre"},
    };
    return cases;
}

TEST(SphericalCapSpans, HardCasesMatchBruteForce)
{
    const int sizes[][2] = {{64, 32}, {6, 3}, {37, 19}, {360, 180}};
    for (const auto& s : sizes) {
        const lumis::EquirectGrid grid(s[0], s[1]);
        for (const CapCase& c : hardCapCases())
            checkCapAgainstBruteForce(grid, c);
    }
}

TEST(SphericalCapSpans, WholeSphereAndEmptyCases)
{
    const lumis::EquirectGrid grid(32, 16);
    EXPECT_EQ(checkCapAgainstBruteForce(grid, {{0, 0, 1}, kPi, "pi"}), 32 * 16);
    EXPECT_EQ(checkCapAgainstBruteForce(grid, {{1, 2, 3}, 10.0, "10 rad"}), 32 * 16);
    EXPECT_EQ(checkCapAgainstBruteForce(grid, {{1, 2, 3}, 1e-7, "tiny off-grid"}), 0);

    std::vector<lumis::RowSpan> spans = {{0, 0, 1}};
    lumis::sphericalCapSpans(grid, {0, 1, 0}, -0.1, spans);
    EXPECT_TRUE(spans.empty()) << "negative radius";
    lumis::sphericalCapSpans(grid, {0, 1, 0}, std::numeric_limits<double>::quiet_NaN(), spans);
    EXPECT_TRUE(spans.empty()) << "NaN radius";
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    lumis::sphericalCapSpans(grid, {nan, 1, 0}, 0.5, spans);
    EXPECT_TRUE(spans.empty()) << "NaN centre";
    lumis::sphericalCapSpans(grid, {inf, 1, 0}, 0.5, spans);
    EXPECT_TRUE(spans.empty()) << "infinite centre";
    lumis::sphericalCapSpans(lumis::EquirectGrid(), {0, 1, 0}, 0.5, spans);
    EXPECT_TRUE(spans.empty()) << "empty grid";
}

TEST(SphericalCapSpans, TinyCapOnAPixelCentreHoldsExactlyThatPixel)
{
    // Smaller than a pixel, centred exactly on pixel centres, including the pole rows and the
    // seam columns.
    const lumis::EquirectGrid grid(64, 32);
    const int pixels[][2] = {{0, 0}, {63, 0}, {0, 31}, {63, 31}, {31, 15}, {32, 16}, {0, 15}, {63, 16}, {17, 1}};
    for (const auto& p : pixels) {
        for (double r : {1e-6, 1e-3}) {
            const CapCase c{grid.direction(p[0], p[1]), r,
                            "pixel " + std::to_string(p[0]) + ", " + std::to_string(p[1])};
            EXPECT_EQ(checkCapAgainstBruteForce(grid, c), 1) << c.what << ", radius " << r;
            std::vector<lumis::RowSpan> spans;
            lumis::sphericalCapSpans(grid, c.centre, r, spans);
            ASSERT_EQ(spans.size(), 1u) << c.what;
            EXPECT_EQ(spans[0].row, p[1]);
            EXPECT_EQ(spans[0].first, p[0]);
            EXPECT_EQ(spans[0].count, 1);
        }
    }
}

TEST(SphericalCapSpans, RandomCapsMatchBruteForce)
{
    std::mt19937_64 rng(9);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const int sizes[][2] = {{128, 64}, {75, 37}, {6, 3}};
    for (const auto& s : sizes) {
        const lumis::EquirectGrid grid(s[0], s[1]);
        for (int k = 0; k < 300; ++k) {
            dvec3 centre = randomDirection(rng);
            if (k % 10 == 1) // pushed towards a pole
                centre = glm::normalize(dvec3(centre.x * 1e-3, centre.y * 1e-3, centre.z >= 0 ? 1.0 : -1.0));
            if (k % 10 == 2) // pushed towards the seam
                centre = glm::normalize(dvec3(centre.x * 1e-3, -std::abs(centre.y) - 0.5, centre.z));
            if (k % 10 == 3) // a pixel centre exactly
                centre = grid.direction(static_cast<int>(unit(rng) * s[0]) % s[0],
                                        static_cast<int>(unit(rng) * s[1]) % s[1]);
            double radius = 0.0;
            switch (k % 4) {
            case 0: radius = unit(rng) * kPi; break;                              // any size
            case 1: radius = std::pow(10.0, -6.0 + 5.0 * unit(rng)); break;       // 1e-6 .. 0.1
            case 2: radius = kPi - std::pow(10.0, -4.0 + 4.0 * unit(rng)); break; // close to π
            default: radius = unit(rng) * 0.5; break;
            }
            std::ostringstream what;
            what << "random cap " << k << " centre (" << centre.x << ", " << centre.y << ", " << centre.z << ")";
            checkCapAgainstBruteForce(grid, {centre, radius, what.str()});
        }
    }
}

} // namespace
