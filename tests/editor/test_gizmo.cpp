#include "editor_test_support.hpp"

#include <editor/core/gizmo.hpp>

#include <glm/geometric.hpp>

#include <cmath>

using namespace lumis;
using namespace lumis::editor;
using lumis::test::expectNear;

namespace {

bool finite(const Transform& t)
{
    for (int i = 0; i < 3; ++i)
        if (!std::isfinite(t.position[i]) || !std::isfinite(t.rotation_deg[i]) || !std::isfinite(t.scale[i]))
            return false;
    return true;
}

// Eye at (0, −2, 0) looking along +Y, 640 × 480, f = 500 px: at the origin 1 px is 4 mm, so the
// 100 px gizmo is 0.4 m long; world +X is screen right, +Z screen up, +Y points into the screen.
// Pixel (320, 240) is the origin; world (x, 0, z) is at (320 + 250 x, 240 − 250 z).
ViewCamera frontView() { return arViewCamera(test::frontCamera(), 640, 480); }

glm::dvec2 px(double x, double z) { return {320.0 + 250.0 * x, 240.0 - 250.0 * z}; }

struct Scene {
    SceneDocument doc = test::emptyDocument();
    ViewCamera camera = frontView();
    NodeId node = kNoNode;
    explicit Scene(Transform t = {}, NodeId parent = kNoNode) { node = test::addNode(doc, "node", parent, t); }
    GizmoFrame frame(GizmoSpace space = GizmoSpace::World) const { return gizmoFrame(doc, node, space, camera); }
};

} // namespace

TEST(Gizmo, FrameSitsOnTheNodeAndKeepsItsSizeOnScreen)
{
    Scene s;
    const GizmoFrame f = s.frame();
    expectNear(f.origin, {0, 0, 0});
    EXPECT_NEAR(f.length, 0.4, 1e-9);
    Transform far;
    far.position = {0, 2, 0}; // twice as deep: twice as long in the world
    Scene s2(far);
    EXPECT_NEAR(s2.frame().length, 0.8, 1e-9);
    Transform turned;
    turned.rotation_deg = {0, 0, 90};
    Scene s3(turned);
    const GizmoFrame local = s3.frame(GizmoSpace::Local);
    expectNear(local.axes[0], {0, 1, 0});
    expectNear(local.axes[1], {-1, 0, 0});
    expectNear(s3.frame(GizmoSpace::World).axes[0], {1, 0, 0});
}

TEST(Gizmo, HitTestFindsTheNearestHandleInPixels)
{
    Scene s;
    const GizmoFrame f = s.frame();
    const auto shapes = handleShapes(GizmoMode::Translate, f, s.camera);
    ASSERT_EQ(shapes.size(), 6u); // three axes, three planes
    EXPECT_NEAR(shapes[0].points[1].x, 420.0, 1e-6); // X: 100 px to the right
    EXPECT_NEAR(shapes[4].points[1].y, 140.0, 1e-6); // Z: 100 px up
    EXPECT_FALSE(shapes[2].usable);                  // Y points into the screen: end-on
    EXPECT_TRUE(shapes[3].usable);                   // the XZ square faces the camera
    EXPECT_FALSE(shapes[1].usable);                  // the YZ square is edge-on

    EXPECT_EQ(hitTest(GizmoMode::Translate, f, s.camera, {380, 246}), (GizmoHandle{HandleKind::Axis, 0}));
    EXPECT_EQ(hitTest(GizmoMode::Translate, f, s.camera, {380, 249}), GizmoHandle{}); // 9 px off: missed
    EXPECT_EQ(hitTest(GizmoMode::Translate, f, s.camera, {324, 180}), (GizmoHandle{HandleKind::Axis, 2}));
    // Inside the XZ square (0.2 … 0.45 of the length along X and Z: 20 … 45 px).
    EXPECT_EQ(hitTest(GizmoMode::Translate, f, s.camera, {352, 208}), (GizmoHandle{HandleKind::Plane, 1}));
    EXPECT_EQ(hitTest(GizmoMode::Translate, f, s.camera, {100, 100}), GizmoHandle{});

    // Rings: the one about Y is a circle of radius 100 px.
    EXPECT_EQ(hitTest(GizmoMode::Rotate, f, s.camera, px(0.4 * std::cos(0.7), 0.4 * std::sin(0.7)) + glm::dvec2(3, 0)),
              (GizmoHandle{HandleKind::Ring, 1}));
    // Scale: the centre wins over the axes that start there.
    EXPECT_EQ(hitTest(GizmoMode::Scale, f, s.camera, {322, 241}), (GizmoHandle{HandleKind::Centre, -1}));
    EXPECT_EQ(hitTest(GizmoMode::Scale, f, s.camera, {400, 240}), (GizmoHandle{HandleKind::Axis, 0}));
}

