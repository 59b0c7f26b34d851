// The sparse SDF of oriented points and the whole points → normals → SDF → mesh chain on noisy
// scenes with outliers: accuracy against the analytic surface at 4 cm and 2 cm voxels, a watertight
// sphere, holes where there are no points, a thin plate, and bad input.
#include <lumis/core/error.hpp>
#include <lumis/core/geometry/marching_cubes.hpp>
#include <lumis/core/geometry/mesh_processing.hpp>
#include <lumis/core/geometry/normals.hpp>
#include <lumis/core/geometry/signed_distance.hpp>
#include "support/surface_scenes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace lumis {
namespace {

struct Reconstruction {
    Mesh mesh;
    SdfReport sdf;
    SurfaceReport surface;
    MeshTopology topology;
};

Reconstruction reconstruct(PointCloud cloud, double voxel, NormalOrientation orientation = NormalOrientation::Propagate)
{
    NormalOptions no;
    no.orientation = orientation;
    computeNormals(cloud, no);
    Reconstruction r;
    SdfOptions so;
    so.voxel_size = voxel;
    const SparseSdf sdf = buildSignedDistance(cloud, so, &r.sdf);
    r.mesh = extractSurface(sdf, {}, &r.surface);
    r.topology = analyzeTopology(r.mesh);
    return r;
}

TEST(SignedDistance, SamplesMatchTheAnalyticDistanceNearTheSurface)
{
    test::SampleSpec spec;
    spec.points = 40000;
    test::SurfaceScene s = test::sphereScene(0.3, spec);
    s.cloud.normals = s.true_normals; // exact normals: this test is about the field alone
    for (auto& n : s.cloud.normals)
        if (n == glm::dvec3(0.0))
            n = {0.0, 0.0, 1.0}; // the outliers get some normal; min_points must drop them
    SdfReport report;
    const SparseSdf sdf = buildSignedDistance(s.cloud, {}, &report);
    EXPECT_EQ(report.points_used, s.cloud.size());
    EXPECT_GT(report.untrusted, 0u);
    double sum = 0.0;
    std::size_t n = 0, wrong_sign = 0;
    for (const auto& [key, block] : sdf.blocks()) {
        const glm::ivec3 origin = SparseSdf::blockFromKey(key) * SparseSdf::kBlock;
        for (int i = 0; i < 512; ++i) {
            const SdfSample& smp = block->samples[static_cast<std::size_t>(i)];
            if (smp.count == 0 || smp.weight < 0.25f)
                continue;
            const double truth = s.sdf(sdf.position(origin + glm::ivec3(i % 8, (i / 8) % 8, i / 64)));
            if (std::abs(truth) > 0.04)
                continue; // the field is only needed within a voxel of the surface
            sum += (smp.distance - truth) * (smp.distance - truth);
            ++n;
            wrong_sign += (smp.distance < 0) != (truth < 0) && std::abs(truth) > 0.01 ? 1 : 0;
        }
    }
    const double rmse = std::sqrt(sum / static_cast<double>(n));
    std::printf("SDF samples within 4 cm of the sphere: %zu, RMSE %.2f mm, wrong sign %zu\n", n, rmse * 1e3, wrong_sign);
    EXPECT_LT(rmse, 0.01);
    EXPECT_EQ(wrong_sign, 0u);
}

TEST(SignedDistance, NoisySphereIsWatertightAndWithinHalfAVoxel)
{
    test::SampleSpec spec;
    spec.points = 60000;
    const test::SurfaceScene s = test::sphereScene(0.3, spec);
    for (double voxel : {0.04, 0.02}) {
        const Reconstruction r = reconstruct(s.cloud, voxel);
        double worst = 0.0;
        const double rmse = test::surfaceRmse(r.mesh, s.sdf, &worst);
        std::printf("noisy sphere (5 mm, 1%% outliers, 60k pts), voxel %.0f mm: %zu tris, RMSE %.2f mm, max %.2f mm, "
                    "loops %zu, components %zu, Euler %lld\n",
                    voxel * 1e3, r.mesh.triangles.size(), rmse * 1e3, worst * 1e3, r.topology.boundary_loops.size(),
                    r.topology.components, r.topology.euler());
        EXPECT_LT(rmse, 0.5 * voxel);
        EXPECT_TRUE(r.topology.closed());
        EXPECT_EQ(r.topology.inconsistent_edges, 0u);
        EXPECT_EQ(r.topology.components, 1u);
        EXPECT_EQ(r.topology.euler(), 2);
    }
}

TEST(SignedDistance, NoisyBoxWithinHalfAVoxel)
{
    test::SampleSpec spec;
    spec.points = 60000;
    const test::SurfaceScene s = test::boxScene({0.3, 0.25, 0.2}, spec);
    for (double voxel : {0.04, 0.02}) {
        const Reconstruction r = reconstruct(s.cloud, voxel);
        double worst = 0.0;
        const double rmse = test::surfaceRmse(r.mesh, s.sdf, &worst);
        std::printf("noisy box 0.6x0.5x0.4 m, voxel %.0f mm: RMSE %.2f mm, max %.2f mm (corners are rounded), "
                    "closed %d, Euler %lld\n",
                    voxel * 1e3, rmse * 1e3, worst * 1e3, r.topology.closed(), r.topology.euler());
        EXPECT_LT(rmse, 0.5 * voxel);
        EXPECT_TRUE(r.topology.closed());
    }
}

TEST(SignedDistance, RoomSeenFromInsideFacesTheRoom)
{
    test::SampleSpec spec;
    spec.points = 60000;
    const test::SurfaceScene room = test::boxScene({2.0, 1.5, 1.25}, spec, /*inward=*/true);
    const Reconstruction r = reconstruct(room.cloud, 0.04, NormalOrientation::TowardsSensor);
    const double rmse = test::surfaceRmse(r.mesh, room.sdf);
    // 60k points over 59 m² is ~1 point per 3 cm: some cells lack 3 points per corner and stay
    // small holes (reported, not filled).
    std::printf("room 4x3x2.5 m, 60k pts, 4 cm voxels: %zu tris, RMSE %.2f mm, %zu hole(s), %zu component(s)\n",
                r.mesh.triangles.size(), rmse * 1e3, r.topology.boundary_loops.size(), r.topology.components);
    EXPECT_EQ(r.topology.non_manifold_edges, 0u);
    EXPECT_LT(rmse, 0.02);
    // The room's free space is "outside": triangles face the centre.
    std::size_t facing = 0;
    for (const auto& t : r.mesh.triangles) {
        const glm::dvec3& a = r.mesh.vertices[static_cast<std::size_t>(t[0])];
        const glm::dvec3 n = glm::cross(r.mesh.vertices[static_cast<std::size_t>(t[1])] - a,
                                        r.mesh.vertices[static_cast<std::size_t>(t[2])] - a);
        facing += glm::dot(n, -a) > 0.0 ? 1 : 0;
    }
    EXPECT_GT(static_cast<double>(facing), 0.99 * static_cast<double>(r.mesh.triangles.size()));
}

TEST(SignedDistance, MissingPointsBecomeReportedHoles)
{
    test::SampleSpec spec;
    spec.points = 40000;
    spec.keep = [](const glm::dvec3& p) { return p.z < 0.2; }; // no points on the top cap
    const test::SurfaceScene s = test::sphereScene(0.3, spec);
    const Reconstruction r = reconstruct(s.cloud, 0.04);
    ASSERT_GE(r.topology.boundary_loops.size(), 1u);
    double longest = 0.0;
    for (double l : r.topology.boundary_loops)
        longest = std::max(longest, l);
    const double rim = 2.0 * M_PI * std::sqrt(0.3 * 0.3 - 0.2 * 0.2);
    std::printf("sphere without its cap above z=0.2: %zu loop(s), longest %.3f m (rim %.3f m), highest vertex z=%.3f\n",
                r.topology.boundary_loops.size(), longest, rim,
                std::max_element(r.mesh.vertices.begin(), r.mesh.vertices.end(),
                                 [](const auto& a, const auto& b) { return a.z < b.z; })->z);
    EXPECT_GT(longest, 0.5 * rim);
    EXPECT_LT(longest, 1.5 * rim);
    for (const auto& v : r.mesh.vertices)
        ASSERT_LT(v.z, 0.2 + 0.1); // extrapolated by at most the band, never closed over
}

TEST(SignedDistance, ThinPlateAtCoarseVoxelsIsReportedNotInvented)
{
    // A 60 × 60 cm plate, 1 cm thick, sampled on both faces: thinner than a 4 cm voxel.
    PointCloud plate;
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-0.3, 0.3);
    std::normal_distribution<double> g(0.0, 0.002);
    for (int i = 0; i < 40000; ++i) {
        const double side = i % 2 ? 0.005 : -0.005;
        plate.points.emplace_back(u(rng), u(rng), side + g(rng));
        plate.normals.emplace_back(0.0, 0.0, side > 0 ? 1.0 : -1.0);
    }
    for (double voxel : {0.04, 0.01, 0.004}) {
        SdfOptions so;
        so.voxel_size = voxel;
        SdfReport report;
        const Mesh m = extractSurface(buildSignedDistance(plate, so, &report));
        const MeshTopology t = analyzeTopology(m);
        double half = 0.0; // mean |z| of the mesh over the plate's middle: the true value is 5 mm
        int n = 0;
        for (const auto& v : m.vertices)
            if (std::abs(v.x) < 0.2 && std::abs(v.y) < 0.2) {
                half += std::abs(v.z);
                ++n;
            }
        half = n ? half / n : 0.0;
        std::printf("1 cm plate, voxel %.0f mm: %zu samples, %zu with opposite normals meeting, %zu tris, %zu loops, "
                    "closed %d, reconstructed thickness %.1f mm\n",
                    voxel * 1e3, report.samples, report.conflicting, m.triangles.size(), t.boundary_loops.size(),
                    t.closed(), 2e3 * half);
        // Both faces' planes average into one field whose zero set sits near ±σ (one voxel) when
        // σ exceeds the thickness: the plate comes out inflated, flagged by the conflicting samples.
        if (voxel == 0.04) {
            EXPECT_GT(2.0 * half, 0.03); // inflated, not lost
        }
        if (voxel == 0.004) {
            EXPECT_NEAR(2.0 * half, 0.01, 0.003); // resolved once σ is under the thickness
        }
        EXPECT_EQ(t.non_manifold_edges, 0u);
        if (voxel >= 0.01) {
            EXPECT_GT(report.conflicting, report.samples / 4); // the field says it cannot resolve it
        }
    }
}

