#include "editor_test_support.hpp"

#include <editor/core/orbit_camera.hpp>
#include <editor/core/view_camera.hpp>

#include <glm/geometric.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <gtest/gtest.h>
#include <osg/Matrixd>

#include <cmath>

using namespace lumis;
using namespace lumis::editor;
using lumis::test::expectNear;
using lumis::test::frontCamera;

namespace {

glm::dvec2 pinholePixel(const PinholeCamera& c, const glm::dvec3& world)
{
    const glm::dvec3 p = c.rotation * world + c.translation;
    return {c.fx * p.x / p.z + c.cx, c.fy * p.y / p.z + c.cy};
}

} // namespace

TEST(ArViewCamera, ProjectsAsThePinholeModelWithPixelCentres)
{
    const PinholeCamera cam = frontCamera();
    // OpenCV pixel u is the centre of viewport pixel u, i.e. x = u + 0.5 at the camera's own size.
    const ViewCamera v = arViewCamera(cam, cam.width, cam.height);
    for (const glm::dvec3 p : {glm::dvec3(0, 0, 0), glm::dvec3(0.3, 1.0, -0.2), glm::dvec3(-0.5, 0.5, 0.4)}) {
        const glm::dvec2 expected = pinholePixel(cam, p) + glm::dvec2(0.5);
        const auto got = v.project(p);
        ASSERT_TRUE(got);
        EXPECT_NEAR(got->x, expected.x, 1e-6);
        EXPECT_NEAR(got->y, expected.y, 1e-6);
    }
    expectNear(v.eye(), {0, -2, 0});
    EXPECT_FALSE(v.project({0, -3, 0})); // behind the camera
}

TEST(ArViewCamera, RayThroughAPixelMeetsThePointThatProjectsThere)
{
    const PinholeCamera cam = frontCamera();
    const ViewCamera v = arViewCamera(cam, 1280, 720); // stretched into another viewport size
    const glm::dvec3 p(0.25, 0.75, -0.3);
    const auto pixel = v.project(p);
    ASSERT_TRUE(pixel);
    // Closed form in that viewport: x = (u + 0.5) · 1280 / 640, y = (v + 0.5) · 720 / 480.
    const glm::dvec2 uv = pinholePixel(cam, p);
    EXPECT_NEAR(pixel->x, (uv.x + 0.5) * 2.0, 1e-6);
    EXPECT_NEAR(pixel->y, (uv.y + 0.5) * 1.5, 1e-6);
    const Ray r = v.ray(*pixel);
    expectNear(r.origin, {0, -2, 0}, 1e-9);
    EXPECT_NEAR(glm::length(r.direction), 1.0, 1e-12);
    const double t = glm::dot(p - r.origin, r.direction);
    expectNear(r.at(t), p, 1e-6);
    // The centre pixel looks straight ahead (+Y).
    const Ray centre = arViewCamera(cam, 640, 480).ray({320.0, 240.0});
    expectNear(centre.direction, {0, 1, 0}, 1e-9);
}

TEST(ViewCamera, WorldPerPixelAtDepth)
{
    const ViewCamera v = arViewCamera(frontCamera(), 640, 480);
    // 500 px focal length: at 2 m one pixel is 2 / 500 m.
    EXPECT_NEAR(v.worldPerPixel({0, 0, 0}), 2.0 / 500.0, 1e-9);
    EXPECT_NEAR(v.worldPerPixel({0.4, 2, 0}), 4.0 / 500.0, 1e-9);
}

TEST(ViewCamera, ToOsgMatrixKeepsTheTransform)
{
    const ViewCamera v = arViewCamera(frontCamera(), 640, 480);
    const osg::Matrixd m = toOsgMatrix(v.view);
    const osg::Vec3d p = osg::Vec3d(0.1, 0.2, 0.3) * m; // OSG: row vectors
    const glm::dvec4 q = v.view * glm::dvec4(0.1, 0.2, 0.3, 1.0);
    expectNear({p.x(), p.y(), p.z()}, glm::dvec3(q), 1e-12);
}

