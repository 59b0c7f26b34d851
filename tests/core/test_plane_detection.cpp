// Plane detection on analytic scenes (room: floor, two walls, table; 5 mm noise, 10 % outliers):
// accuracy against the true planes, classification, polygon and extent, connectivity, and
// degenerate inputs that must give 0 or 1 plane without crashing.
#include <lumis/core/error.hpp>
#include <lumis/core/geometry/plane_detection.hpp>
#include "support/plane_scene.hpp"

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <numbers>

namespace {

using lumis::Plane;
using lumis::PlaneType;
using lumis::test::Patch;

double angleDeg(const glm::dvec3& a, const glm::dvec3& b)
{
    return std::acos(std::clamp(glm::dot(glm::normalize(a), glm::normalize(b)), -1.0, 1.0)) * 180.0 / std::numbers::pi;
}

// The detected plane facing like `truth` whose offset is closest to it (nullptr if none).
const Plane* find(const std::vector<Plane>& planes, const Patch& truth)
{
    const Plane* best = nullptr;
    for (const Plane& p : planes)
        if (angleDeg(p.normal, truth.normal()) < 5.0 &&
            (!best || std::abs(p.offset - truth.offset()) < std::abs(best->offset - truth.offset())))
            best = &p;
    return best;
}

double polygonArea(const std::vector<glm::dvec2>& poly)
{
    double a = 0.0;
    for (std::size_t i = 0; i < poly.size(); ++i)
        a += poly[i].x * poly[(i + 1) % poly.size()].y - poly[(i + 1) % poly.size()].x * poly[i].y;
    return 0.5 * a;
}

TEST(PlaneDetection, RoomPlanesAreAccurateAndClassified)
{
    const lumis::test::PlaneScene scene = lumis::test::roomScene(40000);
    const std::vector<Plane> planes = lumis::detectPlanes(scene.cloud);
    ASSERT_EQ(planes.size(), 4u);
    const PlaneType expected[] = {PlaneType::HorizontalUp, PlaneType::Vertical, PlaneType::Vertical,
                                  PlaneType::HorizontalUp};
    const char* names[] = {"floor", "wall x", "wall y", "table"};
    for (std::size_t i = 0; i < scene.patches.size(); ++i) {
        const Patch& truth = scene.patches[i];
        const Plane* p = find(planes, truth);
        ASSERT_NE(p, nullptr) << names[i];
        const double angle = angleDeg(p->normal, truth.normal());
        const double offset = std::abs(p->offset - truth.offset());
        std::cout << "[ measured ] " << names[i] << ": normal error " << angle << " deg, offset error "
                  << offset * 1e3 << " mm, rms " << p->rms_distance * 1e3 << " mm, inliers " << p->inliers << " of "
                  << truth.count << '\n';
        EXPECT_LT(angle, 0.5) << names[i];
        EXPECT_LT(offset, 0.002) << names[i];
        EXPECT_NEAR(p->rms_distance, 0.005, 0.001) << names[i];
        EXPECT_EQ(p->type, expected[i]) << names[i];
        EXPECT_NEAR(glm::length(p->normal), 1.0, 1e-12);
        // Facing the sensor (inside the room).
        EXPECT_GT(glm::dot(p->normal, scene.cloud.sensor) - p->offset, 0.0) << names[i];
        EXPECT_GT(p->inliers, truth.count * 9 / 10) << names[i];
    }
}

TEST(PlaneDetection, TablePoseExtentAndPolygonMatchTheTruth)
{
    const lumis::test::PlaneScene scene = lumis::test::roomScene(40000);
    const std::vector<Plane> planes = lumis::detectPlanes(scene.cloud);
    const Plane* table = find(planes, scene.patches[3]);
    ASSERT_NE(table, nullptr);
    EXPECT_NEAR(table->centre.x, 0.8, 0.02);
    EXPECT_NEAR(table->centre.y, -0.8, 0.02);
    EXPECT_NEAR(table->centre.z, 0.75, 0.002);
    EXPECT_NEAR(table->extent.x, 1.2, 0.04);
    EXPECT_NEAR(table->extent.y, 0.8, 0.04);
    EXPECT_NEAR(polygonArea(table->polygon), 0.96, 0.05); // positive: counter-clockwise
    // Right-handed orthonormal pose; local X along the longer (1.2 m, world X) side; Z = normal.
    const glm::dmat3& r = table->orientation;
    EXPECT_NEAR(glm::determinant(r), 1.0, 1e-9);
    EXPECT_NEAR(glm::dot(r[0], r[1]), 0.0, 1e-9);
    EXPECT_NEAR(glm::length(r[2] - table->normal), 0.0, 1e-9);
    EXPECT_GT(std::abs(r[0].x), 0.999);
    ASSERT_EQ(table->polygon.size(), table->polygon_world.size());
    for (std::size_t i = 0; i < table->polygon.size(); ++i) {
        const glm::dvec3& w = table->polygon_world[i];
        EXPECT_NEAR(glm::dot(table->normal, w), table->offset, 1e-9);
        EXPECT_NEAR(glm::length(table->centre + table->polygon[i].x * r[0] + table->polygon[i].y * r[1] - w), 0.0, 1e-9);
        EXPECT_LE(std::abs(table->polygon[i].x), table->extent.x / 2 + 1e-6);
        EXPECT_LE(std::abs(table->polygon[i].y), table->extent.y / 2 + 1e-6);
        EXPECT_NEAR(std::max(std::abs(w.x - 0.8) / 0.6, std::abs(w.y + 0.8) / 0.4), 1.0, 0.06); // on the rim
    }
    const Plane* floor = find(planes, scene.patches[0]);
    ASSERT_NE(floor, nullptr);
    EXPECT_NEAR(floor->extent.x, 4.0, 0.05);
    EXPECT_NEAR(floor->extent.y, 4.0, 0.05);
}

TEST(PlaneDetection, SlicesThroughOutliersAreNotPlanes)
{
    // 100k points: 10k outliers put ~200 points in any 4 cm band; a low min_inliers must still
    // give the four surfaces only (connectivity cap and density test).
    lumis::PlaneDetectionOptions o;
    o.min_inliers = 100;
    const std::vector<Plane> planes = lumis::detectPlanes(lumis::test::roomScene(100000).cloud, o);
    EXPECT_EQ(planes.size(), 4u);
    for (const Plane& p : planes) EXPECT_NE(p.type, PlaneType::Other);
}

TEST(PlaneDetection, TwoTablesAtOneHeightStayTwoPlanes)
{
    const Patch a{{-1.0, 0, 0.75}, {0.5, 0, 0}, {0, 0.5, 0}, 3000};
    const Patch b{{0.5, 0, 0.75}, {0.5, 0, 0}, {0, 0.5, 0}, 3000}; // 0.5 m gap
    const auto scene = lumis::test::samplePatches({lumis::test::floorPatch(8000), a, b}, 0.005, 1000, {-2, -2, 0},
                                                  {2, 2, 2}, 3);
    const std::vector<Plane> planes = lumis::detectPlanes(scene.cloud);
    ASSERT_EQ(planes.size(), 3u);
    int tables = 0;
    for (const Plane& p : planes)
        if (std::abs(p.offset - 0.75) < 0.01) {
            ++tables;
            EXPECT_NEAR(p.extent.x, 1.0, 0.04);
            EXPECT_NEAR(p.extent.y, 1.0, 0.04);
            EXPECT_TRUE(std::abs(p.centre.x + 1.0) < 0.03 || std::abs(p.centre.x - 0.5) < 0.03) << p.centre.x;
        }
    EXPECT_EQ(tables, 2);

    lumis::PlaneDetectionOptions joined;
    joined.keep_largest_cluster = false; // without connectivity both tops (and stray points) are one plane
    int joined_tables = 0;
    for (const Plane& p : lumis::detectPlanes(scene.cloud, joined))
        if (std::abs(p.offset - 0.75) < 0.01) {
            ++joined_tables;
            EXPECT_GT(p.extent.x, 2.45);
        }
    EXPECT_EQ(joined_tables, 1);
}

TEST(PlaneDetection, BoxOnTheFloorGivesTopAndSides)
{
    // A 0.8 × 0.6 × 0.5 m box at the origin: top and the two sides seen from the sensor.
    const Patch top{{0, 0, 0.5}, {0.4, 0, 0}, {0, 0.3, 0}, 2000};
    const Patch front{{0, -0.3, 0.25}, {0.4, 0, 0}, {0, 0, 0.25}, 1700}; // normal −Y
    const Patch side{{0.4, 0, 0.25}, {0, 0.3, 0}, {0, 0, 0.25}, 1300};    // normal +X
    const Patch floor{{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, 8000};
    const auto scene = lumis::test::samplePatches({floor, top, front, side}, 0.005, 1300, {-2, -2, 0}, {2, 2, 2}, 5,
                                                  {1.5, -1.5, 1.5});
    const std::vector<Plane> planes = lumis::detectPlanes(scene.cloud);
    ASSERT_EQ(planes.size(), 4u);
    for (const Patch& truth : scene.patches) {
        const Plane* p = find(planes, truth);
        ASSERT_NE(p, nullptr);
        EXPECT_LT(angleDeg(p->normal, truth.normal()), 0.5);
        EXPECT_LT(std::abs(p->offset - truth.offset()), 0.002);
        EXPECT_EQ(p->type, std::abs(truth.normal().z) > 0.5 ? PlaneType::HorizontalUp : PlaneType::Vertical);
    }
}

TEST(PlaneDetection, ClassificationUsesTheAngleTolerance)
{
    auto tilted = [](double deg) {
        const double r = deg * std::numbers::pi / 180.0;
        return glm::dvec3(std::sin(r), 0.0, std::cos(r));
    };
    EXPECT_EQ(lumis::classifyPlane(tilted(0), 10), PlaneType::HorizontalUp);
    EXPECT_EQ(lumis::classifyPlane(tilted(9.9), 10), PlaneType::HorizontalUp);
    EXPECT_EQ(lumis::classifyPlane(tilted(10.1), 10), PlaneType::Other);
    EXPECT_EQ(lumis::classifyPlane(tilted(45), 10), PlaneType::Other);
    EXPECT_EQ(lumis::classifyPlane(tilted(80.1), 10), PlaneType::Vertical);
    EXPECT_EQ(lumis::classifyPlane(tilted(90), 10), PlaneType::Vertical);
    EXPECT_EQ(lumis::classifyPlane(tilted(99.9), 10), PlaneType::Vertical);
    EXPECT_EQ(lumis::classifyPlane(tilted(175), 10), PlaneType::HorizontalDown);
}

TEST(PlaneDetection, CeilingSeenFromBelowFacesDown)
{
    const Patch ceiling{{0, 0, 2.5}, {2, 0, 0}, {0, 2, 0}, 3000};
    const auto scene = lumis::test::samplePatches({ceiling}, 0.005, 0, {}, {}, 9, {0, 0, 1.5});
    const std::vector<Plane> planes = lumis::detectPlanes(scene.cloud);
    ASSERT_EQ(planes.size(), 1u);
    EXPECT_EQ(planes[0].type, PlaneType::HorizontalDown);
    EXPECT_NEAR(planes[0].offset, -2.5, 0.002);
}

TEST(PlaneDetection, DegenerateInputsGiveNoPlaneOrOne)
{
    lumis::PointCloud cloud;
    lumis::PlaneDetectionOptions small;
    small.min_inliers = 3;
    EXPECT_TRUE(lumis::detectPlanes(cloud).empty());
    EXPECT_TRUE(lumis::detectPlanes(cloud, small).empty());
    cloud.points = {{0, 0, 0}};
    EXPECT_TRUE(lumis::detectPlanes(cloud, small).empty());
    cloud.points = {{0, 0, 0}, {1, 0, 0}};
    EXPECT_TRUE(lumis::detectPlanes(cloud, small).empty());
    cloud.points = {{0, 0, 1}, {1, 0, 1}, {0, 1, 1}};
    EXPECT_TRUE(lumis::detectPlanes(cloud, small).empty()); // 1 m apart: not a connected surface
    small.keep_largest_cluster = false;                      // without connectivity: exactly their plane
    std::vector<Plane> three = lumis::detectPlanes(cloud, small);
    ASSERT_EQ(three.size(), 1u);
    EXPECT_NEAR(three[0].normal.z, -1.0, 1e-12); // faces the sensor at the origin, below
    EXPECT_NEAR(three[0].offset, -1.0, 1e-12);
    EXPECT_EQ(three[0].polygon.size(), 3u);
    EXPECT_TRUE(lumis::detectPlanes(cloud).empty()); // default min_inliers

    // Collinear (exact and noisy), duplicates, all NaN/Inf.
    std::mt19937_64 rng(1);
    std::normal_distribution<double> g(0.0, 0.002);
    cloud.points.clear();
    for (int i = 0; i < 1000; ++i) cloud.points.push_back(glm::dvec3(i * 0.01, i * 0.02, 0.5));
    EXPECT_TRUE(lumis::detectPlanes(cloud).empty());
    for (auto& p : cloud.points) p += glm::dvec3(g(rng), g(rng), g(rng));
    EXPECT_TRUE(lumis::detectPlanes(cloud).empty());
    cloud.points.assign(1000, glm::dvec3(1, 2, 3));
    EXPECT_TRUE(lumis::detectPlanes(cloud).empty());
    const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
    cloud.points.assign(500, glm::dvec3(nan, 0, 0));
    cloud.points.resize(1000, glm::dvec3(0, inf, 0));
    EXPECT_TRUE(lumis::detectPlanes(cloud).empty());

    // Exactly coplanar points: one plane with zero residual; NaNs among them are ignored.
    auto scene = lumis::test::samplePatches({lumis::test::floorPatch(2000)}, 0.0, 0, {}, {}, 2);
    scene.cloud.points.resize(3000, glm::dvec3(nan, nan, nan));
    const std::vector<Plane> flat = lumis::detectPlanes(scene.cloud);
    ASSERT_EQ(flat.size(), 1u);
    EXPECT_EQ(flat[0].inliers, 2000);
    EXPECT_LT(flat[0].rms_distance, 1e-12);
    EXPECT_NEAR(std::abs(flat[0].normal.z), 1.0, 1e-12);
}

TEST(PlaneDetection, IsDeterministicForASeed)
{
    const auto scene = lumis::test::roomScene(10000);
    lumis::PlaneDetectionOptions o;
    o.min_inliers = 100;
    const auto a = lumis::detectPlanes(scene.cloud, o), b = lumis::detectPlanes(scene.cloud, o);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(a[i].inliers, b[i].inliers);
        EXPECT_EQ(a[i].offset, b[i].offset);
    }
    o.refit = false; // the RANSAC plane alone is still close
    for (const Plane& p : lumis::detectPlanes(scene.cloud, o)) EXPECT_NEAR(glm::length(p.normal), 1.0, 1e-9);
}

TEST(PlaneDetection, BadOptionsThrow)
{
    const lumis::PointCloud cloud;
    auto with = [](auto change) {
        lumis::PlaneDetectionOptions o;
        change(o);
        return o;
    };
    using O = lumis::PlaneDetectionOptions;
    EXPECT_THROW(lumis::detectPlanes(cloud, with([](O& o) { o.distance_threshold = 0; })), lumis::Error);
    EXPECT_THROW(lumis::detectPlanes(cloud, with([](O& o) { o.distance_threshold = std::nan(""); })), lumis::Error);
    EXPECT_THROW(lumis::detectPlanes(cloud, with([](O& o) { o.confidence = 1.0; })), lumis::Error);
    EXPECT_THROW(lumis::detectPlanes(cloud, with([](O& o) { o.min_inliers = 2; })), lumis::Error);
    EXPECT_THROW(lumis::detectPlanes(cloud, with([](O& o) { o.max_iterations = 0; })), lumis::Error);
    EXPECT_THROW(lumis::detectPlanes(cloud, with([](O& o) { o.max_planes = -1; })), lumis::Error);
    EXPECT_THROW(lumis::detectPlanes(cloud, with([](O& o) { o.cluster_cell = 0; })), lumis::Error);
    EXPECT_THROW(lumis::detectPlanes(cloud, with([](O& o) { o.angle_tolerance_deg = 95; })), lumis::Error);
    EXPECT_THROW(lumis::detectPlanes(cloud, with([](O& o) { o.cluster_max_cell = 0.01; })), lumis::Error);
    EXPECT_THROW(lumis::detectPlanes(cloud, with([](O& o) { o.min_density_ratio = -1; })), lumis::Error);
}

} // namespace
