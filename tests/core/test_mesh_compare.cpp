// Reconstruction-vs-truth measures against closed forms: point–triangle distance in every
// Voronoi region and against an independent brute force, the BVH against a linear scan (also at
// 82k triangles), an icosphere against points at known radii (error within the tessellation's
// sagitta), a plane against known heights (exact, also over edges and vertices), Chamfer and
// Hausdorff of identical and offset meshes, statistics, and area-weighted sampling.
#include <lumis/core/error.hpp>
#include <lumis/core/geometry/mesh_compare.hpp>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <vector>

namespace {

using lumis::Mesh;
using lumis::MeshDistance;
using lumis::TriangleRegion;

// Unit icosphere, `level` times subdivided, triangles counter-clockwise from outside.
Mesh icosphere(int level)
{
    const double t = (1 + std::sqrt(5.0)) / 2;
    Mesh m;
    for (const auto& v : {glm::dvec3(-1, t, 0), glm::dvec3(1, t, 0), glm::dvec3(-1, -t, 0), glm::dvec3(1, -t, 0), glm::dvec3(0, -1, t),
                          glm::dvec3(0, 1, t), glm::dvec3(0, -1, -t), glm::dvec3(0, 1, -t), glm::dvec3(t, 0, -1), glm::dvec3(t, 0, 1),
                          glm::dvec3(-t, 0, -1), glm::dvec3(-t, 0, 1)})
        m.vertices.push_back(glm::normalize(v));
    m.triangles = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                   {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8}, {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
    for (int l = 0; l < level; ++l) {
        std::map<std::pair<int, int>, int> mid;
        const auto midpoint = [&](int a, int b) {
            const auto key = std::minmax(a, b);
            const auto it = mid.find(key);
            if (it != mid.end())
                return it->second;
            m.vertices.push_back(glm::normalize(m.vertices[static_cast<std::size_t>(a)] + m.vertices[static_cast<std::size_t>(b)]));
            return mid[key] = static_cast<int>(m.vertices.size()) - 1;
        };
        std::vector<std::array<int, 3>> next;
        for (const auto& f : m.triangles) {
            const int a = midpoint(f[0], f[1]), b = midpoint(f[1], f[2]), c = midpoint(f[2], f[0]);
            next.insert(next.end(), {{f[0], a, c}, {f[1], b, a}, {f[2], c, b}, {a, b, c}});
        }
        m.triangles = next;
    }
    for (auto& f : m.triangles) { // make outward whatever the table's winding
        const glm::dvec3 a = m.vertices[static_cast<std::size_t>(f[0])];
        if (glm::dot(glm::cross(m.vertices[static_cast<std::size_t>(f[1])] - a, m.vertices[static_cast<std::size_t>(f[2])] - a), a) < 0)
            std::swap(f[1], f[2]);
    }
    return m;
}

// 1 − the smallest distance of a face plane from the centre: how far the mesh sinks below the sphere.
double sagitta(const Mesh& m)
{
    double h = 1;
    for (const auto& f : m.triangles) {
        const glm::dvec3 a = m.vertices[static_cast<std::size_t>(f[0])];
        h = std::min(h, glm::dot(a, glm::normalize(glm::cross(m.vertices[static_cast<std::size_t>(f[1])] - a,
                                                              m.vertices[static_cast<std::size_t>(f[2])] - a))));
    }
    return 1 - h;
}

// The unit square [0,1]² at height z, n×n cells, two triangles each, normal +Z.
Mesh plane(int n, double z = 0.0)
{
    Mesh m;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i)
            m.vertices.emplace_back(static_cast<double>(i) / n, static_cast<double>(j) / n, z);
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const int v = j * (n + 1) + i;
            m.triangles.push_back({v, v + 1, v + n + 2});
            m.triangles.push_back({v, v + n + 2, v + n + 1});
        }
    return m;
}

// Independent closest point: projection when it falls inside, else the best of the edges.
glm::dvec3 bruteClosest(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c)
{
    const glm::dvec3 n = glm::normalize(glm::cross(b - a, c - a));
    const glm::dvec3 q = p - glm::dot(p - a, n) * n;
    const auto inside = [&](const glm::dvec3& u, const glm::dvec3& v) { return glm::dot(glm::cross(v - u, q - u), n) >= 0; };
    if (inside(a, b) && inside(b, c) && inside(c, a))
        return q;
    glm::dvec3 best = a;
    for (const auto& [u, v] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}}) {
        const double s = std::clamp(glm::dot(p - u, v - u) / glm::dot(v - u, v - u), 0.0, 1.0);
        const glm::dvec3 x = u + s * (v - u);
        if (glm::distance(p, x) < glm::distance(p, best))
            best = x;
    }
    return best;
}