TEST(Gizmo, NodeBehindTheCameraHasNoHandles)
{
    Transform behind;
    behind.position = {0, -3, 0};
    Scene s(behind);
    const GizmoFrame f = s.frame();
    EXPECT_TRUE(handleShapes(GizmoMode::Translate, f, s.camera).empty());
    EXPECT_EQ(hitTest(GizmoMode::Translate, f, s.camera, {320, 240}), GizmoHandle{});
}

TEST(Gizmo, ClosestOnLineAndRayPlaneInClosedForm)
{
    const Ray down{{0.3, 0.0, 5.0}, {0, 0, -1}};
    EXPECT_NEAR(*closestOnLine(down, {0, 0, 0}, {1, 0, 0}, 4.0), 0.3, 1e-12);
    const Ray skew{{0, -2, 1}, glm::normalize(glm::dvec3(1, 1, 0))};
    EXPECT_NEAR(*closestOnLine(skew, {0, 0, 0}, {1, 0, 0}, 4.0), 2.0, 1e-12);
    // Grazing: 3° off the line is refused at 4°; exactly along it too; never NaN.
    const double a = 3.0 * M_PI / 180.0;
    EXPECT_FALSE(closestOnLine(Ray{{0, 0, 1}, {std::cos(a), 0, std::sin(a)}}, {0, 0, 0}, {1, 0, 0}, 4.0));
    EXPECT_FALSE(closestOnLine(Ray{{0, 0, 1}, {1, 0, 0}}, {0, 0, 0}, {1, 0, 0}, 4.0));
    EXPECT_TRUE(closestOnLine(Ray{{0, 0, 1}, {std::cos(a), 0, std::sin(a)}}, {0, 0, 0}, {1, 0, 0}, 2.0));

    expectNear(*intersectRayPlane(down, {0, 0, 1}, {0, 0, 1}, 4.0), {0.3, 0, 1});
    EXPECT_FALSE(intersectRayPlane(Ray{{0, 0, 1}, {1, 0, 0}}, {0, 0, 0}, {0, 0, 1}, 4.0)); // parallel
    EXPECT_FALSE(intersectRayPlane(Ray{{0, 0, 1}, {0, 0, 1}}, {0, 0, 0}, {0, 0, 1}, 4.0)); // behind
    EXPECT_FALSE(intersectRayPlane(Ray{{0, 0, 1}, {std::cos(a), 0, -std::sin(a)}}, {0, 0, 0}, {0, 0, 1}, 4.0));

    EXPECT_DOUBLE_EQ(snapTo(0.26, 0.25), 0.25);
    EXPECT_DOUBLE_EQ(snapTo(-0.13, 0.25), -0.25);
    EXPECT_DOUBLE_EQ(snapTo(0.26, 0.0), 0.26);
    EXPECT_DOUBLE_EQ(distanceToSegment({5, 5}, {0, 0}, {10, 0}), 5.0);
    EXPECT_DOUBLE_EQ(distanceToSegment({-3, 4}, {0, 0}, {10, 0}), 5.0);
    EXPECT_DOUBLE_EQ(distanceToSegment({3, 4}, {0, 0}, {0, 0}), 5.0); // a segment of zero length
}

TEST(Gizmo, TranslateAlongAnAxisWithAndWithoutSnap)
{
    Scene s;
    const GizmoFrame f = s.frame();
    auto drag = GizmoDrag::begin(GizmoMode::Translate, {HandleKind::Axis, 0}, f, s.doc, s.node, s.camera, px(0.24, 0));
    ASSERT_TRUE(drag);
    // Not moved yet: the start transform.
    EXPECT_EQ(*drag->update(s.camera, px(0.24, 0), {}), Transform{});
    // 50 px right = 0.2 m.
    expectNear(drag->update(s.camera, px(0.44, 0), {})->position, {0.2, 0, 0}, 1e-9);
    expectNear(drag->amount(), {0.2, 0, 0}, 1e-9);
    // Off the axis the point nearest the pointer's ray counts: for the ray from (0, −2, 0)
    // along (0.44, 2, 0.1), t = 0.44 · 4 / (4 + 0.1²) on the X axis.
    expectNear(drag->update(s.camera, px(0.44, 0.1), {})->position, {1.76 / 4.01 - 0.24, 0, 0}, 1e-9);
    GizmoSnap snap;
    snap.enabled = true;
    snap.translate_step = 0.25;
    expectNear(drag->update(s.camera, px(0.44, 0), snap)->position, {0.25, 0, 0}, 1e-9);
    expectNear(drag->update(s.camera, px(0.3, 0), snap)->position, {0, 0, 0}, 1e-9);
    EXPECT_EQ(drag->node(), s.node);
    EXPECT_EQ(drag->startTransform(), Transform{});
}

