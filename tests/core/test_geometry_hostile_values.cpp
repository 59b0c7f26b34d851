// Hostile values in geometry (issue 11): ±1e308, NaN and 1e20 coordinates that reached integer
// casts, a voxel size of 1e308 or one too fine for the cloud, and piles of coincident points that
// made normals quadratic (40k identical points took 15 s, 10^6 never finished).
#include <lumis/core/error.hpp>
#include <lumis/core/geometry/marching_cubes.hpp>
#include <lumis/core/geometry/normals.hpp>
#include <lumis/core/geometry/plane_detection.hpp>
#include <lumis/core/geometry/point_cloud.hpp>
#include <lumis/core/geometry/detail/point_hash_grid.hpp>
#include <lumis/core/geometry/signed_distance.hpp>
#include "support/plane_scene.hpp"
#include "support/temp_dir.hpp"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <random>

namespace lumis {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<glm::dvec3> gridPoints(int side, double spacing)
{
    std::vector<glm::dvec3> pts;
    for (int i = 0; i < side; ++i)
        for (int j = 0; j < side; ++j) pts.emplace_back(i * spacing, j * spacing, 0.0);
    return pts;
}

TEST(GeometryHostileValues, HashGridIgnoresHugeAndNonFinitePoints)
{
    std::vector<glm::dvec3> pts = gridPoints(20, 0.1);
    const std::vector<glm::dvec3> clean = pts;
    for (const double bad : {1e308, -1e308, kNaN, 1e20, std::numeric_limits<double>::infinity()}) {
        pts.emplace_back(bad, 0.0, 0.0);
        pts.emplace_back(0.5, bad, -bad);
    }
    const PointHashGrid grid(pts); // once: (p − lo) / cell overflowed to ±inf before the cast
    const PointHashGrid reference(clean);
    std::vector<std::pair<double, int>> found, expected;
    for (std::size_t q = 0; q < clean.size(); q += 37) {
        grid.nearest(clean[q], 8, found);
        reference.nearest(clean[q], 8, expected);
        ASSERT_EQ(found.size(), expected.size());
        for (std::size_t i = 0; i < found.size(); ++i) {
            EXPECT_EQ(found[i].first, expected[i].first);
            EXPECT_LT(found[i].second, static_cast<int>(clean.size())); // never one of the bad points
        }
    }
    EXPECT_EQ(grid.nearest({1e308, 0, 0}, 8, found), 0u);
    EXPECT_TRUE(found.empty());
    EXPECT_EQ(grid.nearest({kNaN, 0, 0}, 8, found), 0u);
    // One far (but usable) outlier does not crowd the bulk into one cell.
    pts = clean;
    pts.emplace_back(9e8, 9e8, 9e8);
    const PointHashGrid with_outlier(pts);
    EXPECT_LT(with_outlier.cellSize(), 1.0);
    const std::size_t examined = with_outlier.nearest(clean[210], 8, found);
    EXPECT_EQ(found.size(), 8u);
    EXPECT_LT(examined, 200u);
}

TEST(GeometryHostileValues, CoincidentPointsCostLinearTime)
{
    // 2·10^5 copies of one point: a query computes one distance for the whole run of them (it was
    // all of them: 4·10^10 distances for the cloud), and no normal is defined.
    constexpr std::size_t n = 200000;
    PointCloud cloud;
    cloud.points.assign(n, glm::dvec3(1.0, 2.0, 3.0));
    const PointHashGrid grid(cloud.points);
    std::vector<std::pair<double, int>> found;
    std::size_t examined = 0;
    for (std::size_t i = 0; i < n; i += 1000) examined += grid.nearest(cloud.points[i], 16, found);
    EXPECT_EQ(examined, n / 1000);
    EXPECT_EQ(found.size(), 16u);
    EXPECT_EQ(found[0].first, 0.0);

    const auto start = std::chrono::steady_clock::now();
    const NormalEstimate e = estimateNormals(cloud);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    std::printf("[ measured ] normals of %zu coincident points: %.0f ms\n", n, ms);
    EXPECT_EQ(e.undefined, n); // all neighbours at one place

    // Coincident points with a given normal: the signed distance stays local, the mesh small.
    cloud.normals.assign(n, glm::dvec3(0, 0, 1));
    SdfReport report;
    const SparseSdf sdf = buildSignedDistance(cloud, {}, &report);
    EXPECT_EQ(report.points_used, n);
    EXPECT_LE(sdf.blocks().size(), 8u);
    const Mesh m = extractSurface(sdf);
    for (const glm::dvec3& v : m.vertices) EXPECT_LT(glm::length(v - glm::dvec3(1, 2, 3)), 0.2);
}

TEST(GeometryHostileValues, CoincidentAndCollinearPointsGiveNoPlane)
{
    PointCloud same;
    same.points.assign(50000, glm::dvec3(0.3, 0.3, 0.3));
    EXPECT_TRUE(detectPlanes(same).empty());
    PointCloud line;
    for (int i = 0; i < 50000; ++i) line.points.emplace_back(i * 1e-4, 2 * i * 1e-4, 0.0);
    EXPECT_TRUE(detectPlanes(line).empty());
}

TEST(GeometryHostileValues, PlanesIgnoreAbsurdCoordinates)
{
    test::PlaneScene scene = test::roomScene(20000);
    const std::vector<Plane> clean = detectPlanes(scene.cloud);
    // Once: a point at 1e20 reached a long long cast in the connectivity grid.
    for (const double bad : {1e20, -1e20, 1e308, kNaN}) {
        scene.cloud.points.emplace_back(bad, 0.0, 0.0);
        scene.cloud.points.emplace_back(0.0, bad, 0.0); // on the floor plane z = 0: an inlier if not ignored
    }
    const std::vector<Plane> planes = detectPlanes(scene.cloud);
    ASSERT_EQ(planes.size(), clean.size());
    for (std::size_t i = 0; i < planes.size(); ++i) {
        EXPECT_EQ(planes[i].inliers, clean[i].inliers);
        for (const glm::dvec3& v : planes[i].polygon_world) EXPECT_LT(glm::length(v), 10.0);
    }
}

TEST(GeometryHostileValues, PointCloudFilesCountNonFiniteAndAbsurdPoints)
{
    test::TempDir dir;
    const std::string path = dir.file("bad.xyz");
    std::ofstream(path) << "0 0 0\n1e308 0 0\n0 -1e20 0\nnan 0 0\n1 1 1\n0 0 1e400\n";
    PointCloudReport report;
    const PointCloud c = readPointCloud(path, &report);
    EXPECT_EQ(c.size(), 2u);
    EXPECT_EQ(report.read, 2);
    EXPECT_EQ(report.skipped_nonfinite, 2); // nan, and 1e400 (overflows to inf)
    EXPECT_EQ(report.skipped_out_of_range, 2);
    EXPECT_FALSE(c.sensor_known);
}

PointCloud orientedPlane(int side, double spacing)
{
    PointCloud c;
    c.points = gridPoints(side, spacing);
    c.normals.assign(c.points.size(), glm::dvec3(0, 0, 1));
    return c;
}

TEST(GeometryHostileValues, VoxelSizesOutOfRangeAreClearErrors)
{
    const PointCloud c = orientedPlane(50, 0.1); // 4.9 × 4.9 m
    auto expectError = [&](double voxel, const std::vector<std::string>& parts) {
        SdfOptions o;
        o.voxel_size = voxel;
        try {
            buildSignedDistance(c, o);
            ADD_FAILURE() << "no error for voxel " << voxel;
        } catch (const Error& e) {
            for (const std::string& part : parts) EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
        }
    };
    expectError(1e308, {"voxel size must lie in (0, 1000] m", "1e+308"}); // once: band · voxel = inf, cast to int
    expectError(kNaN, {"voxel size"});
    expectError(-0.04, {"voxel size"});
    expectError(1e-9, {"beyond the grid's index range"});
    {
        // 62 500 points 2000 voxels apart, each touching 8 blocks: 500 000 blocks (~7 GB) wanted,
        // refused before the first is allocated.
        const PointCloud wide = orientedPlane(250, 0.02);
        SdfOptions fine;
        fine.voxel_size = 1e-5;
        try {
            buildSignedDistance(wide, fine);
            ADD_FAILURE() << "no error for a 1e-5 m voxel";
        } catch (const Error& e) {
            for (const char* part : {"kMaxSdfBlocks", "1e-05 m", "(0, 0, 0) – (4.98, 4.98, 0) m"})
                EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
        }
    }
    SdfOptions band;
    band.band_voxels = 1e9;
    EXPECT_THROW(buildSignedDistance(c, band), Error);
    band.band_voxels = kNaN;
    EXPECT_THROW(buildSignedDistance(c, band), Error);
    // A huge but allowed voxel: one block, no overflow.
    SdfOptions coarse;
    coarse.voxel_size = kMaxVoxelSize;
    SdfReport report;
    buildSignedDistance(c, coarse, &report);
    EXPECT_EQ(report.points_used, c.size());
}

// A room scanned without a sensor position: floor, a table top at 0.75 m, two walls.
PointCloud roomWithoutSensor(bool with_ceiling)
{
    std::vector<test::Patch> patches = {test::floorPatch(12000), test::wallX(6000), test::wallY(6000),
                                        test::tablePatch(3000)};
    if (with_ceiling) patches.push_back({{0, 0, 2.5}, {2, 0, 0}, {0, 2, 0}, 12000});
    test::PlaneScene s = test::samplePatches(patches, 0.003, 0, {-2, -2, 0}, {2, 2, 2.5}, 5, {0, 0, 0});
    s.cloud.sensor_known = false;
    return s.cloud;
}

const Plane* planeNear(const std::vector<Plane>& planes, double z)
{
    for (const Plane& p : planes)
        if (std::abs(std::abs(p.normal.z) - 1.0) < 1e-2 && std::abs(p.centre.z - z) < 0.05) return &p;
    return nullptr;
}

TEST(GeometryHostileValues, WithoutASensorATableTopIsNotACeiling)
{
    const std::vector<Plane> planes = detectPlanes(roomWithoutSensor(false));
    const Plane* floor = planeNear(planes, 0.0);
    const Plane* table = planeNear(planes, 0.75);
    ASSERT_NE(floor, nullptr);
    ASSERT_NE(table, nullptr);
    EXPECT_EQ(floor->role, PlaneRole::Floor);
    EXPECT_EQ(floor->type, PlaneType::HorizontalUp);
    // Once: the origin stood in for the sensor, the table faced it (down) and was "horizontal_down".
    EXPECT_EQ(table->role, PlaneRole::Table);
    EXPECT_EQ(table->type, PlaneType::HorizontalUp);
    EXPECT_GT(table->normal.z, 0.99);
    for (const Plane& p : planes) EXPECT_NE(p.role, PlaneRole::Ceiling);
    int walls = 0;
    for (const Plane& p : planes) walls += p.role == PlaneRole::Wall ? 1 : 0;
    EXPECT_EQ(walls, 2);
}

TEST(GeometryHostileValues, WithoutASensorAHighTopPlaneIsTheCeiling)
{
    const std::vector<Plane> planes = detectPlanes(roomWithoutSensor(true));
    const Plane* ceiling = planeNear(planes, 2.5);
    const Plane* table = planeNear(planes, 0.75);
    ASSERT_NE(ceiling, nullptr);
    ASSERT_NE(table, nullptr);
    EXPECT_EQ(ceiling->role, PlaneRole::Ceiling);
    EXPECT_EQ(ceiling->type, PlaneType::HorizontalDown); // faces into the room
    EXPECT_NEAR(glm::dot(ceiling->normal, glm::dvec3(0, 0, 2.5)) - ceiling->offset, 0.0, 0.01); // on z = 2.5
    EXPECT_EQ(table->role, PlaneRole::Table);
    EXPECT_EQ(planeNear(planes, 0.0)->role, PlaneRole::Floor);
    // The flipped ceiling keeps a right-handed pose and a counter-clockwise polygon.
    const glm::dmat3& o = ceiling->orientation;
    EXPECT_NEAR(glm::dot(glm::cross(o[0], o[1]), o[2]), 1.0, 1e-9);
    double area = 0.0;
    for (std::size_t i = 0; i < ceiling->polygon.size(); ++i) {
        const glm::dvec2 a = ceiling->polygon[i], b = ceiling->polygon[(i + 1) % ceiling->polygon.size()];
        area += a.x * b.y - b.x * a.y;
    }
    EXPECT_GT(area, 0.0);
}

TEST(GeometryHostileValues, WithASensorRolesFollowTheFacing)
{
    const test::PlaneScene scene = test::roomScene(40000); // sensor at (0.5, 0.5, 1.6)
    const std::vector<Plane> planes = detectPlanes(scene.cloud);
    ASSERT_NE(planeNear(planes, 0.0), nullptr);
    EXPECT_EQ(planeNear(planes, 0.0)->role, PlaneRole::Floor);
    ASSERT_NE(planeNear(planes, 0.75), nullptr);
    EXPECT_EQ(planeNear(planes, 0.75)->role, PlaneRole::Table);
}

} // namespace
} // namespace lumis