TEST(PointTriangle, EveryVoronoiRegion)
{
    const glm::dvec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
    struct Case {
        glm::dvec3 p, expected;
        TriangleRegion region;
    };
    for (const double h : {0.0, 0.7, -0.3}) {
        const Case cases[] = {
            {{0.2, 0.3, h}, {0.2, 0.3, 0}, TriangleRegion::Face},     {{-1, -2, h}, a, TriangleRegion::VertexA},
            {{3, -0.5, h}, b, TriangleRegion::VertexB},               {{-0.2, 4, h}, c, TriangleRegion::VertexC},
            {{0.4, -1, h}, {0.4, 0, 0}, TriangleRegion::EdgeAB},      {{1, 1, h}, {0.5, 0.5, 0}, TriangleRegion::EdgeBC},
            {{-2, 0.75, h}, {0, 0.75, 0}, TriangleRegion::EdgeCA},
        };
        for (const Case& k : cases) {
            const lumis::TrianglePoint q = lumis::closestPointOnTriangle(k.p, a, b, c);
            EXPECT_EQ(q.region, k.region) << k.p.x << " " << k.p.y << " " << h;
            EXPECT_LT(glm::distance(q.point, k.expected), 1e-15);
        }
    }
    // Degenerate triangles: the nearest point of the segment they collapse to.
    const lumis::TrianglePoint q = lumis::closestPointOnTriangle({0.5, 1, 0}, a, b, glm::dvec3(2, 0, 0));
    EXPECT_LT(glm::distance(q.point, glm::dvec3(0.5, 0, 0)), 1e-15);
    EXPECT_LT(glm::distance(lumis::closestPointOnTriangle({1, 1, 1}, a, a, a).point, a), 1e-15);
}

TEST(PointTriangle, MatchesBruteForceOnRandomTriangles)
{
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-1, 1);
    int regions[7] = {};
    double worst = 0;
    for (int t = 0; t < 200; ++t) {
        const glm::dvec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
        const glm::dvec3 c = t % 4 == 0 ? a + (b - a) * 0.5 + glm::dvec3(1e-3 * u(rng), 1e-3, 0) : glm::dvec3(u(rng), u(rng), u(rng)); // some slivers
        for (int k = 0; k < 200; ++k) {
            const glm::dvec3 p(2 * u(rng), 2 * u(rng), 2 * u(rng));
            const lumis::TrianglePoint q = lumis::closestPointOnTriangle(p, a, b, c);
            ++regions[static_cast<int>(q.region)];
            worst = std::max(worst, std::abs(glm::distance(p, q.point) - glm::distance(p, bruteClosest(p, a, b, c))));
        }
    }
    EXPECT_LT(worst, 1e-12);
    for (int r : regions)
        EXPECT_GT(r, 100); // every region exercised
}

TEST(MeshCompare, BvhMatchesLinearScan)
{
    for (const int level : {2, 6}) { // 320 and 81,920 triangles
        const Mesh m = icosphere(level);
        const MeshDistance d(m);
        EXPECT_EQ(d.triangleCount(), m.triangles.size());
        std::mt19937_64 rng(5);
        std::uniform_real_distribution<double> u(-1.5, 1.5);
        for (int k = 0; k < (level == 2 ? 2000 : 60); ++k) {
            const glm::dvec3 p(u(rng), u(rng), u(rng));
            double best = std::numeric_limits<double>::infinity();
            for (const auto& f : m.triangles) {
                const auto& v = m.vertices;
                const glm::dvec3 a = v[static_cast<std::size_t>(f[0])], b = v[static_cast<std::size_t>(f[1])], c = v[static_cast<std::size_t>(f[2])];
                best = std::min(best, glm::distance(p, lumis::closestPointOnTriangle(p, a, b, c).point));
            }
            const MeshDistance::Hit hit = d.closest(p);
            EXPECT_DOUBLE_EQ(hit.distance, best);
            if (glm::length(p) < 1 - sagitta(m) - 1e-9) { // inside the inscribed sphere
                EXPECT_LT(hit.signed_distance, 0);
            } else if (glm::length(p) > 1 + 1e-9) {
                EXPECT_GT(hit.signed_distance, 0);
            }
        }
    }
}