TEST(Gizmo, TranslateInAPlaneAndUnderAScaledParent)
{
    Transform parent_t;
    parent_t.scale = glm::dvec3(2.0);
    Scene s(parent_t);
    const NodeId child = test::addNode(s.doc, "child", s.node);
    const GizmoFrame f = gizmoFrame(s.doc, child, GizmoSpace::World, s.camera);
    auto drag = GizmoDrag::begin(GizmoMode::Translate, {HandleKind::Plane, 1}, f, s.doc, child, s.camera, px(0.13, 0.13));
    ASSERT_TRUE(drag);
    const auto moved = drag->update(s.camera, px(0.33, 0.03), {});
    ASSERT_TRUE(moved);
    // World (0.2, 0, −0.1); the parent doubles everything, so locally half of it.
    expectNear(moved->position, {0.1, 0, -0.05}, 1e-9);
    expectNear(drag->amount(), {0.2, 0, -0.1}, 1e-9);
}

TEST(Gizmo, GrazingHandlesAreRefusedNeverNaN)
{
    Scene s;
    const GizmoFrame f = s.frame();
    // Y runs along the view ray: no drag along it, and no XY/YZ plane drags (edge-on).
    EXPECT_FALSE(GizmoDrag::begin(GizmoMode::Translate, {HandleKind::Axis, 1}, f, s.doc, s.node, s.camera, {320, 240}));
    EXPECT_FALSE(GizmoDrag::begin(GizmoMode::Translate, {HandleKind::Plane, 2}, f, s.doc, s.node, s.camera, {330, 240}));
    EXPECT_FALSE(GizmoDrag::begin(GizmoMode::Scale, {HandleKind::Axis, 1}, f, s.doc, s.node, s.camera, {320, 240}));
    // Wrong handle for the mode, no handle, no node, a frame of zero length.
    EXPECT_FALSE(GizmoDrag::begin(GizmoMode::Rotate, {HandleKind::Axis, 0}, f, s.doc, s.node, s.camera, {380, 240}));
    EXPECT_FALSE(GizmoDrag::begin(GizmoMode::Translate, {}, f, s.doc, s.node, s.camera, {380, 240}));
    EXPECT_FALSE(GizmoDrag::begin(GizmoMode::Translate, {HandleKind::Axis, 0}, f, s.doc, 999, s.camera, {380, 240}));
    GizmoFrame flat = f;
    flat.length = 0.0;
    EXPECT_FALSE(GizmoDrag::begin(GizmoMode::Scale, {HandleKind::Axis, 0}, flat, s.doc, s.node, s.camera, {380, 240}));

    // An X drag whose pointer goes far outside the viewport stays finite.
    auto drag = GizmoDrag::begin(GizmoMode::Translate, {HandleKind::Axis, 0}, f, s.doc, s.node, s.camera, px(0.2, 0));
    ASSERT_TRUE(drag);
    for (const glm::dvec2 p : {glm::dvec2(1e6, 240), glm::dvec2(-1e6, -1e6), glm::dvec2(320, 1e9)}) {
        const auto t = drag->update(s.camera, p, {});
        if (t) {
            EXPECT_TRUE(finite(*t));
        }
    }
}

TEST(Gizmo, RotateAboutTheAxisFacingTheCamera)
{
    Scene s;
    const GizmoFrame f = s.frame();
    auto drag = GizmoDrag::begin(GizmoMode::Rotate, {HandleKind::Ring, 1}, f, s.doc, s.node, s.camera, px(0.4, 0));
    ASSERT_TRUE(drag);
    // From +X to +Z about +Y is −90° (right hand: +Z turns to +X).
    const auto quarter = drag->update(s.camera, px(0, 0.4), {});
    ASSERT_TRUE(quarter);
    expectNear(quarter->rotation_deg, {0, -90, 0}, 1e-6);
    EXPECT_NEAR(drag->amount().y, -90.0, 1e-6);
    // Past 180° the angle goes on (−270°), not back to +90°.
    ASSERT_TRUE(drag->update(s.camera, px(-0.4, 0.001), {}));
    ASSERT_TRUE(drag->update(s.camera, px(0, -0.4), {}));
    EXPECT_NEAR(drag->amount().y, -270.0, 1e-6);
    // Snapped to 15°: 40° → 45°.
    auto again = GizmoDrag::begin(GizmoMode::Rotate, {HandleKind::Ring, 1}, f, s.doc, s.node, s.camera, px(0.4, 0));
    GizmoSnap snap;
    snap.enabled = true;
    const double a = -40.0 * M_PI / 180.0; // 40° the other way: from +X towards −Z
    const auto snapped = again->update(s.camera, px(0.3 * std::cos(a), 0.3 * std::sin(a)), snap);
    ASSERT_TRUE(snapped);
    EXPECT_NEAR(again->amount().y, 45.0, 1e-9);
    // The pointer exactly on the centre has no angle: keep the last.
    EXPECT_FALSE(again->update(s.camera, {320, 240}, snap));
}

