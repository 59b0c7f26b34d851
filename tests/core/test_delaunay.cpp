// Per-frame Delaunay of feature points: grids on a plane (count 2(n−1)(m−1), empty
// circumcircles, the hull covered exactly once), random and lattice points (Euler count with
// collinear hull points), and every input cv::Subdiv2D cannot take: duplicates, collinear and
// nearly collinear sets, 0–3 points, NaN, points behind the camera or outside the image.
#include <lumis/core/error.hpp>
#include <lumis/core/geometry/delaunay.hpp>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace {

using lumis::DelaunayOptions;
using lumis::DelaunayReport;
using lumis::DelaunayStatus;

// 640×480, fx = fy = 500, at (0, 0, 2) looking down (world −Z): x_cam = x, y_cam = −y, z_cam = 2 − z.
lumis::PinholeCamera lookingDown()
{
    lumis::PinholeCamera c;
    c.fx = c.fy = 500;
    c.cx = 320;
    c.cy = 240;
    c.width = 640;
    c.height = 480;
    c.rotation = glm::dmat3(1, 0, 0, 0, -1, 0, 0, 0, -1);
    c.translation = glm::dvec3(0, 0, 2);
    return c;
}

std::vector<glm::dvec3> grid(int n, int m, double spacing, double z = 0.0)
{
    std::vector<glm::dvec3> points;
    for (int j = 0; j < m; ++j)
        for (int i = 0; i < n; ++i)
            points.emplace_back((i - 0.5 * (n - 1)) * spacing, (j - 0.5 * (m - 1)) * spacing, z);
    return points;
}

