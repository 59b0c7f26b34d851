#include "editor_test_support.hpp"

#include <editor/core/placement.hpp>
#include <editor/core/transform_math.hpp>

#include <cmath>

using namespace lumis;
using namespace lumis::editor;

namespace {

// A horizontal plane at height z: a square of side `side` about (cx, cy), turned by `turn_deg`
// about Z, with the given role.
TrackedPlane table(int id, double z, double cx, double cy, double side, bool with_polygon = true, double turn_deg = 0,
                   PlaneRole role = PlaneRole::Table)
{
    TrackedPlane t;
    t.id = id;
    t.plane.normal = {0, 0, 1};
    t.plane.offset = z;
    t.plane.centre = {cx, cy, z};
    const double a = turn_deg * M_PI / 180.0;
    t.plane.orientation = glm::dmat3(glm::dvec3(std::cos(a), std::sin(a), 0), glm::dvec3(-std::sin(a), std::cos(a), 0),
                                     glm::dvec3(0, 0, 1));
    t.plane.extent = {side, side};
    t.plane.role = role;
    if (with_polygon)
        t.plane.polygon = {{-side / 2, -side / 2}, {side / 2, -side / 2}, {side / 2, side / 2}, {-side / 2, side / 2}};
    return t;
}

// The 6 m floor at z = 0 as scenePlanes gives it (plane 1).
TrackedPlane floor6() { return table(1, 0.0, 0, 0, 6.0, true, 0, PlaneRole::Floor); }

Aabb boxAt(double x, double y, double bottom) { return Aabb{{x - 0.1, y - 0.1, bottom}, {x + 0.1, y + 0.1, bottom + 0.2}}; }

} // namespace

TEST(Placement, DropsOnTheFloorWithoutOtherPlanes)
{
    const auto t = dropTarget(boxAt(0, 0, 1.3), {floor6()});
    ASSERT_TRUE(t);
    EXPECT_DOUBLE_EQ(t->dz, -1.3);
    EXPECT_DOUBLE_EQ(t->z, 0.0);
    EXPECT_EQ(t->plane_id, 1);
    EXPECT_EQ(t->label, "the floor (plane 1)");
    EXPECT_TRUE(t->under);
    EXPECT_FALSE(dropTarget(boxAt(0, 0, 1.3), {}));
}

TEST(Placement, ABoxOverATableLandsOnItBesideItOnTheFloor)
{
    // The sample room's table: 0.75 m high at (−2, 1.6), turned by 10°, here a 1 m square.
    const std::vector<TrackedPlane> planes = {floor6(), table(3, 0.75, -2.0, 1.6, 1.0, true, 10)};
    auto t = dropTarget(boxAt(-2.3, 1.5, 1.3), planes);
    ASSERT_TRUE(t);
    EXPECT_EQ(t->plane_id, 3);
    EXPECT_EQ(t->label, "a table (plane 3)");
    EXPECT_NEAR(t->dz, 0.75 - 1.3, 1e-12);
    // 0.6 m from its centre along y (0.59 m along its turned y): beside the 1 m square.
    t = dropTarget(boxAt(-2.0, 2.2, 1.3), planes);
    EXPECT_EQ(t->plane_id, 1);
    EXPECT_NEAR(t->dz, -1.3, 1e-12);
    // Below the table top (under it): the floor.
    t = dropTarget(boxAt(-2.0, 1.6, 0.3), planes);
    EXPECT_EQ(t->plane_id, 1);
    EXPECT_NEAR(t->dz, -0.3, 1e-12);
}

