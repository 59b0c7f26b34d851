// Marching tetrahedra over a sparse SDF: analytic spheres (closed, Euler characteristic 2, outward,
// accurate), ambiguous and random sign configurations (every edge in exactly two triangles, consistent
// orientation), untrusted corners (holes, not filled) and empty input.
#include <lumis/core/error.hpp>
#include <lumis/core/geometry/marching_cubes.hpp>
#include <lumis/core/geometry/mesh_processing.hpp>
#include "support/surface_scenes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace lumis {
namespace {

// Samples an analytic SDF in the band |d| < band around its zero set, inside [-extent, extent]³.
SparseSdf sampleAnalytic(const std::function<double(const glm::dvec3&)>& f, double voxel, double extent, double band)
{
    SparseSdf sdf(voxel);
    const int n = static_cast<int>(std::ceil(extent / voxel));
    for (int z = -n; z <= n; ++z)
        for (int y = -n; y <= n; ++y)
            for (int x = -n; x <= n; ++x) {
                const glm::ivec3 ijk(x, y, z);
                const double d = f(sdf.position(ijk));
                if (std::abs(d) < band)
                    sdf.set(ijk, static_cast<float>(d));
            }
    return sdf;
}

double signedVolume(const Mesh& m)
{
    double v = 0.0;
    for (const auto& t : m.triangles)
        v += glm::dot(m.vertices[static_cast<std::size_t>(t[0])],
                      glm::cross(m.vertices[static_cast<std::size_t>(t[1])], m.vertices[static_cast<std::size_t>(t[2])])) / 6.0;
    return v;
}

void expectClosedManifold(const Mesh& m, const char* what)
{
    const MeshTopology t = analyzeTopology(m);
    EXPECT_GT(t.faces, 0u) << what;
    EXPECT_EQ(t.boundary_edges, 0u) << what;
    EXPECT_EQ(t.non_manifold_edges, 0u) << what;
    EXPECT_EQ(t.inconsistent_edges, 0u) << what;
    EXPECT_EQ(t.edges * 2, t.faces * 3) << what; // every edge in exactly two triangles
}

TEST(MarchingCubes, AnalyticSphereIsClosedOutwardAndAccurate)
{
    for (double voxel : {0.04, 0.02}) {
        const double r = 0.3;
        auto f = [r](const glm::dvec3& x) { return glm::length(x) - r; };
        const SparseSdf sdf = sampleAnalytic(f, voxel, 0.4, 2.5 * voxel);
        SurfaceReport report;
        const Mesh mesh = extractSurface(sdf, {}, &report);
        expectClosedManifold(mesh, "sphere");
        const MeshTopology t = analyzeTopology(mesh);
        EXPECT_EQ(t.euler(), 2);
        EXPECT_EQ(t.components, 1u);
        EXPECT_EQ(report.cells_skipped, 0u);
        const double volume = signedVolume(mesh), exact = 4.0 / 3.0 * M_PI * r * r * r;
        EXPECT_NEAR(volume / exact, 1.0, 0.03); // positive: CCW seen from outside
        double worst = 0.0;
        const double rmse = test::surfaceRmse(mesh, f, &worst);
        std::printf("analytic sphere, voxel %.0f mm: %zu tris, RMSE %.2f mm, max %.2f mm, volume ratio %.4f\n",
                    voxel * 1e3, mesh.triangles.size(), rmse * 1e3, worst * 1e3, volume / exact);
        EXPECT_LT(rmse, 0.05 * voxel); // the linear interpolation's chord error only
        const auto normals = computeVertexNormals(mesh);
        for (std::size_t i = 0; i < normals.size(); ++i)
            ASSERT_GT(glm::dot(normals[i], glm::normalize(mesh.vertices[i])), 0.8); // > 0.8: tiny fans at exact zeros
    }
}

// One layer of outside samples around a 2×2×2 block whose inside corners are given by `inside`.
Mesh blockMesh(const std::vector<glm::ivec3>& inside, int size = 2)
{
    SparseSdf sdf(1.0);
    for (int z = -1; z <= size; ++z)
        for (int y = -1; y <= size; ++y)
            for (int x = -1; x <= size; ++x)
                sdf.set({x, y, z}, 0.5f);
    for (const auto& c : inside)
        sdf.set(c, -0.5f);
    return extractSurface(sdf);
}

TEST(MarchingCubes, AmbiguousDiagonalCornersHaveNoCracks)
{
    // Face diagonal, the other face diagonal, and the body diagonal of one cube: the cases where the
    // 256-case table without a decider leaves holes between cells.
    const std::vector<std::vector<glm::ivec3>> cases = {
        {{0, 0, 0}, {1, 1, 0}}, {{1, 0, 0}, {0, 1, 0}}, {{0, 0, 0}, {1, 1, 1}}, {{1, 0, 0}, {0, 1, 1}}};
    for (const auto& c : cases) {
        const Mesh m = blockMesh(c);
        expectClosedManifold(m, "diagonal corners");
        const MeshTopology t = analyzeTopology(m);
        // Joined (one sphere) or apart (two spheres), but always closed surfaces.
        EXPECT_EQ(t.euler(), 2 * static_cast<long long>(t.components));
        EXPECT_GT(signedVolume(m), 0.0);
        std::printf("inside (%d,%d,%d) (%d,%d,%d): %zu component(s)\n", c[0].x, c[0].y, c[0].z, c[1].x, c[1].y,
                    c[1].z, t.components);
    }
}

TEST(MarchingCubes, RandomSignFieldsAreAlwaysClosedManifolds)
{
    std::mt19937 rng(11);
    std::bernoulli_distribution in(0.5);
    for (int trial = 0; trial < 200; ++trial) {
        std::vector<glm::ivec3> inside;
        for (int z = 0; z < 4; ++z)
            for (int y = 0; y < 4; ++y)
                for (int x = 0; x < 4; ++x)
                    if (in(rng))
                        inside.emplace_back(x, y, z);
        const Mesh m = blockMesh(inside, 4);
        const MeshTopology t = analyzeTopology(m);
        ASSERT_EQ(t.boundary_edges, 0u) << "trial " << trial;
        ASSERT_EQ(t.non_manifold_edges, 0u) << "trial " << trial;
        ASSERT_EQ(t.inconsistent_edges, 0u) << "trial " << trial;
    }
}

TEST(MarchingCubes, UntrustedCornersLeaveHonestHoles)
{
    const double voxel = 0.04, r = 0.3;
    auto f = [r](const glm::dvec3& x) { return glm::length(x) - r; };
    SparseSdf sdf = sampleAnalytic(f, voxel, 0.4, 2.5 * voxel);
    // Distrust everything above z = 0.2: a cap with no data.
    for (const auto& [key, block] : sdf.blocks()) {
        const glm::ivec3 origin = SparseSdf::blockFromKey(key) * SparseSdf::kBlock;
        for (int i = 0; i < SparseSdf::kBlock * SparseSdf::kBlock * SparseSdf::kBlock; ++i) {
            const glm::ivec3 ijk = origin + glm::ivec3(i % 8, (i / 8) % 8, i / 64);
            if (sdf.position(ijk).z > 0.2)
                block->samples[static_cast<std::size_t>(i)].weight = 0.0f;
        }
    }
    SurfaceReport report;
    const Mesh m = extractSurface(sdf, {}, &report);
    const MeshTopology t = analyzeTopology(m);
    EXPECT_GT(report.cells_skipped, 0u);
    ASSERT_EQ(t.boundary_loops.size(), 1u);
    EXPECT_EQ(t.non_manifold_edges, 0u);
    const double rim = 2.0 * M_PI * std::sqrt(r * r - 0.2 * 0.2);
    std::printf("cap above z=0.2 untrusted: hole rim %.3f m (circle at z=0.2: %.3f m)\n", t.boundary_loops[0], rim);
    EXPECT_GT(t.boundary_loops[0], 0.6 * rim);
    EXPECT_LT(t.boundary_loops[0], 1.6 * rim);
    for (const auto& v : m.vertices)
        EXPECT_LT(v.z, 0.2 + voxel + 1e-9); // nothing invented over the cap
}

TEST(MarchingCubes, EmptyAndSignlessFieldsGiveNoTriangles)
{
    EXPECT_TRUE(extractSurface(SparseSdf(0.04)).empty());
    SparseSdf outside(0.04);
    for (int i = 0; i < 20; ++i)
        outside.set({i, 0, 0}, 1.0f);
    EXPECT_TRUE(extractSurface(outside).empty());
    SparseSdf lonely(0.04); // a sign change with no complete cube around it
    lonely.set({0, 0, 0}, -1.0f);
    lonely.set({1, 0, 0}, 1.0f);
    EXPECT_TRUE(extractSurface(lonely).empty());
    EXPECT_THROW(SparseSdf(0.0), Error);
    EXPECT_THROW(SparseSdf(-1.0), Error);
}

TEST(MarchingCubes, SamplesAtExactlyZeroStayManifold)
{
    // A plane through grid points: zero samples count as outside, the mesh stays a manifold patch.
    auto f = [](const glm::dvec3& x) { return glm::length(x) - 0.3; };
    const double voxel = 0.05; // 0.3 = 6 voxels: the axis-aligned extreme points are exact zeros
    const Mesh m = extractSurface(sampleAnalytic(f, voxel, 0.4, 2.5 * voxel));
    expectClosedManifold(m, "exact zeros");
    EXPECT_EQ(analyzeTopology(m).euler(), 2);
}

} // namespace
} // namespace lumis