TEST(SignedDistance, BadAndDegenerateInput)
{
    PointCloud empty;
    SdfReport report;
    EXPECT_EQ(buildSignedDistance(empty, {}, &report).sampleCount(), 0u);
    PointCloud no_normals;
    no_normals.points = {{0, 0, 0}, {1, 0, 0}};
    EXPECT_THROW(buildSignedDistance(no_normals), Error);
    SdfOptions bad;
    bad.voxel_size = 0.0;
    EXPECT_THROW(buildSignedDistance(empty, bad), Error);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    PointCloud odd;
    odd.points = {{nan, 0, 0}, {0, 0, 0}, {0, 0, 0}, {1e12, 0, 0}, {0.1, 0.1, 0.1}};
    odd.normals = {{0, 0, 1}, {0, 0, 0}, {0, 0, 1}, {0, 0, 1}, {nan, 0, 0}};
    const SparseSdf sdf = buildSignedDistance(odd, {}, &report);
    EXPECT_EQ(report.points_used, 1u);
    EXPECT_EQ(report.points_skipped, 4u);
    EXPECT_TRUE(extractSurface(sdf).empty()); // one point is under min_points
    for (int n = 1; n <= 3; ++n) {             // the whole chain on 1–3 points, collinear and coplanar sets
        PointCloud few;
        for (int i = 0; i < n; ++i)
            few.points.emplace_back(0.01 * i, 0.0, 0.0);
        EXPECT_NO_THROW(reconstruct(few, 0.04));
    }
    PointCloud line, plane;
    for (int i = 0; i < 500; ++i) {
        line.points.emplace_back(0.002 * i, 0.0, 0.0);
        plane.points.emplace_back(0.02 * (i % 25), 0.02 * (i / 25), 0.0);
    }
    plane.sensor = {0.2, 0.2, 1.0};
    const Reconstruction rl = reconstruct(line, 0.04, NormalOrientation::TowardsSensor);
    EXPECT_EQ(rl.topology.non_manifold_edges, 0u);
    const Reconstruction rp = reconstruct(plane, 0.04, NormalOrientation::TowardsSensor);
    EXPECT_FALSE(rp.mesh.empty());
    EXPECT_EQ(rp.topology.non_manifold_edges, 0u);
    EXPECT_GE(rp.topology.boundary_loops.size(), 1u); // an open patch, not a closed surface
}

} // namespace
} // namespace lumis
