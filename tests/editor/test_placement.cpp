#include "editor_test_support.hpp"

#include <editor/core/placement.hpp>
#include <editor/core/transform_math.hpp>

#include <cmath>

using namespace lumis;
using namespace lumis::editor;

namespace {

// A horizontal table top at height z: a square of side `side` about (cx, cy).
TrackedPlane table(int id, double z, double cx, double cy, double side, bool with_polygon = true)
{
    TrackedPlane t;
    t.id = id;
    t.plane.normal = {0, 0, 1};
    t.plane.offset = z;
    t.plane.centre = {cx, cy, z};
    t.plane.extent = {side, side};
    if (with_polygon)
        t.plane.polygon = {{-side / 2, -side / 2}, {side / 2, -side / 2}, {side / 2, side / 2}, {-side / 2, side / 2}};
    return t;
}

Aabb boxAt(double x, double y, double bottom) { return Aabb{{x - 0.1, y - 0.1, bottom}, {x + 0.1, y + 0.1, bottom + 0.2}}; }

} // namespace

TEST(Placement, DropsOnTheFloorWithoutPlanes)
{
    const auto t = dropTarget(boxAt(0, 0, 1.3), 0.05, {});
    ASSERT_TRUE(t);
    EXPECT_DOUBLE_EQ(t->z, 0.05);
    EXPECT_EQ(t->plane_id, 0);
    EXPECT_EQ(t->label, "the floor");
}

TEST(Placement, DropsOnTheHighestPlaneBelowThatIsUnderIt)
{
    const std::vector<TrackedPlane> planes = {table(3, 0.7, 0, 0, 1.0), table(4, 0.4, 0, 0, 2.0), table(5, 0.9, 5, 5, 1.0)};
    // Above both tables at the origin: the higher one (the 0.9 one is elsewhere).
    auto t = dropTarget(boxAt(0.2, 0.1, 1.5), 0.0, planes);
    EXPECT_EQ(t->plane_id, 3);
    EXPECT_DOUBLE_EQ(t->z, 0.7);
    EXPECT_EQ(t->label, "plane 3");
    // Between the tables' heights: the lower one.
    t = dropTarget(boxAt(0.2, 0.1, 0.6), 0.0, planes);
    EXPECT_EQ(t->plane_id, 4);
    // Beside the small table, over the big one.
    t = dropTarget(boxAt(0.8, 0.0, 1.5), 0.0, planes);
    EXPECT_EQ(t->plane_id, 4);
    // Beside both: the floor.
    t = dropTarget(boxAt(2.0, 0.0, 1.5), 0.0, planes);
    EXPECT_EQ(t->plane_id, 0);
    // Resting on the table already (within the tolerance): stays on it.
    t = dropTarget(boxAt(0, 0, 0.7 - 1e-5), 0.0, planes);
    EXPECT_EQ(t->plane_id, 3);
    // The extent without a polygon counts too.
    t = dropTarget(boxAt(5.3, 5.3, 2.0), 0.0, {table(8, 0.9, 5, 5, 1.0, false)});
    EXPECT_EQ(t->plane_id, 8);
}

TEST(Placement, SunkenObjectsRiseToTheNearestPlane)
{
    const auto t = dropTarget(boxAt(0, 0, -0.5), 0.0, {table(3, 0.7, 0, 0, 1.0)});
    EXPECT_EQ(t->plane_id, 0);
    EXPECT_DOUBLE_EQ(t->z, 0.0);
}

TEST(Placement, WallsCeilingsAndSlopesAreNotFloors)
{
    TrackedPlane wall = table(6, 0, 0, 0, 10);
    wall.plane.normal = {1, 0, 0};
    TrackedPlane ceiling = table(7, -2.5, 0, 0, 10);
    ceiling.plane.normal = {0, 0, -1}; // z = 2.5 seen from below
    TrackedPlane slope = table(9, 0.5, 0, 0, 10);
    const double a = 20.0 * M_PI / 180.0;
    slope.plane.normal = {std::sin(a), 0, std::cos(a)};
    const auto t = dropTarget(boxAt(0, 0, 3.0), 0.0, {wall, ceiling, slope});
    EXPECT_EQ(t->plane_id, 0);
    // A slight tilt (5°) is horizontal enough; its height is read under the box's centre.
    TrackedPlane tilted = table(10, 0.5, 0, 0, 10);
    const double b = 5.0 * M_PI / 180.0;
    tilted.plane.normal = {std::sin(b), 0, std::cos(b)};
    tilted.plane.offset = 0.5 * std::cos(b); // through (0, 0, 0.5)
    const auto on = dropTarget(boxAt(1.0, 0, 3.0), 0.0, {tilted});
    EXPECT_EQ(on->plane_id, 10);
    EXPECT_NEAR(on->z, 0.5 - std::tan(b) * 1.0, 1e-12);
}

TEST(Placement, RaisedByMovesAlongWorldZThroughParents)
{
    SceneDocument doc = test::emptyDocument();
    Transform p;
    p.rotation_deg = {90, 0, 0}; // the parent's +Y is world +Z
    p.scale = glm::dvec3(2.0);
    const NodeId parent = test::addNode(doc, "parent", kNoNode, p);
    Transform c;
    c.position = {0.1, 0.2, 0.3};
    const NodeId child = test::addNode(doc, "child", parent, c);
    const glm::dvec3 before(worldMatrix(doc, child)[3]);
    const Transform t = raisedBy(doc, child, -0.5);
    EXPECT_NEAR(t.position.x, 0.1, 1e-12);
    EXPECT_NEAR(t.position.y, 0.2 - 0.25, 1e-12); // world −0.5 along Z = −0.25 along the parent's Y
    EXPECT_NEAR(t.position.z, 0.3, 1e-12);
    SetTransform move(child, t);
    doc.apply(move);
    const glm::dvec3 after(worldMatrix(doc, child)[3]);
    EXPECT_NEAR(after.z - before.z, -0.5, 1e-12);
    EXPECT_NEAR(after.x - before.x, 0.0, 1e-12);
    EXPECT_NEAR(after.y - before.y, 0.0, 1e-12);
}