double cross2(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c)
{
    return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

// Largest incircle determinant of any point against any triangle (either winding), relative
// to the triangle's size^4: > 0 means a point strictly inside a circumcircle.
double worstIncircle(const std::vector<glm::dvec2>& p, const std::vector<std::array<int, 3>>& tris)
{
    double worst = -std::numeric_limits<double>::infinity();
    for (const auto& t : tris) {
        const glm::dvec2 a = p[static_cast<std::size_t>(t[0])];
        glm::dvec2 b = p[static_cast<std::size_t>(t[1])], c = p[static_cast<std::size_t>(t[2])];
        if (cross2(a, b, c) < 0)
            std::swap(b, c);
        const double l2 = std::max({glm::dot(b - a, b - a), glm::dot(c - b, c - b), glm::dot(a - c, a - c)});
        for (std::size_t k = 0; k < p.size(); ++k) {
            if (static_cast<int>(k) == t[0] || static_cast<int>(k) == t[1] || static_cast<int>(k) == t[2])
                continue;
            const glm::dvec2 A = a - p[k], B = b - p[k], C = c - p[k];
            const double det = (A.x * A.x + A.y * A.y) * (B.x * C.y - C.x * B.y) - (B.x * B.x + B.y * B.y) * (A.x * C.y - C.x * A.y) +
                               (C.x * C.x + C.y * C.y) * (A.x * B.y - B.x * A.y);
            worst = std::max(worst, det / (l2 * l2));
        }
    }
    return worst;
}

// Total area, every triangle wound as `sign` says: +1 for delaunay2D's cross > 0, −1 for a
// frame mesh (facing the camera is clockwise in y-down pixels).
double triangleAreaSum(const std::vector<glm::dvec2>& p, const std::vector<std::array<int, 3>>& tris, double sign = 1)
{
    double sum = 0;
    for (const auto& t : tris) {
        const double a = sign * cross2(p[static_cast<std::size_t>(t[0])], p[static_cast<std::size_t>(t[1])], p[static_cast<std::size_t>(t[2])]);
        EXPECT_GT(a, 0.0);
        sum += 0.5 * a;
    }
    return sum;
}

// Convex hull area and the number of points on the hull boundary (corners and points on edges).
std::pair<double, int> hull(std::vector<glm::dvec2> p)
{
    std::sort(p.begin(), p.end(), [](const glm::dvec2& a, const glm::dvec2& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
    std::vector<glm::dvec2> h(2 * p.size());
    std::size_t k = 0;
    for (std::size_t i = 0; i < p.size(); ++i) { // Andrew's monotone chain, collinear points dropped
        while (k >= 2 && cross2(h[k - 2], h[k - 1], p[i]) <= 0)
            --k;
        h[k++] = p[i];
    }
    for (std::size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
        while (k >= t && cross2(h[k - 2], h[k - 1], p[i]) <= 0)
            --k;
        h[k++] = p[i];
    }
    h.resize(k - 1);
    double area = 0;
    for (std::size_t i = 0; i < h.size(); ++i)
        area += 0.5 * cross2(glm::dvec2(0.0), h[i], h[(i + 1) % h.size()]);
    int on_boundary = 0;
    for (const auto& q : p)
        for (std::size_t i = 0; i < h.size(); ++i) {
            const glm::dvec2 a = h[i], b = h[(i + 1) % h.size()];
            if (std::abs(cross2(a, b, q)) <= 1e-9 * glm::distance(a, b) && glm::dot(q - a, b - a) >= 0 && glm::dot(q - b, a - b) >= 0) {
                ++on_boundary;
                break;
            }
        }
    return {area, on_boundary};
}

TEST(Delaunay, GridOnPlaneSeenByCamera)
{
    const lumis::PinholeCamera camera = lookingDown();
    for (const auto& [n, m] : {std::pair{7, 5}, std::pair{12, 9}, std::pair{2, 2}, std::pair{20, 2}}) {
        const auto points = grid(n, m, 0.04);
        const lumis::FrameMesh out = lumis::triangulateFrame(points, camera);
        ASSERT_EQ(out.report.status, DelaunayStatus::Ok) << out.report.message;
        EXPECT_EQ(out.report.used, n * m);
        EXPECT_EQ(out.mesh.vertices.size(), static_cast<std::size_t>(n * m));
        EXPECT_EQ(out.mesh.triangles.size(), static_cast<std::size_t>(2 * (n - 1) * (m - 1))) << n << "×" << m;
        EXPECT_EQ(out.report.triangles, 2 * (n - 1) * (m - 1));
        // The fronto-parallel grid is cocircular everywhere: allowed on the circle, never inside.
        EXPECT_LT(worstIncircle(out.pixels, out.mesh.triangles), 1e-6);
        const double cell_px = 0.04 * 500 / 2;
        EXPECT_NEAR(triangleAreaSum(out.pixels, out.mesh.triangles, -1), (n - 1) * (m - 1) * cell_px * cell_px, 1e-6);
        for (const auto& t : out.mesh.triangles) { // facing the camera (world +Z, towards the eye)
            const glm::dvec3 a = out.mesh.vertices[static_cast<std::size_t>(t[0])];
            const glm::dvec3 nrm = glm::cross(out.mesh.vertices[static_cast<std::size_t>(t[1])] - a, out.mesh.vertices[static_cast<std::size_t>(t[2])] - a);
            EXPECT_GT(nrm.z, 0.0);
        }
        for (std::size_t v = 0; v < out.mesh.vertices.size(); ++v)
            EXPECT_EQ(out.mesh.vertices[v], points[static_cast<std::size_t>(out.source[v])]);
    }
}

TEST(Delaunay, TiltedPlaneGridAndRandomPointsSatisfyEmptyCircumcircle)
{
    const lumis::PinholeCamera camera = lookingDown();
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-0.4, 0.4);
    std::vector<glm::dvec3> tilted = grid(9, 7, 0.05), random;
    for (auto& p : tilted)
        p.z = 0.4 * p.x + 0.2 * p.y; // perspective: no longer cocircular, rows still collinear
    for (int i = 0; i < 400; ++i) {
        const double x = u(rng), y = 0.7 * u(rng);
        random.emplace_back(x, y, 0.3 * x);
    }
    for (const auto* points : {&tilted, &random}) {
        const lumis::FrameMesh out = lumis::triangulateFrame(*points, camera);
        ASSERT_EQ(out.report.status, DelaunayStatus::Ok) << out.report.message;
        const auto [area, h] = hull(out.pixels);
        EXPECT_EQ(out.mesh.triangles.size(), static_cast<std::size_t>(2 * out.report.used - 2 - h));
        EXPECT_NEAR(triangleAreaSum(out.pixels, out.mesh.triangles, -1), area, 1e-6 * area);
        EXPECT_LT(worstIncircle(out.pixels, out.mesh.triangles), 1e-6);
    }
}

TEST(Delaunay, IntegerLatticeWithDuplicatesAndCollinearRuns)
{
    // Many cocircular quadruples, collinear runs and repeated points: what makes Subdiv2D fail.
    std::mt19937_64 rng(3);
    std::uniform_int_distribution<int> coord(0, 12);
    std::vector<glm::dvec2> points;
    for (int i = 0; i < 300; ++i)
        points.emplace_back(10.0 * coord(rng), 10.0 * coord(rng));
    DelaunayReport report;
    const auto tris = lumis::delaunay2D(points, DelaunayOptions{}, report);
    ASSERT_EQ(report.status, DelaunayStatus::Ok) << report.message;
    EXPECT_EQ(report.used + report.duplicates, 300);
    EXPECT_GT(report.duplicates, 0);
    std::vector<glm::dvec2> unique;
    std::vector<bool> seen(13 * 13, false);
    for (const auto& p : points) {
        const auto k = static_cast<std::size_t>(p.x / 10 * 13 + p.y / 10);
        if (!seen[k])
            unique.push_back(p);
        seen[k] = true;
    }
    EXPECT_EQ(static_cast<int>(unique.size()), report.used);
    const auto [area, h] = hull(unique);
    EXPECT_EQ(tris.size(), static_cast<std::size_t>(2 * report.used - 2 - h));
    EXPECT_NEAR(triangleAreaSum(points, tris), area, 1e-9 * area);
    EXPECT_LT(worstIncircle(points, tris), 1e-9);
}

TEST(Delaunay, DuplicatesAreCountedAndTheFirstIsKept)
{
    const lumis::PinholeCamera camera = lookingDown();
    std::vector<glm::dvec3> points = grid(6, 5, 0.04);
    const std::size_t n = points.size();
    points.push_back(points[3]);                               // exact
    points.push_back(points[7] + glm::dvec3(1e-9, 0, 0));      // 2.5e-7 px away
    const glm::dvec3 eye(0, 0, 2), copy = points[2];
    points.push_back(eye + 1.25 * (points[11] - eye));          // same ray, farther: the same pixel
    points.insert(points.begin() + 2, copy);                    // a duplicate before later points
    const lumis::FrameMesh out = lumis::triangulateFrame(points, camera);
    ASSERT_EQ(out.report.status, DelaunayStatus::Ok) << out.report.message;
    EXPECT_EQ(out.report.duplicates, 4);
    EXPECT_EQ(out.report.used, static_cast<int>(n));
    EXPECT_EQ(out.mesh.triangles.size(), static_cast<std::size_t>(2 * 5 * 4));
    for (int s : out.source)
        EXPECT_LE(s, static_cast<int>(n)); // never one of the appended copies
    for (int s : out.source)
        EXPECT_NE(s, 3); // the copy inserted at index 3 came after the original at 2
}

TEST(Delaunay, ExactlyCollinearGivesNoTrianglesAndAReason)
{
    const lumis::PinholeCamera camera = lookingDown();
    std::vector<glm::dvec3> line;
    for (int i = 0; i < 20; ++i)
        line.emplace_back(-0.3 + 0.03 * i, 0.1 - 0.015 * i, 0.0);
    const lumis::FrameMesh out = lumis::triangulateFrame(line, camera);
    EXPECT_EQ(out.report.status, DelaunayStatus::Collinear);
    EXPECT_FALSE(out.report.message.empty());
    EXPECT_TRUE(out.mesh.triangles.empty());
    EXPECT_LT(out.report.collinearity, 1e-6);

    std::vector<glm::dvec2> vertical, three{{5, 5}, {6, 6}, {100, 100}};
    for (int i = 0; i < 10; ++i)
        vertical.emplace_back(42.0, 3.0 * i);
    DelaunayReport report;
    EXPECT_TRUE(lumis::delaunay2D(vertical, {}, report).empty());
    EXPECT_EQ(report.status, DelaunayStatus::Collinear);
    EXPECT_TRUE(lumis::delaunay2D(three, {}, report).empty());
    EXPECT_EQ(report.status, DelaunayStatus::Collinear);
}

TEST(Delaunay, NearlyCollinearIsRefusedAndJustOffTheLineIsTriangulated)
{
    std::vector<glm::dvec2> points;
    for (int i = 0; i < 30; ++i)
        points.emplace_back(10.0 + 7.0 * i, 20.0 + 3.0 * i + (i % 2 ? 1e-9 : 0.0));
    DelaunayReport report;
    EXPECT_TRUE(lumis::delaunay2D(points, {}, report).empty());
    EXPECT_EQ(report.status, DelaunayStatus::Collinear);
    EXPECT_LT(report.max_line_distance_px, 1e-8);

    // One point 0.5 or 0.05 px off the 220 px line: a valid fan of n − 2 triangles (whose
    // circumcircles reach ~1e5 px: the far virtual vertices keep them).
    for (const double off : {0.5, 0.05}) {
        std::vector<glm::dvec2> fan = points;
        fan[15].y += off;
        const auto tris = lumis::delaunay2D(fan, {}, report);
        ASSERT_EQ(report.status, DelaunayStatus::Ok) << report.message;
        EXPECT_EQ(tris.size(), points.size() - 2) << off;
        EXPECT_LT(worstIncircle(fan, tris), 1e-6);
    }
}

TEST(Delaunay, ZeroToThreePoints)
{
    DelaunayReport report;
    std::vector<glm::dvec2> points;
    for (int n = 0; n < 3; ++n) {
        EXPECT_TRUE(lumis::delaunay2D(points, {}, report).empty());
        EXPECT_EQ(report.status, DelaunayStatus::TooFewPoints) << n;
        points.emplace_back(10.0 * n, 5.0 * n * n);
    }
    const auto tris = lumis::delaunay2D(points, {}, report);
    ASSERT_EQ(tris.size(), 1u);
    EXPECT_GT(cross2(points[static_cast<std::size_t>(tris[0][0])], points[static_cast<std::size_t>(tris[0][1])],
                     points[static_cast<std::size_t>(tris[0][2])]),
              0.0);
    // Three points, two of them the same: too few once deduplicated.
    points[2] = points[1];
    EXPECT_TRUE(lumis::delaunay2D(points, {}, report).empty());
    EXPECT_EQ(report.status, DelaunayStatus::TooFewPoints);
    EXPECT_EQ(report.duplicates, 1);
    // Through the camera too: nothing, no throw.
    const lumis::FrameMesh none = lumis::triangulateFrame({}, lookingDown());
    EXPECT_EQ(none.report.status, DelaunayStatus::TooFewPoints);
}

TEST(Delaunay, NonFiniteBehindAndOutsidePointsAreDroppedAndCounted)
{
    const lumis::PinholeCamera camera = lookingDown();
    const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
    std::vector<glm::dvec3> points = grid(5, 4, 0.05);
    points.insert(points.begin(), glm::dvec3(nan, 0, 0));
    points.emplace_back(0, inf, 0);
    points.emplace_back(0.0, 0.0, 3.0);   // above the camera: behind it
    points.emplace_back(0.1, 0.0, 1.995); // 5 mm in front: inside camera.near = 1 cm
    points.emplace_back(0.0, 0.0, 2.0);   // at the eye
    points.emplace_back(2.0, 0.0, 0.0);   // projects to x = 820 px
    points.emplace_back(0.0, -0.48, 0.0); // projects to y = 360... inside
    points.emplace_back(0.0, -0.96, 0.0); // y = 480: outside (the image is [0, 480))
    const lumis::FrameMesh out = lumis::triangulateFrame(points, camera);
    EXPECT_EQ(out.report.input, static_cast<int>(points.size()));
    EXPECT_EQ(out.report.nonfinite, 2);
    EXPECT_EQ(out.report.behind_camera, 3);
    EXPECT_EQ(out.report.outside_image, 2);
    EXPECT_EQ(out.report.used, 21);
    ASSERT_EQ(out.report.status, DelaunayStatus::Ok);
    for (int s : out.source)
        EXPECT_TRUE(std::isfinite(points[static_cast<std::size_t>(s)].x));

    std::vector<glm::dvec2> flat{{0, 0}, {nan, 1}, {10, 0}, {0, inf}, {0, 10}};
    DelaunayReport report;
    EXPECT_EQ(lumis::delaunay2D(flat, {}, report).size(), 1u);
    EXPECT_EQ(report.nonfinite, 2);

    // All behind: nothing to triangulate, still no throw.
    const lumis::FrameMesh behind = lumis::triangulateFrame(grid(4, 4, 0.1, 5.0), camera);
    EXPECT_EQ(behind.report.behind_camera, 16);
    EXPECT_EQ(behind.report.status, DelaunayStatus::TooFewPoints);
}

TEST(Delaunay, LongEdgesDoNotBridgeForegroundAndBackground)
{
    const lumis::PinholeCamera camera = lookingDown();
    std::vector<glm::dvec3> points; // floor 2 m away, less what the box top hides
    for (const auto& p : grid(10, 8, 0.05, 0.0))
        if (!(p.x > -0.06 && p.x < 0.11 && p.y > -0.07 && p.y < 0.1))
            points.push_back(p);
    for (const auto& p : grid(4, 4, 0.02, 1.0))              // a box top 1 m away, over the floor's middle
        points.push_back(p + glm::dvec3(0.013, 0.007, 0.0));
    DelaunayOptions options;
    const lumis::FrameMesh all = lumis::triangulateFrame(points, camera, options);
    options.max_edge_length = 0.08;
    const lumis::FrameMesh cut = lumis::triangulateFrame(points, camera, options);
    ASSERT_EQ(cut.report.status, DelaunayStatus::Ok);
    EXPECT_GT(cut.report.long_edge_triangles, 0);
    EXPECT_EQ(static_cast<std::size_t>(cut.report.long_edge_triangles) + cut.mesh.triangles.size(), all.mesh.triangles.size());
    int top = 0;
    for (const auto& t : cut.mesh.triangles) {
        const double z0 = cut.mesh.vertices[static_cast<std::size_t>(t[0])].z;
        for (int v : t)
            EXPECT_EQ(cut.mesh.vertices[static_cast<std::size_t>(v)].z, z0); // never across the depth jump
        top += z0 > 0.5 ? 1 : 0;
    }
    EXPECT_EQ(top, 2 * 3 * 3); // the box top's own grid survives
}

TEST(Delaunay, UnusableCameraThrows)
{
    lumis::PinholeCamera camera = lookingDown();
    camera.fx = 0;
    EXPECT_THROW(lumis::triangulateFrame(grid(3, 3, 0.1), camera), lumis::Error);
    camera = lookingDown();
    camera.translation.x = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(lumis::triangulateFrame(grid(3, 3, 0.1), camera), lumis::Error);
}

} // namespace
