// Normals of unorganised points: PCA on k neighbours from the hash grid, against analytic normals of
// noisy scenes with outliers, both orientations, curvature, and degenerate inputs.
#include <lumis/core/geometry/normals.hpp>
#include <lumis/core/geometry/detail/point_hash_grid.hpp>
#include "support/surface_scenes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace lumis {
namespace {

struct AngleStats {
    double median_deg = 180.0;
    double flipped = 1.0; // fraction of surface points more than 90° off
};

AngleStats compare(const std::vector<glm::dvec3>& estimated, const std::vector<glm::dvec3>& truth)
{
    std::vector<double> angles;
    std::size_t flipped = 0;
    for (std::size_t i = 0; i < truth.size(); ++i) {
        if (truth[i] == glm::dvec3(0.0))
            continue; // outlier
        if (estimated[i] == glm::dvec3(0.0)) {
            angles.push_back(180.0);
            continue;
        }
        const double c = std::clamp(glm::dot(estimated[i], truth[i]), -1.0, 1.0);
        angles.push_back(std::acos(c) * 180.0 / M_PI);
        flipped += c < 0.0 ? 1 : 0;
    }
    std::nth_element(angles.begin(), angles.begin() + static_cast<long>(angles.size() / 2), angles.end());
    return {angles[angles.size() / 2], static_cast<double>(flipped) / static_cast<double>(angles.size())};
}

TEST(PointHashGridNormal, NearestMatchesBruteForce)
{
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<glm::dvec3> pts(3000);
    for (auto& p : pts)
        p = {u(rng), u(rng), 0.1 * u(rng)};
    PointHashGrid grid(pts);
    std::vector<std::pair<double, int>> found;
    for (int q = 0; q < 200; ++q) {
        const glm::dvec3 query(u(rng), u(rng), 0.1 * u(rng));
        grid.nearest(query, 10, found, 50);
        std::vector<double> d;
        for (const auto& p : pts)
            d.push_back(glm::dot(p - query, p - query));
        std::sort(d.begin(), d.end());
        ASSERT_EQ(found.size(), 10u);
        for (int i = 0; i < 10; ++i)
            EXPECT_DOUBLE_EQ(found[static_cast<std::size_t>(i)].first, d[static_cast<std::size_t>(i)]);
    }
}

TEST(Normals, NoisySpherePropagatedOutward)
{
    test::SampleSpec spec;
    spec.points = 20000;
    const test::SurfaceScene s = test::sphereScene(0.3, spec);
    NormalOptions options;
    options.orientation = NormalOrientation::Propagate;
    for (int k : {16, 32}) {
        options.neighbours = k;
        const NormalEstimate e = estimateNormals(s.cloud, options);
        const AngleStats a = compare(e.normals, s.true_normals);
        std::printf("sphere r=0.3 noise 5 mm, 20k pts + 200 outliers, k=%d: median %.2f deg, flipped %.3f%%, "
                    "outliers %zu, undefined %zu\n",
                    k, a.median_deg, 100.0 * a.flipped, e.outliers, e.undefined);
        EXPECT_LT(a.median_deg, k == 16 ? 15.0 : 8.0); // 5 mm noise over a ~2 cm neighbourhood
        EXPECT_LT(a.flipped, 0.01);
        EXPECT_GT(e.outliers, 150u);
        EXPECT_LT(e.undefined, 400u);
    }
}

TEST(Normals, SensorOrientationFacesTheSensor)
{
    test::SampleSpec spec;
    spec.points = 30000;
    const test::SurfaceScene room = test::boxScene({2.0, 1.5, 1.25}, spec, /*inward=*/true);
    const NormalEstimate e = estimateNormals(room.cloud); // TowardsSensor (the room's centre)
    const AngleStats a = compare(e.normals, room.true_normals);
    std::printf("room 4x3x2.5 m from inside, 30k pts: median %.2f deg, flipped %.3f%%\n", a.median_deg, 100.0 * a.flipped);
    EXPECT_LT(a.median_deg, 5.0);
    EXPECT_LT(a.flipped, 0.005);
    for (std::size_t i = 0; i < e.normals.size(); ++i)
        if (e.normals[i] != glm::dvec3(0.0)) {
            ASSERT_GE(glm::dot(e.normals[i], room.cloud.sensor - room.cloud.points[i]), 0.0);
        }
}

TEST(Normals, BoxFacesAndCurvatureAtEdges)
{
    test::SampleSpec spec;
    spec.points = 30000;
    spec.noise = 0.002;
    const test::SurfaceScene box = test::boxScene({0.25, 0.25, 0.25}, spec);
    NormalOptions options;
    options.orientation = NormalOrientation::Propagate;
    options.neighbours = 32;
    const NormalEstimate e = estimateNormals(box.cloud, options);
    const AngleStats a = compare(e.normals, box.true_normals);
    std::printf("box 0.5 m, noise 2 mm: median %.2f deg, flipped %.3f%%\n", a.median_deg, 100.0 * a.flipped);
    EXPECT_LT(a.median_deg, 4.0);
    EXPECT_LT(a.flipped, 0.01);
    // Curvature is low mid-face and high along the edges.
    double face = 0.0, edge = 0.0;
    int nf = 0, ne = 0;
    for (std::size_t i = 0; i < box.true_normals.size(); ++i) {
        if (box.true_normals[i] == glm::dvec3(0.0) || std::isnan(e.curvature[i]))
            continue;
        const glm::dvec3 q = glm::abs(box.cloud.points[i]);
        const int near_edges = (q.x > 0.24) + (q.y > 0.24) + (q.z > 0.24);
        if (near_edges >= 2) {
            edge += e.curvature[i];
            ++ne;
        } else if (near_edges == 1 && q.x + q.y + q.z < 0.25 + 0.3) { // both others under 0.3 in sum
            face += e.curvature[i];
            ++nf;
        }
    }
    ASSERT_GT(nf, 100);
    ASSERT_GT(ne, 10);
    std::printf("curvature: %.3f along the edges, %.3f mid-face\n", edge / ne, face / nf);
    EXPECT_GT(edge / ne, 2.0 * face / nf);
}

TEST(Normals, ExactPlaneHasZeroCurvature)
{
    PointCloud plane;
    for (int i = 0; i < 40; ++i)
        for (int j = 0; j < 40; ++j)
            plane.points.emplace_back(0.01 * i, 0.01 * j, 0.5);
    plane.sensor = {0.2, 0.2, 2.0};
    const NormalEstimate e = estimateNormals(plane);
    EXPECT_EQ(e.undefined, 0u);
    for (std::size_t i = 0; i < e.normals.size(); ++i) {
        EXPECT_NEAR(e.normals[i].z, 1.0, 1e-9);
        EXPECT_NEAR(e.curvature[i], 0.0, 1e-9);
    }
}

TEST(Normals, DegenerateInputsDoNotCrash)
{
    const double nan = std::numeric_limits<double>::quiet_NaN();
    PointCloud empty;
    EXPECT_TRUE(estimateNormals(empty).normals.empty());
    for (int n = 1; n <= 3; ++n) {
        PointCloud few;
        for (int i = 0; i < n; ++i)
            few.points.emplace_back(0.1 * i, 0.05 * i * i, 0.0);
        const NormalEstimate e = estimateNormals(few);
        ASSERT_EQ(e.normals.size(), static_cast<std::size_t>(n));
        if (n < 3) {
            EXPECT_EQ(e.undefined, static_cast<std::size_t>(n)); // under 3 neighbours: undefined
        }
    }
    PointCloud line;
    for (int i = 0; i < 100; ++i)
        line.points.emplace_back(0.01 * i, 0.0, 0.0);
    line.sensor = {0.5, 0.0, 1.0};
    const NormalEstimate el = estimateNormals(line);
    for (std::size_t i = 0; i < el.normals.size(); ++i)
        if (el.normals[i] != glm::dvec3(0.0)) {
            EXPECT_NEAR(el.normals[i].x, 0.0, 1e-6); // any direction perpendicular to the line
        }
    PointCloud same;
    same.points.assign(50, glm::dvec3(1.0, 2.0, 3.0));
    EXPECT_EQ(estimateNormals(same).undefined, 50u); // no spread at all
    PointCloud with_nan;
    for (int i = 0; i < 200; ++i)
        with_nan.points.emplace_back(0.01 * (i % 20), 0.01 * (i / 20), 0.0);
    with_nan.points[5] = {nan, 0.0, 0.0};
    with_nan.points[6] = {0.0, std::numeric_limits<double>::infinity(), 0.0};
    with_nan.sensor = {0.0, 0.0, 1.0};
    NormalOptions options;
    options.orientation = NormalOrientation::Propagate;
    const NormalEstimate en = estimateNormals(with_nan, options);
    EXPECT_EQ(en.undefined, 2u);
    EXPECT_EQ(en.normals[5], glm::dvec3(0.0));
    EXPECT_TRUE(std::isnan(en.curvature[5]));
    EXPECT_NEAR(std::abs(en.normals[0].z), 1.0, 1e-9);
    PointCloud cloud = with_nan;
    EXPECT_EQ(computeNormals(cloud), 2u);
    EXPECT_EQ(cloud.normals.size(), cloud.points.size());
}

} // namespace
} // namespace lumis
