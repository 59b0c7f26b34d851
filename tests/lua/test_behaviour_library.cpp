// The shipped scripts (scripts/), each run through a BehaviourHost on a document built here; the
// document after N frames is checked against the closed form the script's header states.
#include "test_bind_support.hpp"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/trigonometric.hpp>

#include <cmath>

namespace {

using namespace lumis;
using lumis::test::downwardCamera;
using lumis::test::errorsOf;
using lumis::test::room;
using lumis::test::ScriptScene;

constexpr double kTolerance = 1e-9;

void expectNear(const glm::dvec3& actual, const glm::dvec3& expected, double tolerance = kTolerance)
{
    EXPECT_NEAR(actual.x, expected.x, tolerance);
    EXPECT_NEAR(actual.y, expected.y, tolerance);
    EXPECT_NEAR(actual.z, expected.z, tolerance);
}

void run(BehaviourHost& host, int frames, double dt)
{
    for (int k = 0; k < frames; ++k)
        host.update(dt);
    ASSERT_EQ(host.errors().size(), 0u) << errorsOf(host);
}

Transform at(glm::dvec3 position, glm::dvec3 rotation_deg = glm::dvec3(0.0))
{
    Transform t;
    t.position = position;
    t.rotation_deg = rotation_deg;
    return t;
}

TEST(ScriptLibrary, SpinTurnsAboutZAtItsSpeed)
{
    ScriptScene s;
    const std::string spin = s.copyShipped("spin.lua");
    const NodeId forward = s.add("forward", spin, {{"speed", 45.0}}, kNoNode, at({1, 2, 3}, {5, 0, 10}));
    const NodeId backward = s.add("backward", spin, {{"speed", -90.0}}, kNoNode, at({0, 0, 0}, {0, 0, 10}));
    const NodeId standard = s.add("default", spin);
    BehaviourHost host(s.doc);
    run(host, 30, 1.0 / 30.0);
    // (start + speed · t) mod 360, t = 1 s; the other axes and the position stay.
    EXPECT_NEAR(s.node(forward).transform.rotation_deg.z, 55.0, kTolerance);
    EXPECT_EQ(s.node(forward).transform.rotation_deg.x, 5.0);
    EXPECT_EQ(s.node(forward).transform.position, glm::dvec3(1, 2, 3));
    EXPECT_NEAR(s.node(backward).transform.rotation_deg.z, 280.0, kTolerance); // 10 − 90 wraps
    EXPECT_NEAR(s.node(standard).transform.rotation_deg.z, 45.0, kTolerance);  // the declared default
}

Light lightFrom(int id, double azimuth_deg, double elevation_deg, double irradiance)
{
    Light l;
    l.id = id;
    const double az = glm::radians(azimuth_deg), el = glm::radians(elevation_deg);
    l.direction = {std::sin(az) * std::cos(el), std::cos(az) * std::cos(el), std::sin(el)};
    l.azimuth_deg = azimuth_deg;
    l.elevation_deg = elevation_deg;
    l.irradiance = irradiance;
    return l;
}

// The node's front (+Y) in the world: R = Rz · Ry · Rx applied to (0, 1, 0).
glm::dvec3 front(const Transform& t)
{
    const glm::dvec3 r = glm::radians(t.rotation_deg);
    glm::dmat4 m(1.0);
    m = glm::rotate(m, r.z, glm::dvec3(0, 0, 1));
    m = glm::rotate(m, r.y, glm::dvec3(0, 1, 0));
    m = glm::rotate(m, r.x, glm::dvec3(1, 0, 0));
    return glm::dvec3(m * glm::dvec4(0, 1, 0, 0));
}

TEST(ScriptLibrary, FollowMainLightFacesTheStrongestLight)
{
    ScriptScene s;
    const NodeId shade = s.add("shade", s.copyShipped("follow_main_light.lua"));
    BehaviourHost host(s.doc);
    run(host, 2, 0.1); // no estimate: the node stays
    EXPECT_EQ(s.node(shade).transform.rotation_deg, glm::dvec3(0.0));
    LightEstimate e;
    e.lights = {lightFrom(4, 60, 30, 3.0), lightFrom(5, -120, 10, 1.0)}; // strongest first
    e.total_irradiance = 9;
    host.setEstimate(e);
    run(host, 1, 0.1);
    expectNear(s.node(shade).transform.rotation_deg, {30, 0, -60});
    expectNear(front(s.node(shade).transform), e.lights[0].direction);
    // The main light moves: the node follows on the next frame.
    e.lights[0] = lightFrom(4, 150, 45, 3.0);
    host.setEstimate(e);
    run(host, 1, 0.1);
    expectNear(front(s.node(shade).transform), e.lights[0].direction);
}

TEST(ScriptLibrary, FollowMainLightTurnsAtItsRate)
{
    ScriptScene s;
    const NodeId shade = s.add("shade", s.copyShipped("follow_main_light.lua"), {{"turn_rate", 90.0}});
    LightEstimate e;
    e.lights = {lightFrom(1, 60, 30, 1.0)};
    BehaviourHost host(s.doc);
    host.setEstimate(e);
    run(host, 2, 0.1); // 9° per frame on each axis
    expectNear(s.node(shade).transform.rotation_deg, {18, 0, -18});
    run(host, 2, 0.1);
    expectNear(s.node(shade).transform.rotation_deg, {30, 0, -36}); // x arrived at the elevation
    run(host, 3, 0.1);
    expectNear(s.node(shade).transform.rotation_deg, {30, 0, -60});
    run(host, 1, 0.1);
    expectNear(s.node(shade).transform.rotation_deg, {30, 0, -60}); // and stays
}

TEST(ScriptLibrary, LampWhenDarkSwitchesWithHysteresis)
{
    ScriptScene s;
    const NodeId lamp = s.add("lamp");
    VirtualLightComponent light;
    light.enabled = false;
    s.setLight(lamp, light);
    s.add("controller", s.copyShipped("lamp_when_dark.lua"),
          {{"lamp", NodeRef{lamp}}, {"threshold", 2.0}, {"hysteresis", 0.25}});
    BehaviourHost host(s.doc);
    run(host, 1, 0.1);
    EXPECT_FALSE(s.node(lamp).light->enabled); // before any estimate: as the scene has it
    // On below 2, off above 2 · 1.25 = 2.5, unchanged in between.
    const double totals[] = {5.0, 1.9, 2.2, 2.45, 2.6, 2.4, 1.0, 1.99};
    const bool expected[] = {false, true, true, true, false, false, true, true};
    for (int k = 0; k < 8; ++k) {
        LightEstimate e;
        e.total_irradiance = totals[k];
        host.setEstimate(e);
        run(host, 1, 0.1);
        EXPECT_EQ(s.node(lamp).light->enabled, expected[k]) << "total irradiance " << totals[k];
    }
}

TEST(ScriptLibrary, LampWhenDarkUsesItsOwnLightWithoutALampNode)
{
    ScriptScene s;
    const NodeId lamp = s.add("lamp", s.copyShipped("lamp_when_dark.lua"));
    VirtualLightComponent light;
    light.enabled = false;
    s.setLight(lamp, light);
    BehaviourHost host(s.doc);
    LightEstimate e;
    e.total_irradiance = 0.5; // below the default threshold 1
    host.setEstimate(e);
    run(host, 1, 0.1);
    EXPECT_TRUE(s.node(lamp).light->enabled);
}

TEST(ScriptLibrary, PlaceOnPlaneWhenThePlanesAreFound)
{
    ScriptScene s;
    const std::string place = s.copyShipped("place_on_plane.lua");
    const NodeId ball = s.add("ball", place, {{"height", 0.15}}, kNoNode, at({0.1, 0.2, 0.5}));
    const NodeId cup = s.add("cup", place, {}, kNoNode, at({1.5, 1.6, 1.0}));
    BehaviourHost host(s.doc);
    run(host, 2, 0.1);
    EXPECT_EQ(s.node(ball).transform.position, glm::dvec3(0.1, 0.2, 0.5)); // no plane yet
    host.setPlanes(room());
    run(host, 1, 0.1);
    // The projection on the nearest upward plane, `height` along its normal.
    expectNear(s.node(ball).transform.position, {0.1, 0.2, 0.15}); // the floor
    expectNear(s.node(cup).transform.position, {1.5, 1.6, 0.75});  // the table top
}

TEST(ScriptLibrary, PlaceOnPlaneOnceOrAgain)
{
    ScriptScene s;
    const std::string place = s.copyShipped("place_on_plane.lua");
    const NodeId again = s.add("again", place, {}, kNoNode, at({1.5, 1.5, 0.9}));
    const NodeId once = s.add("once", place, {{"once", true}}, kNoNode, at({1.5, 1.5, 0.9}));
    BehaviourHost host(s.doc);
    std::vector<TrackedPlane> planes = room();
    host.setPlanes({planes[0]}); // the floor first
    run(host, 1, 0.1);
    expectNear(s.node(again).transform.position, {1.5, 1.5, 0.0});
    expectNear(s.node(once).transform.position, {1.5, 1.5, 0.0});
    // Lift both; then the table is found: only `again` moves (onto the table, now nearest).
    for (const NodeId id : {again, once}) {
        SetTransform lift(id, at({1.5, 1.5, 0.9}));
        s.doc.apply(lift);
    }
    host.setPlanes(planes);
    run(host, 1, 0.1);
    expectNear(s.node(again).transform.position, {1.5, 1.5, 0.75});
    expectNear(s.node(once).transform.position, {1.5, 1.5, 0.9});
}

TEST(ScriptLibrary, OrbitCirclesItsCentreFacingIt)
{
    ScriptScene s;
    const NodeId centre = s.add("centre", std::nullopt, {}, kNoNode, at({1, 2, 0.5}));
    const NodeId moon = s.add("moon", s.copyShipped("orbit.lua"),
                              {{"centre", NodeRef{centre}}, {"radius", 2.0}, {"speed", 30.0}, {"height", 0.5}});
    BehaviourHost host(s.doc);
    run(host, 9, 0.5); // a = 30 · 4.5 = 135°
    const double a = glm::radians(135.0);
    const Transform& t = s.node(moon).transform;
    expectNear(t.position, {1 + 2 * std::cos(a), 2 + 2 * std::sin(a), 1.0});
    EXPECT_NEAR(t.rotation_deg.z, 225.0, kTolerance);
    // Its front points at the centre, level with it at `height` above.
    const glm::dvec3 towards = glm::normalize(glm::dvec3(1, 2, 1.0) - t.position);
    expectNear(front(t), towards);
}

TEST(ScriptLibrary, OrbitAroundItsStartAndAcrossAReload)
{
    ScriptScene s;
    const std::string orbit = s.copyShipped("orbit.lua");
    const NodeId moon = s.add("moon", orbit, {{"radius", 1.0}, {"speed", -90.0}, {"start_angle", 90.0}}, kNoNode,
                              at({3, 0, 0}));
    BehaviourHost host(s.doc);
    run(host, 1, 0.5); // a = 90 − 45 = 45°
    expectNear(s.node(moon).transform.position, {3 + std::cos(glm::radians(45.0)), std::sin(glm::radians(45.0)), 0});
    // A reload (the same text) keeps the angle: the orbit goes on from where it was.
    s.copyShipped("orbit.lua");
    std::filesystem::last_write_time(s.dir.path() / orbit,
                                     std::filesystem::last_write_time(s.dir.path() / orbit) + std::chrono::seconds(5));
    run(host, 1, 0.5); // a = 0°
    expectNear(s.node(moon).transform.position, {4, 0, 0});
    EXPECT_EQ(host.lastStats().reloaded, 1);
}

TEST(ScriptLibrary, DragOnPlaneFollowsThePointer)
{
    ScriptScene s;
    SceneSettings settings = s.doc.settings();
    settings.camera = downwardCamera(); // above (0.5, −0.25, 3), looking down, f = 500
    SetSettings command(settings);
    s.doc.apply(command);
    // The ball stands where pixel (419.5, 139.5) sees the floor, 0.15 above it.
    const NodeId ball = s.add("ball", s.copyShipped("drag_on_plane.lua"), {}, kNoNode, at({1.1, 0.35, 0.15}));
    BehaviourHost host(s.doc);
    host.setPlanes(room());
    run(host, 1, 0.1);
    host.postEvent(BehaviourEvent::pointerEvent(PointerKind::Down, 419.5, 139.5));
    host.postEvent(BehaviourEvent::pointerEvent(PointerKind::Move, 219.5, 339.5));
    run(host, 1, 0.1);
    // Pixel (219.5, 339.5): direction (−0.2, −0.2, −1) from the camera, the floor at (−0.1, −0.85).
    expectNear(s.node(ball).transform.position, {-0.1, -0.85, 0.15});
    host.postEvent(BehaviourEvent::pointerEvent(PointerKind::Up, 219.5, 339.5));
    host.postEvent(BehaviourEvent::pointerEvent(PointerKind::Move, 419.5, 139.5));
    run(host, 1, 0.1);
    expectNear(s.node(ball).transform.position, {-0.1, -0.85, 0.15}); // released: it stays
    // A press far from the ball (pixel (19.5, 19.5) sees the floor at (−1.3, 1.07)) grabs nothing.
    host.postEvent(BehaviourEvent::pointerEvent(PointerKind::Down, 19.5, 19.5));
    host.postEvent(BehaviourEvent::pointerEvent(PointerKind::Move, 419.5, 139.5));
    // Another button is not this script's.
    host.postEvent(BehaviourEvent::pointerEvent(PointerKind::Down, 219.5, 339.5, 2));
    host.postEvent(BehaviourEvent::pointerEvent(PointerKind::Move, 419.5, 139.5, 2));
    run(host, 1, 0.1);
    expectNear(s.node(ball).transform.position, {-0.1, -0.85, 0.15});
}

} // namespace