TEST(Placement, DropsOnTheFirstPlaneItMeetsGoingDown)
{
    const std::vector<TrackedPlane> planes = {floor6(), table(3, 0.7, 0, 0, 1.0), table(4, 0.4, 0, 0, 2.0), table(5, 0.9, 5, 5, 1.0)};
    // Above both tables at the origin: the higher one (the 0.9 one is elsewhere).
    auto t = dropTarget(boxAt(0.2, 0.1, 1.5), planes);
    EXPECT_EQ(t->plane_id, 3);
    EXPECT_NEAR(t->dz, -0.8, 1e-12);
    // Between the tables' heights: the lower one.
    t = dropTarget(boxAt(0.2, 0.1, 0.6), planes);
    EXPECT_EQ(t->plane_id, 4);
    // Beside the small table, over the big one.
    t = dropTarget(boxAt(0.8, 0.0, 1.5), planes);
    EXPECT_EQ(t->plane_id, 4);
    // Resting on the table already (within the tolerance): stays on it.
    t = dropTarget(boxAt(0, 0, 0.7 - 1e-5), planes);
    EXPECT_EQ(t->plane_id, 3);
    EXPECT_NEAR(t->dz, 1e-5, 1e-12);
    // The extent without a polygon counts too.
    t = dropTarget(boxAt(5.3, 5.3, 2.0), {floor6(), table(8, 0.9, 5, 5, 1.0, false)});
    EXPECT_EQ(t->plane_id, 8);
}

TEST(Placement, ATiltedPlaneTakesTheBoxAtItsLowestCorner)
{
    // 8° about Y, through (0, 0, 0.5): n = (sin b, 0, cos b), n·x = 0.5 cos b.
    TrackedPlane tilted = table(10, 0.5, 0, 0, 10);
    const double b = 8.0 * M_PI / 180.0;
    tilted.plane.normal = {std::sin(b), 0, std::cos(b)};
    tilted.plane.offset = 0.5 * std::cos(b);
    const Aabb box = boxAt(1.0, 0, 3.0);
    const auto t = dropTarget(box, {floor6(), tilted});
    ASSERT_TRUE(t);
    EXPECT_EQ(t->plane_id, 10);
    // The corner at x = 0.9 (the low side of the box w.r.t. the plane) lands on it.
    EXPECT_NEAR(t->dz, 0.5 - std::tan(b) * 0.9 - 3.0, 1e-12);
    EXPECT_NEAR(t->z, 0.5 - std::tan(b) * 1.0, 1e-12); // the plane under the footprint centre
    // After the move no corner is below the plane and one is on it.
    double lowest = 1e9;
    for (double x : {box.min.x, box.max.x}) // (the plane does not depend on y)
        lowest = std::min(lowest, std::sin(b) * x + std::cos(b) * (box.min.z + t->dz) - tilted.plane.offset);
    EXPECT_NEAR(lowest, 0.0, 1e-12);
}

TEST(Placement, WallsCeilingsAndSteepSlopesAreNotFloors)
{
    TrackedPlane wall = table(6, 0, 0, 0, 10);
    wall.plane.normal = {1, 0, 0};
    TrackedPlane ceiling = table(7, -2.5, 0, 0, 10);
    ceiling.plane.normal = {0, 0, -1}; // z = 2.5 seen from below
    TrackedPlane slope = table(9, 0.5, 0, 0, 10);
    const double a = 20.0 * M_PI / 180.0;
    slope.plane.normal = {std::sin(a), 0, std::cos(a)};
    const auto t = dropTarget(boxAt(0, 0, 2.0), {floor6(), wall, ceiling, slope});
    EXPECT_EQ(t->plane_id, 1);
}

TEST(Placement, WithNothingUnderItTheNearestPlaneByDistance)
{
    // Off the 6 m floor (its edge at x = 3), near a table at x = 3.5 … 4.5.
    const std::vector<TrackedPlane> planes = {floor6(), table(3, 0.75, 4.0, 0, 1.0)};
    auto t = dropTarget(boxAt(5.0, 0, 1.0), planes);
    ASSERT_TRUE(t);
    EXPECT_FALSE(t->under);
    EXPECT_EQ(t->plane_id, 3); // 1.03 m from the table's edge, 2.24 m from the floor's
    EXPECT_NEAR(t->dz, -0.25, 1e-12);
    t = dropTarget(boxAt(-4.0, 0, 1.0), planes); // the floor's edge is nearer
    EXPECT_EQ(t->plane_id, 1);
    EXPECT_FALSE(t->under);
    // Sunk below every plane: it rises to the nearest (the floor 0.5 m above, not the table).
    t = dropTarget(boxAt(0, 0, -0.5), {floor6(), table(3, 0.7, 0, 0, 1.0)});
    EXPECT_EQ(t->plane_id, 1);
    EXPECT_FALSE(t->under);
    EXPECT_NEAR(t->dz, 0.5, 1e-12);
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
