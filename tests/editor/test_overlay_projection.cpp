#include "editor_test_support.hpp"

#include <editor/core/detail/convex_polygon.hpp>
#include <editor/core/overlay_projection.hpp>

#include <glm/geometric.hpp>

using namespace lumis;
using namespace lumis::editor;

namespace {

// The front camera (eye at (0, −2, 0), looking along +Y, x right, z up) in a 640 × 480 viewport.
ViewCamera front() { return arViewCamera(test::frontCamera(), 640, 480); }

// The near plane's distance, from OpenGL's perspective matrix.
double nearOf(const ViewCamera& c) { return c.projection[3][2] / (c.projection[2][2] - 1.0); }

void expectPixel(const glm::dvec2& a, const glm::dvec2& b, double tolerance = 1e-6)
{
    EXPECT_NEAR(a.x, b.x, tolerance);
    EXPECT_NEAR(a.y, b.y, tolerance);
}

} // namespace

TEST(OverlayProjection, ASegmentInViewProjectsItsEnds)
{
    const ViewCamera c = front();
    const glm::dvec3 a(-0.3, 0.5, 0.2), b(0.4, 1.0, -0.1);
    const auto s = projectSegment(c, a, b);
    ASSERT_TRUE(s);
    expectPixel((*s)[0], *c.project(a));
    expectPixel((*s)[1], *c.project(b));
}

TEST(OverlayProjection, ASegmentThroughTheNearPlaneIsCutThere)
{
    const ViewCamera c = front();
    const double near = nearOf(c);
    ASSERT_GT(near, 0.0);
    // From 2 m ahead to 2 m behind the eye, passing 2 mm beside it: its part in front of the
    // near plane ends just beside the centre of the picture.
    const glm::dvec3 a(0.2, 0.0, 0.0), b(-0.196, -4.0, 0.0);
    EXPECT_FALSE(c.project(b)); // behind: a plain projection has nothing for it
    const auto s = projectSegment(c, a, b);
    ASSERT_TRUE(s);
    expectPixel((*s)[0], *c.project(a));
    // Where it crosses depth `near` (depth = y + 2), seen along the same ray at 1 m.
    const double t = (2.0 - near) / 4.0;
    const glm::dvec3 crossing = a + t * (b - a), eye(0, -2, 0);
    const glm::dvec3 same_ray = eye + (crossing - eye) / near;
    expectPixel((*s)[1], *c.project(same_ray), 1e-6);
    EXPECT_GT((*s)[1].x, 320.0);
    EXPECT_LT((*s)[1].x, 640.0);
    // Entirely behind: nothing.
    EXPECT_FALSE(projectSegment(c, {0, -2.5, 0}, {1, -3, 1}));
}

TEST(OverlayProjection, ASegmentLeavingTheViewStopsAtTheGuardBand)
{
    const ViewCamera c = front();
    // A horizontal line at the eye's height, 0.5 m to the right, from 2 m ahead to 1 m behind:
    // it leaves the picture on the right; kept up to 5 % past the edge (x = 672).
    const glm::dvec3 a(0.5, 0.0, 0.0), b(0.5, -3.0, 0.0);
    const auto s = projectSegment(c, a, b);
    ASSERT_TRUE(s);
    expectPixel((*s)[0], *c.project(a));
    EXPECT_NEAR((*s)[1].x, 640.0 * (1.0 + kOverlayGuardBand), 1e-6);
    EXPECT_NEAR((*s)[1].y, (*s)[0].y, 1e-6);
    // Wholly beside the view: nothing.
    EXPECT_FALSE(projectSegment(c, {-50, 1, 0}, {-40, 2, 0}));
}

TEST(OverlayProjection, APolygonAroundTheCameraIsClippedToTheView)
{
    const ViewCamera c = front();
    // A square wholly in front: its four corners.
    const std::vector<glm::dvec3> square = {{-0.2, 1, -0.2}, {0.2, 1, -0.2}, {0.2, 1, 0.2}, {-0.2, 1, 0.2}};
    const std::vector<glm::dvec2> s = projectConvexPolygon(c, square);
    ASSERT_EQ(s.size(), 4u);
    for (std::size_t i = 0; i < 4; ++i)
        expectPixel(s[i], *c.project(square[i]));
    // The floor 1 m below the eye, 6 m wide around it (behind it too): the lower half of the
    // picture, inside the guard band, holding the pixel just under the centre and the bottom corners.
    const std::vector<glm::dvec3> floor = {{-3, -5, -1}, {3, -5, -1}, {3, 1, -1}, {-3, 1, -1}};
    const std::vector<glm::dvec2> f = projectConvexPolygon(c, floor);
    ASSERT_GE(f.size(), 3u);
    const double horizon = c.project({0, 1000, 0})->y;
    for (const glm::dvec2& p : f) {
        EXPECT_GE(p.x, -32.0 - 1e-6);
        EXPECT_LE(p.x, 672.0 + 1e-6);
        EXPECT_LE(p.y, 504.0 + 1e-6);
        EXPECT_GE(p.y, horizon - 1e-6);
    }
    EXPECT_TRUE(detail::insideConvex({320, 450}, f)); // the floor 2.4 m ahead
    EXPECT_TRUE(detail::insideConvex({2, 478}, f));
    EXPECT_FALSE(detail::insideConvex({320, 200}, f));
    // Behind the camera: nothing.
    EXPECT_TRUE(projectConvexPolygon(c, {{-1, -3, -1}, {1, -3, -1}, {1, -4, 1}}).empty());
}