TEST(MeshCompare, SphereAgainstPointsAtKnownRadii)
{
    const Mesh m = icosphere(4); // 5120 triangles
    const MeshDistance d(m);
    const double sag = sagitta(m);
    std::mt19937_64 rng(2);
    std::normal_distribution<double> g;
    double worst = 0;
    for (const double r : {0.3, 0.9, 0.99, 1.0, 1.01, 1.1, 2.0}) {
        std::vector<glm::dvec3> points;
        for (int k = 0; k < 500; ++k)
            points.push_back(r * glm::normalize(glm::dvec3(g(rng), g(rng), g(rng))));
        const std::vector<double> sd = lumis::signedDistances(points, d);
        for (double s : sd) {
            worst = std::max(worst, std::abs(s - (r - 1)));
            EXPECT_NEAR(s, r - 1, sag + 1e-12) << "r " << r; // |sd| lies in [|r − 1| − sag, |r − 1|] or [.., + sag]
            if (std::abs(r - 1) > 2 * sag) {
                EXPECT_EQ(s > 0, r > 1) << "sign at r " << r;
            }
        }
    }
    std::printf("[ icosphere 5120 triangles: sagitta %.3g, worst |sd − (r − 1)| %.3g ]\n", sag, worst);
    RecordProperty("sagitta", std::to_string(sag));
    RecordProperty("worst_error", std::to_string(worst));
}

TEST(MeshCompare, PlaneAgainstKnownHeightsIsExactOverFacesEdgesAndVertices)
{
    const MeshDistance d(plane(10));
    std::vector<glm::dvec3> points;
    std::vector<double> heights;
    for (int j = 0; j <= 20; ++j)
        for (int i = 0; i <= 20; ++i) // every vertex, edge midpoint and diagonal midpoint
            for (const double h : {-0.25, -1e-6, 0.0, 1e-6, 0.125, 3.0}) {
                points.emplace_back(0.05 * i, 0.05 * j, h);
                heights.push_back(h);
            }
    const std::vector<double> sd = lumis::signedDistances(points, d);
    for (std::size_t k = 0; k < sd.size(); ++k)
        ASSERT_NEAR(sd[k], heights[k], 1e-15) << points[k].x << " " << points[k].y << " " << points[k].z;
    // Beyond the border: distance to the rim edge, outside above the plane.
    EXPECT_NEAR(d.closest({1.3, 0.5, 0.4}).distance, 0.5, 1e-15);
    EXPECT_GT(d.closest({1.3, 0.5, 0.4}).signed_distance, 0);
    EXPECT_TRUE(std::isnan(d.closest({std::nan(""), 0, 0}).distance));
}

TEST(MeshCompare, IdenticalMeshesMeasureZero)
{
    for (const Mesh& m : {plane(8), icosphere(3)}) {
        const lumis::MeshComparison c = lumis::compareMeshes(m, m, {20000, 9, {}});
        EXPECT_LT(c.chamfer, 1e-15);
        EXPECT_LT(c.hausdorff, 1e-14);
        EXPECT_LT(c.signed_to_truth.rmse, 1e-14);
        const lumis::MeshComparison v = lumis::compareMeshes(m, m, {0, 1, {}}); // vertices only
        EXPECT_LT(v.hausdorff, 1e-15);
    }
}

TEST(MeshCompare, OffsetAlongTheNormalMeasuresTheOffset)
{
    const double offset = 0.01;
    const lumis::MeshComparison p = lumis::compareMeshes(plane(8, offset), plane(8), {20000, 3, {}});
    EXPECT_NEAR(p.chamfer, offset, 1e-13); // sampled z = 0.01 up to barycentric rounding
    EXPECT_NEAR(p.hausdorff, offset, 1e-13);
    EXPECT_NEAR(p.signed_to_truth.mean, offset, 1e-13); // above = outside: positive
    EXPECT_NEAR(p.signed_to_truth.median, offset, 1e-13);
    EXPECT_LT(p.signed_to_truth.stdev, 1e-13);
    const lumis::MeshComparison below = lumis::compareMeshes(plane(8, -offset), plane(8), {5000, 3, {}});
    EXPECT_NEAR(below.signed_to_truth.mean, -offset, 1e-13);

    // Sphere grown by the offset: each face moves by offset × its plane distance (1 − sagitta..1).
    const Mesh truth = icosphere(3);
    Mesh grown = truth;
    for (auto& v : grown.vertices)
        v *= 1 + offset;
    const double sag = sagitta(truth);
    const lumis::MeshComparison s = lumis::compareMeshes(grown, truth, {20000, 4, {}});
    EXPECT_NEAR(s.chamfer, offset, offset * sag + 1e-12);
    EXPECT_NEAR(s.signed_to_truth.mean, offset, offset * sag + 1e-12);
    EXPECT_NEAR(s.hausdorff, offset, offset * sag + 1e-12);
    EXPECT_NEAR(s.chamfer, 0.5 * (s.recon_to_truth_mean + s.truth_to_recon_mean), 1e-18);
}