TEST(OrbitCamera, EyeSitsAtDistanceAlongYawAndPitch)
{
    OrbitCamera cam;
    cam.target = {1, 2, 0.5};
    cam.distance = 2;
    cam.yaw_deg = 0;
    cam.pitch_deg = 0;
    expectNear(cam.eye(), {3, 2, 0.5});
    cam.yaw_deg = 90;
    cam.pitch_deg = 30;
    expectNear(cam.eye(), {1, 2 + 2 * std::cos(M_PI / 6), 0.5 + 1.0});
    // The target is at the centre of the view, and up is +Z.
    const ViewCamera v = cam.viewCamera(800, 600);
    const auto centre = v.project(cam.target);
    ASSERT_TRUE(centre);
    EXPECT_NEAR(centre->x, 400, 1e-9);
    EXPECT_NEAR(centre->y, 300, 1e-9);
    const auto above = v.project(cam.target + glm::dvec3(0, 0, 0.1));
    ASSERT_TRUE(above);
    EXPECT_LT(above->y, 300); // higher in the world is higher on screen (smaller y)
    expectNear(v.ray({400, 300}).direction, glm::normalize(cam.target - cam.eye()), 1e-9);
}

TEST(OrbitCamera, OrbitClampsPitchShortOfThePoles)
{
    OrbitCamera cam;
    cam.orbit(0, 1e6);
    EXPECT_DOUBLE_EQ(cam.pitch_deg, OrbitCamera::kMaxPitch);
    cam.orbit(0, -1e6);
    EXPECT_DOUBLE_EQ(cam.pitch_deg, -OrbitCamera::kMaxPitch);
    const ViewCamera v = cam.viewCamera(100, 100);
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            EXPECT_TRUE(std::isfinite(v.view[c][r]));
    const double yaw = cam.yaw_deg;
    cam.orbit(10, 0);
    EXPECT_NEAR(cam.yaw_deg, yaw - 10 * OrbitCamera::kOrbitDegPerPixel, 1e-12);
}

TEST(OrbitCamera, PanMovesTheTargetWithThePointer)
{
    OrbitCamera cam;
    cam.target = {0, 0, 0};
    cam.distance = 4;
    cam.yaw_deg = -90; // eye on −Y looking along +Y: screen right is +X
    cam.pitch_deg = 0;
    const double h = 600;
    const ViewCamera before = cam.viewCamera(800, h);
    const glm::dvec3 point(0, 0, 0);
    const glm::dvec2 p0 = *before.project(point);
    cam.pan(50, 0, h);
    // Dragging 50 px right moves the scene 50 px right: the target went left (−X).
    EXPECT_LT(cam.target.x, 0.0);
    const glm::dvec2 p1 = *cam.viewCamera(800, h).project(point);
    EXPECT_NEAR(p1.x - p0.x, 50.0, 1e-6);
    EXPECT_NEAR(p1.y - p0.y, 0.0, 1e-6);
    cam.pan(0, 30, h);
    const glm::dvec2 p2 = *cam.viewCamera(800, h).project(point);
    EXPECT_NEAR(p2.y - p1.y, 30.0, 1e-6);
}

TEST(OrbitCamera, ZoomAndFocus)
{
    OrbitCamera cam;
    cam.distance = 10;
    cam.zoom(1);
    EXPECT_NEAR(cam.distance, 9.0, 1e-12);
    cam.zoom(-2);
    EXPECT_NEAR(cam.distance, 10.0 / 0.9, 1e-9);
    cam.zoom(1e6);
    EXPECT_DOUBLE_EQ(cam.distance, OrbitCamera::kMinDistance);
    cam.focus(Aabb{{-1, -1, 0}, {1, 1, 2}});
    expectNear(cam.target, {0, 0, 1});
    // The bounding sphere (radius √3) fills the vertical field of view with a 10 % margin.
    EXPECT_NEAR(cam.distance, 1.1 * std::sqrt(3.0) / std::sin(M_PI / 8), 1e-9);
    // Every corner is on screen.
    const ViewCamera v = cam.viewCamera(800, 800);
    for (double x : {-1.0, 1.0})
        for (double y : {-1.0, 1.0})
            for (double z : {0.0, 2.0}) {
                const auto p = v.project({x, y, z});
                ASSERT_TRUE(p);
                EXPECT_GT(p->x, 0);
                EXPECT_LT(p->x, 800);
                EXPECT_GT(p->y, 0);
                EXPECT_LT(p->y, 800);
            }
}
