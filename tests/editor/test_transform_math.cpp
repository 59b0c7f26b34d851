#include "editor_test_support.hpp"

#include <editor/core/transform_math.hpp>

#include <lumis/scene/view/scene_view.hpp>

#include <glm/geometric.hpp>
#include <glm/gtc/type_ptr.hpp>

using namespace lumis;
using namespace lumis::editor;
using lumis::test::expectNear;

namespace {

glm::dvec3 apply(const glm::dmat4& m, const glm::dvec3& p) { return glm::dvec3(m * glm::dvec4(p, 1.0)); }

} // namespace

TEST(TransformMath, RotationsFollowTheRightHandAboutXThenYThenZ)
{
    expectNear(rotationMatrix({90, 0, 0}) * glm::dvec3(0, 1, 0), {0, 0, 1});
    expectNear(rotationMatrix({0, 90, 0}) * glm::dvec3(0, 0, 1), {1, 0, 0});
    expectNear(rotationMatrix({0, 0, 90}) * glm::dvec3(1, 0, 0), {0, 1, 0});
    // X first, then Z: +Y → +Z (X turn) → stays +Z (Z turn).
    expectNear(rotationMatrix({90, 0, 90}) * glm::dvec3(0, 1, 0), {0, 0, 1});
    // +X stays under the X turn, then goes to +Y.
    expectNear(rotationMatrix({90, 0, 90}) * glm::dvec3(1, 0, 0), {0, 1, 0});
}

TEST(TransformMath, MatchesTheSceneViewsMatrices)
{
    // The graph's node matrix is the reference: picking and the gizmo must agree with what is drawn.
    SceneDocument doc = test::emptyDocument();
    Transform t;
    t.position = {0.3, -0.2, 1.5};
    t.rotation_deg = {20, -35, 110};
    t.scale = {0.5, 2.0, 1.25};
    const NodeId parent = test::addNode(doc, "parent", kNoNode, t);
    Transform u;
    u.position = {1, 2, 3};
    u.rotation_deg = {-5, 60, 10};
    const NodeId child = test::addNode(doc, "child", parent, u);
    SceneView view(doc);
    const glm::dmat4 from_graph = glm::make_mat4(view.transformOf(parent)->getMatrix().ptr());
    const glm::dmat4 ours = localMatrix(t);
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            EXPECT_NEAR(ours[c][r], from_graph[c][r], 1e-12) << c << "," << r;
    const glm::dmat4 child_graph = glm::make_mat4(view.transformOf(child)->getMatrix().ptr());
    expectNear(apply(worldMatrix(doc, child), {0.1, 0.2, 0.3}), apply(from_graph * child_graph, {0.1, 0.2, 0.3}), 1e-12);
    EXPECT_EQ(parentWorldMatrix(doc, child), worldMatrix(doc, parent));
    EXPECT_THROW(worldMatrix(doc, 77), lumis::Error);
}

TEST(TransformMath, EulerAnglesRoundTripIncludingGimbalLock)
{
    for (const glm::dvec3 angles : {glm::dvec3(10, 20, 30), glm::dvec3(-170, 45, 90), glm::dvec3(0, 89.9, 0),
                                    glm::dvec3(30, 90, 0), glm::dvec3(-40, -90, 0)}) {
        const glm::dvec3 back = eulerDegrees(rotationMatrix(angles));
        const glm::dmat3 a = rotationMatrix(angles), b = rotationMatrix(back);
        for (int c = 0; c < 3; ++c)
            expectNear(a[c], b[c], 1e-9);
        if (std::abs(angles.y) < 89.0)
            expectNear(back, angles, 1e-9);
    }
}

TEST(TransformMath, DecomposeInvertsLocalMatrix)
{
    Transform t;
    t.position = {-1, 0.5, 2};
    t.rotation_deg = {15, -25, 170};
    t.scale = {0.2, 3, 1};
    const Transform back = decompose(localMatrix(t));
    expectNear(back.position, t.position);
    expectNear(back.rotation_deg, t.rotation_deg, 1e-9);
    expectNear(back.scale, t.scale);
}

TEST(TransformMath, DecomposeOfAShearStaysFinite)
{
    // A turned child under an unevenly scaled parent: no exact Transform, but a usable one.
    Transform parent;
    parent.scale = {1, 4, 1};
    Transform child;
    child.rotation_deg = {0, 0, 45};
    const Transform t = decompose(localMatrix(parent) * localMatrix(child));
    for (int i = 0; i < 3; ++i) {
        EXPECT_TRUE(std::isfinite(t.rotation_deg[i]));
        EXPECT_GT(t.scale[i], 0.0);
    }
    // A degenerate (flattened) matrix still gives scales > 0.
    glm::dmat4 flat(1.0);
    flat[1] = glm::dvec4(0.0);
    const Transform f = decompose(flat);
    EXPECT_GT(f.scale.y, 0.0);
    EXPECT_TRUE(std::isfinite(f.rotation_deg.x));
}
