// Mesh processing and mesh files: topology report (holes, non-manifold edges, Euler), quadric
// decimation, Taubin smoothing, vertex normals; PLY/OBJ/OFF round trips and bad files.
#include <lumis/core/error.hpp>
#include <lumis/core/geometry/marching_cubes.hpp>
#include <lumis/core/geometry/mesh_processing.hpp>
#include "support/surface_scenes.hpp"
#include "support/temp_dir.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

namespace lumis {
namespace {

// Off the grid's symmetry, so no sample is exactly 0 (those give tiny fans; see MarchingCubes tests).
const glm::dvec3 kCentre(0.0013, -0.0021, 0.0007);
double sphereDistance(const glm::dvec3& x) { return glm::length(x - kCentre) - 0.3; }

Mesh sphereMesh(double voxel = 0.02)
{
    SparseSdf sdf(voxel);
    const int n = static_cast<int>(std::ceil(0.4 / voxel));
    for (int z = -n; z <= n; ++z)
        for (int y = -n; y <= n; ++y)
            for (int x = -n; x <= n; ++x) {
                const double d = sphereDistance(sdf.position({x, y, z}));
                if (std::abs(d) < 2.5 * voxel)
                    sdf.set({x, y, z}, static_cast<float>(d));
            }
    return extractSurface(sdf);
}

Mesh cube()
{
    Mesh m;
    for (int i = 0; i < 8; ++i)
        m.vertices.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
    m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                   {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
    return m;
}

TEST(MeshProcessing, TopologyOfClosedOpenAndNonManifoldMeshes)
{
    const MeshTopology c = analyzeTopology(cube());
    EXPECT_TRUE(c.closed());
    EXPECT_EQ(c.euler(), 2);
    EXPECT_EQ(c.inconsistent_edges, 0u);
    EXPECT_EQ(c.components, 1u);

    Mesh open = cube();
    open.triangles.resize(10); // no +x face: one square hole of perimeter 4
    const MeshTopology o = analyzeTopology(open);
    ASSERT_EQ(o.boundary_loops.size(), 1u);
    EXPECT_NEAR(o.boundary_loops[0], 4.0, 1e-12);
    EXPECT_EQ(o.euler(), 1);

    Mesh fan; // three triangles on one edge
    fan.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
    fan.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
    EXPECT_EQ(analyzeTopology(fan).non_manifold_edges, 1u);

    Mesh flipped = cube();
    std::swap(flipped.triangles[0][1], flipped.triangles[0][2]);
    EXPECT_EQ(analyzeTopology(flipped).inconsistent_edges, 3u);

    Mesh bad; // out-of-range and degenerate triangles are ignored, not crashed on
    bad.vertices = {{0, 0, 0}, {1, 0, 0}};
    bad.triangles = {{0, 1, 5}, {0, 0, 1}, {-1, 0, 1}};
    EXPECT_EQ(analyzeTopology(bad).faces, 0u);
    EXPECT_EQ(analyzeTopology(Mesh{}).faces, 0u);
}

TEST(MeshProcessing, DecimationReducesFacesAndKeepsTheErrorSmall)
{
    const Mesh full = sphereMesh();
    const std::size_t target = full.triangles.size() / 10;
    DecimationOptions options;
    options.target_faces = target;
    const Mesh reduced = decimate(full, options);
    double worst = 0.0;
    const double rmse = test::surfaceRmse(reduced, sphereDistance, &worst);
    const MeshTopology t = analyzeTopology(reduced);
    std::printf("decimated sphere %zu -> %zu tris: RMSE %.2f mm, max %.2f mm, closed %d, Euler %lld\n",
                full.triangles.size(), reduced.triangles.size(), rmse * 1e3, worst * 1e3, t.closed(), t.euler());
    EXPECT_LE(reduced.triangles.size(), target + 2);
    EXPECT_GT(reduced.triangles.size(), target / 2);
    EXPECT_LT(rmse, 0.003);
    EXPECT_TRUE(t.closed());
    EXPECT_EQ(t.euler(), 2);

    DecimationOptions bounded; // error-bounded: stops on its own
    bounded.max_error = 0.001;
    const Mesh b = decimate(full, bounded);
    EXPECT_LT(b.triangles.size(), full.triangles.size());
    double bworst = 0.0;
    EXPECT_LT(test::surfaceRmse(b, sphereDistance, &bworst), 0.001);
    std::printf("error-bounded (1 mm): %zu tris, max distance %.2f mm\n", b.triangles.size(), bworst * 1e3);
    EXPECT_TRUE(decimate(Mesh{}, options).empty());
}

TEST(MeshProcessing, TaubinSmoothingReducesNoiseWithoutShrinking)
{
    Mesh noisy = sphereMesh();
    std::mt19937 rng(2);
    std::normal_distribution<double> g(0.0, 0.005);
    for (auto& v : noisy.vertices)
        v += glm::normalize(v - kCentre) * g(rng);
    const double before = test::surfaceRmse(noisy, sphereDistance);
    const Mesh taubin = smooth(noisy);
    SmoothingOptions laplace;
    laplace.mu = 0.0;
    laplace.iterations = 20;
    const Mesh shrunk = smooth(noisy, laplace);
    auto meanRadius = [](const Mesh& m) {
        double r = 0.0;
        for (const auto& v : m.vertices)
            r += glm::length(v - kCentre);
        return r / static_cast<double>(m.vertices.size());
    };
    const double after = test::surfaceRmse(taubin, sphereDistance);
    std::printf("smoothing: RMSE %.2f -> %.2f mm (Taubin), mean radius %.4f (Taubin) vs %.4f (Laplacian) m\n",
                before * 1e3, after * 1e3, meanRadius(taubin), meanRadius(shrunk));
    EXPECT_LT(after, 0.6 * before);
    EXPECT_NEAR(meanRadius(taubin), 0.3, 0.002);
    EXPECT_LT(meanRadius(shrunk), meanRadius(taubin));
    EXPECT_EQ(smooth(Mesh{}).vertices.size(), 0u);
}

TEST(MeshProcessing, VertexNormalsAreRadialOnASphere)
{
    const Mesh m = sphereMesh();
    const auto normals = computeVertexNormals(m);
    ASSERT_EQ(normals.size(), m.vertices.size());
    double worst = 1.0;
    for (std::size_t i = 0; i < normals.size(); ++i)
        worst = std::min(worst, glm::dot(normals[i], glm::normalize(m.vertices[i] - kCentre)));
    EXPECT_GT(worst, 0.9); // marching-tetrahedra slivers
}

void expectSameMesh(const Mesh& a, const Mesh& b, double tol)
{
    ASSERT_EQ(a.vertices.size(), b.vertices.size());
    ASSERT_EQ(a.triangles.size(), b.triangles.size());
    for (std::size_t i = 0; i < a.vertices.size(); ++i)
        ASSERT_LT(glm::length(a.vertices[i] - b.vertices[i]), tol);
    for (std::size_t i = 0; i < a.triangles.size(); ++i)
        ASSERT_EQ(a.triangles[i], b.triangles[i]);
}

TEST(MeshIo, PlyAndObjRoundTrips)
{
    test::TempDir dir;
    Mesh m = sphereMesh(0.04);
    m.normals = computeVertexNormals(m);
    for (const char* name : {"sphere.ply", "sphere.obj", "SPHERE.PLY"}) {
        writeMesh(dir.file(name), m);
        const Mesh back = readMesh(dir.file(name));
        expectSameMesh(m, back, 1e-6);
        ASSERT_EQ(back.normals.size(), m.normals.size()) << name;
        EXPECT_LT(glm::length(back.normals[0] - m.normals[0]), 1e-5);
    }
    Mesh plain = cube(); // no normals: none come back
    writeMesh(dir.file("cube.ply"), plain);
    EXPECT_TRUE(readMesh(dir.file("cube.ply")).normals.empty());
}

TEST(MeshIo, ReadsOffAndAsciiPly)
{
    test::TempDir dir;
    {
        std::ofstream off(dir.file("quad.off"));
        off << "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n"; // a quad becomes two triangles
        std::ofstream ply(dir.file("tri.ply"));
        ply << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
               "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    }
    EXPECT_EQ(readMesh(dir.file("quad.off")).triangles.size(), 2u);
    const Mesh tri = readMesh(dir.file("tri.ply"));
    ASSERT_EQ(tri.triangles.size(), 1u);
    EXPECT_EQ(tri.vertices[1], glm::dvec3(1, 0, 0));
    const Mesh bunny = readMesh(std::string(LUMIS_DATA_DIR) + "/geometry/bunny00.off");
    const MeshTopology t = analyzeTopology(bunny);
    std::printf("bunny00.off: %zu vertices, %zu triangles, %zu hole(s), %zu non-manifold edges\n", bunny.vertices.size(),
                bunny.triangles.size(), t.boundary_loops.size(), t.non_manifold_edges);
    EXPECT_GT(bunny.triangles.size(), 1000u);
}

TEST(MeshIo, BadFilesNameTheFile)
{
    test::TempDir dir;
    auto expectError = [](const std::string& path, auto&& call) {
        try {
            call();
            ADD_FAILURE() << "no error for " << path;
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
        }
    };
    const std::string missing = dir.file("missing.ply");
    expectError(missing, [&] { readMesh(missing); });
    const std::string ext = dir.file("mesh.stl");
    expectError(ext, [&] { readMesh(ext); });
    expectError(ext, [&] { writeMesh(ext, cube()); });
    const std::string empty = dir.file("empty.obj");
    std::ofstream(empty).close();
    expectError(empty, [&] { readMesh(empty); });
    const std::string garbage = dir.file("garbage.off");
    std::ofstream(garbage) << "this is not a mesh\n";
    expectError(garbage, [&] { readMesh(garbage); });
    const std::string truncated = dir.file("truncated.ply");
    writeMesh(truncated, sphereMesh(0.04));
    std::filesystem::resize_file(truncated, std::filesystem::file_size(truncated) / 2);
    expectError(truncated, [&] { readMesh(truncated); });
    const std::string nodir = dir.file("no/such/dir/out.ply");
    expectError(nodir, [&] { writeMesh(nodir, cube()); });
    Mesh broken = cube();
    broken.triangles.push_back({0, 1, 99});
    const std::string out = dir.file("broken.ply");
    expectError(out, [&] { writeMesh(out, broken); });
}

} // namespace
} // namespace lumis