TEST(Gizmo, RotateUnderATurnedParentTurnsAboutTheWorldAxis)
{
    Transform parent_t;
    parent_t.rotation_deg = {0, 0, 90};
    Scene s(parent_t);
    const NodeId child = test::addNode(s.doc, "child", s.node);
    const GizmoFrame f = gizmoFrame(s.doc, child, GizmoSpace::World, s.camera);
    auto drag = GizmoDrag::begin(GizmoMode::Rotate, {HandleKind::Ring, 1}, f, s.doc, child, s.camera, px(0.4, 0));
    ASSERT_TRUE(drag);
    const auto t = drag->update(s.camera, px(0, 0.4), {});
    ASSERT_TRUE(t);
    // World Y is the parent's +X (the parent is turned 90° about Z): −90° about world Y is −90°
    // about X in the parent's frame.
    expectNear(t->rotation_deg, {-90, 0, 0}, 1e-6);
}

TEST(Gizmo, EdgeOnRingFallsBackToTheScreenTangent)
{
    Scene s;
    const GizmoFrame f = s.frame();
    // The ring about X lies in the YZ plane, which holds the view ray: seen edge-on.
    auto drag = GizmoDrag::begin(GizmoMode::Rotate, {HandleKind::Ring, 0}, f, s.doc, s.node, s.camera, px(0, 0.4));
    ASSERT_TRUE(drag);
    const auto none = drag->update(s.camera, px(0, 0.4), {});
    ASSERT_TRUE(none);
    expectNear(none->rotation_deg, {0, 0, 0}, 1e-9);
    for (const glm::dvec2 p : {px(0, 0.2), px(0.3, 0.5), glm::dvec2(1e7, -1e7)}) {
        const auto t = drag->update(s.camera, p, {});
        ASSERT_TRUE(t);
        EXPECT_TRUE(finite(*t));
        EXPECT_NEAR(t->rotation_deg.y, 0.0, 1e-9); // about X only
        EXPECT_NEAR(t->rotation_deg.z, 0.0, 1e-9);
    }
}

TEST(Gizmo, ScaleAlongAnAxisUniformlyAndNeverToZero)
{
    Transform turned;
    turned.rotation_deg = {0, 0, 90}; // local X is world Y (end-on); local Y is world −X
    turned.scale = {1, 2, 1};
    Scene s(turned);
    const GizmoFrame f = s.frame(GizmoSpace::Local);
    // Local Y points screen-left: grab it 0.24 m out, pull to 0.4 m out: 1 + 0.16 / 0.4 = 1.4.
    auto drag = GizmoDrag::begin(GizmoMode::Scale, {HandleKind::Axis, 1}, f, s.doc, s.node, s.camera, px(-0.24, 0));
    ASSERT_TRUE(drag);
    const auto t = drag->update(s.camera, px(-0.4, 0), {});
    ASSERT_TRUE(t);
    expectNear(t->scale, {1, 2.8, 1}, 1e-9);
    expectNear(t->rotation_deg, turned.rotation_deg, 1e-12);
    GizmoSnap snap;
    snap.enabled = true;
    snap.scale_step = 0.25;
    expectNear(drag->update(s.camera, px(-0.4, 0), snap)->scale, {1, 3, 1}, 1e-9); // 1.4 → 1.5
    // Pulled through the centre and beyond: the factor stops at 0.01.
    expectNear(drag->update(s.camera, px(2.0, 0), {})->scale, {1, 0.02, 1}, 1e-12);

    auto uniform = GizmoDrag::begin(GizmoMode::Scale, {HandleKind::Centre, -1}, f, s.doc, s.node, s.camera, {320, 240});
    ASSERT_TRUE(uniform);
    expectNear(uniform->update(s.camera, {370, 240}, {})->scale, {1.5, 3, 1.5}, 1e-12); // 50 px right: × 1.5
    expectNear(uniform->update(s.camera, {320, 190}, {})->scale, {1.5, 3, 1.5}, 1e-12); // 50 px up: the same
    expectNear(uniform->update(s.camera, {0, 1000}, {})->scale, {0.01, 0.02, 0.01}, 1e-12);
}