TEST(MeshCompare, StatisticsSkipNonFinite)
{
    const lumis::DistanceStats s = lumis::summarize({3, -1, 2, std::nan(""), 4, std::numeric_limits<double>::infinity(), 1, -3});
    EXPECT_EQ(s.count, 6);
    EXPECT_EQ(s.nonfinite, 2);
    EXPECT_DOUBLE_EQ(s.mean, 1.0);
    EXPECT_DOUBLE_EQ(s.median, 1.5);
    EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(40.0 / 6));
    EXPECT_DOUBLE_EQ(s.stdev, std::sqrt(40.0 / 6 - 1));
    EXPECT_DOUBLE_EQ(s.max_abs, 4.0);
    EXPECT_DOUBLE_EQ(s.mean_abs, 14.0 / 6);
    EXPECT_EQ(lumis::summarize({}).count, 0);
}

TEST(MeshCompare, SamplingIsAreaWeightedUniformAndDeterministic)
{
    // Unit square split at x = 0.9 into a triangle of area 0.45 and a quad of 0.55 (two triangles).
    Mesh m;
    m.vertices = {{0, 0, 0}, {0.9, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0.9, 1, 0}, {0, 1, 0}};
    m.triangles = {{0, 1, 5}, {1, 4, 5}, {1, 2, 3}, {1, 3, 4}}; // areas 0.45, 0.45, 0.05, 0.05
    const std::size_t n = 200000;
    const lumis::PointCloud a = lumis::samplePointsOnMesh(m, n, 42), b = lumis::samplePointsOnMesh(m, n, 42);
    ASSERT_EQ(a.size(), n);
    ASSERT_EQ(a.normals.size(), n);
    EXPECT_EQ(a.points, b.points);
    std::size_t right = 0, lower_left = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const glm::dvec3& p = a.points[i];
        EXPECT_TRUE(p.x >= 0 && p.x <= 1 && p.y >= 0 && p.y <= 1 && p.z == 0);
        EXPECT_NEAR(a.normals[i].z, 1.0, 1e-15);
        right += p.x > 0.9 ? 1 : 0;
        lower_left += (p.x < 0.45 && p.y < 0.5) ? 1 : 0; // a quarter of the left part's area 0.9
    }
    const double nd = static_cast<double>(n);
    EXPECT_NEAR(static_cast<double>(right) / nd, 0.1, 5 * std::sqrt(0.1 * 0.9 / nd));
    EXPECT_NEAR(static_cast<double>(lower_left) / nd, 0.225, 5 * std::sqrt(0.225 * 0.775 / nd));
    EXPECT_NE(lumis::samplePointsOnMesh(m, 10, 43).points, lumis::samplePointsOnMesh(m, 10, 42).points);
}

TEST(MeshCompare, BadMeshesThrow)
{
    EXPECT_THROW(MeshDistance(Mesh{}), lumis::Error);
    Mesh flat;
    flat.vertices = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
    flat.triangles = {{0, 1, 2}};
    EXPECT_THROW(MeshDistance{flat}, lumis::Error);
    EXPECT_THROW(lumis::samplePointsOnMesh(flat, 10, 1), lumis::Error);
    Mesh bad = plane(1);
    bad.triangles[1][2] = 17;
    EXPECT_THROW(MeshDistance{bad}, lumis::Error);
    EXPECT_THROW(lumis::compareMeshes(bad, plane(1)), lumis::Error);

    // The error says which of the two meshes is unusable.
    lumis::MeshCompareOptions named;
    named.samples = 10;
    named.reconstruction_name = "the mesh 'scan.ply'";
    named.truth_name = "the ground truth 'bunny.ply'";
    const auto message = [&](const Mesh& recon, const Mesh& truth) {
        try {
            lumis::compareMeshes(recon, truth, named);
        } catch (const lumis::Error& e) {
            return std::string(e.what());
        }
        return std::string("(no error)");
    };
    EXPECT_EQ(message(flat, plane(1)).rfind("the mesh 'scan.ply': ", 0), 0u) << message(flat, plane(1));
    EXPECT_EQ(message(plane(1), flat).rfind("the ground truth 'bunny.ply': ", 0), 0u) << message(plane(1), flat);
}

} // namespace
