// Light positions (light_placement.hpp): a ray from the panorama's position along each light's
// direction, against detected planes and the real-scene mesh. Closed-form distances for a ceiling
// and a triangle, the nearest of two hits, misses staying directional, a pin winning over a hit,
// the lamp-size and range limits, and the options' errors.
#include <lumis/core/error.hpp>
#include <lumis/core/lights/light_pins.hpp>
#include <lumis/core/pipeline/light_placement.hpp>
#include "support/error_text.hpp"
#include "support/synthetic_panorama.hpp"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <cmath>
#include <limits>
#include <numbers>

namespace {

using lumis::Light;
using lumis::LightEstimate;
using lumis::LightPlacement;
using lumis::LightPlacementOptions;
using lumis::Plane;
using lumis::PlaneRole;
using lumis::test::contains;
using lumis::test::directionFromDegrees;
using lumis::test::errorOf;

constexpr double kPi = std::numbers::pi;
const glm::dvec3 kPanorama(0.3, 0.5, 0.15); // the sample room's 360° camera

// A horizontal plane at `height`, a square of half-size `half` about (cx, cy), normal facing down.
Plane ceilingAt(double height, double half = 3.0, double cx = 0.0, double cy = 0.0)
{
    Plane p;
    p.normal = {0.0, 0.0, -1.0};
    p.offset = -height;
    p.centre = {cx, cy, height};
    p.orientation = glm::dmat3(glm::dvec3(1, 0, 0), glm::dvec3(0, -1, 0), p.normal); // X × Y = Z
    p.polygon = {{-half, -half}, {half, -half}, {half, half}, {-half, half}};
    for (const glm::dvec2& v : p.polygon)
        p.polygon_world.push_back(p.centre + v.x * p.orientation[0] + v.y * p.orientation[1]);
    p.role = PlaneRole::Ceiling;
    return p;
}

Light lightAt(double azimuth_deg, double elevation_deg, double angular_radius_deg = 1.89)
{
    Light l;
    l.id = 7;
    l.direction = directionFromDegrees(azimuth_deg, elevation_deg);
    l.azimuth_deg = azimuth_deg;
    l.elevation_deg = elevation_deg;
    l.angular_radius_deg = angular_radius_deg;
    l.irradiance = 1.0;
    return l;
}

LightEstimate estimateOf(const Light& light)
{
    LightEstimate e;
    e.lights = {light};
    return e;
}

// A large triangle in the plane x = wall_x, facing −X.
lumis::Mesh wallAt(double wall_x)
{
    lumis::Mesh m;
    m.vertices = {{wall_x, -50.0, -50.0}, {wall_x, 50.0, -50.0}, {wall_x, 0.0, 50.0}};
    m.triangles = {{0, 1, 2}};
    return m;
}

TEST(LightPlacement, CeilingPlaneGivesTheClosedFormDistance)
{
    LightEstimate e = estimateOf(lightAt(-50.0, 40.0));
    lumis::placeLights(e, kPanorama, {ceilingAt(2.6)}, nullptr);
    const Light& l = e.lights[0];
    const double expected = (2.6 - kPanorama.z) / std::sin(40.0 * kPi / 180.0);
    EXPECT_EQ(l.placement, LightPlacement::Plane);
    EXPECT_NEAR(l.distance_m, expected, 1e-12);
    EXPECT_NEAR(l.position.z, 2.6, 1e-12);
    EXPECT_NEAR(glm::length(l.position - (kPanorama + expected * l.direction)), 0.0, 1e-12);
    EXPECT_EQ(l.id, 7); // placement does not touch identity
    EXPECT_STREQ(lumis::toString(l.placement), "plane");
}

TEST(LightPlacement, MeshTriangleGivesTheClosedFormDistance)
{
    const lumis::Mesh wall = wallAt(-2.5);
    LightEstimate e = estimateOf(lightAt(-90.0, 20.0)); // azimuth −90° is −X
    lumis::placeLights(e, kPanorama, {}, &wall);
    const Light& l = e.lights[0];
    const double expected = (kPanorama.x + 2.5) / std::cos(20.0 * kPi / 180.0);
    EXPECT_EQ(l.placement, LightPlacement::Mesh);
    EXPECT_NEAR(l.distance_m, expected, 1e-9);
    EXPECT_NEAR(l.position.x, -2.5, 1e-9);
}

TEST(LightPlacement, NearestHitOfPlaneAndMeshWins)
{
    const lumis::Mesh wall = wallAt(-2.5);
    const Light light = lightAt(-90.0, 45.0);
    // The ceiling at 1.5 m is nearer than the wall along this ray (1.35/sin45 = 1.91 < 2.8/cos45 = 3.96).
    LightEstimate low = estimateOf(light);
    lumis::placeLights(low, kPanorama, {ceilingAt(1.5)}, &wall);
    EXPECT_EQ(low.lights[0].placement, LightPlacement::Plane);
    EXPECT_NEAR(low.lights[0].distance_m, 1.35 / std::sin(kPi / 4), 1e-12);
    // A ceiling at 10 m is farther: the wall is the hit.
    LightEstimate high = estimateOf(light);
    lumis::placeLights(high, kPanorama, {ceilingAt(10.0, 20.0)}, &wall);
    EXPECT_EQ(high.lights[0].placement, LightPlacement::Mesh);
    EXPECT_NEAR(high.lights[0].distance_m, 2.8 / std::cos(kPi / 4), 1e-9);
}

TEST(LightPlacement, MissStaysDirectional)
{
    // Below the horizon, a ceiling is never met; a small ceiling patch to one side is missed too.
    LightEstimate down = estimateOf(lightAt(30.0, -20.0));
    lumis::placeLights(down, kPanorama, {ceilingAt(2.6)}, nullptr);
    EXPECT_EQ(down.lights[0].placement, LightPlacement::None);
    EXPECT_EQ(down.lights[0].distance_m, 0.0);

    LightEstimate aside = estimateOf(lightAt(0.0, 60.0)); // towards +Y
    lumis::placeLights(aside, kPanorama, {ceilingAt(2.6, 0.5, -3.0, -3.0)}, nullptr);
    EXPECT_EQ(aside.lights[0].placement, LightPlacement::None);

    // A placement that finds nothing any more clears the old position.
    Light placed = lightAt(0.0, 60.0);
    placed.placement = LightPlacement::Mesh;
    placed.distance_m = 3.0;
    placed.position = glm::dvec3(9.0);
    LightEstimate stale = estimateOf(placed);
    lumis::placeLights(stale, kPanorama, {}, nullptr);
    EXPECT_EQ(stale.lights[0].placement, LightPlacement::None);
    EXPECT_EQ(stale.lights[0].distance_m, 0.0);
    EXPECT_EQ(stale.lights[0].position, glm::dvec3(0.0));
}

TEST(LightPlacement, PlanesOfOtherRolesAreNotLampSurfaces)
{
    Plane table = ceilingAt(2.6);
    table.role = PlaneRole::Table;
    LightEstimate e = estimateOf(lightAt(-50.0, 40.0));
    lumis::placeLights(e, kPanorama, {table}, nullptr);
    EXPECT_EQ(e.lights[0].placement, LightPlacement::None);

    LightPlacementOptions any;
    any.plane_roles = {PlaneRole::Table};
    lumis::placeLights(e, kPanorama, {table}, nullptr, any);
    EXPECT_EQ(e.lights[0].placement, LightPlacement::Plane);
}

TEST(LightPlacement, PinnedDistanceWinsOverAHit)
{
    const lumis::Mesh wall = wallAt(-2.5);
    LightEstimate e = estimateOf(lightAt(-90.0, 20.0));
    lumis::LightPin pin = lumis::pinOf(e.lights[0]);
    pin.irradiance = 1.0;
    pin.distance_m = 1.82;
    lumis::applyLightPins(e, {pin}, kPanorama);
    ASSERT_EQ(e.lights.size(), 1u); // the pin held the detected light
    lumis::placeLights(e, kPanorama, {ceilingAt(2.6)}, &wall);
    const Light& l = e.lights[0];
    EXPECT_EQ(l.placement, LightPlacement::Pinned);
    EXPECT_EQ(l.distance_m, 1.82);
    EXPECT_EQ(l.position, kPanorama + 1.82 * l.direction);
    EXPECT_EQ(l.id, 7);
}

TEST(LightPlacement, ImplausibleLampSizeIsRefused)
{
    // A 10° disc 2.45 / sin 40° = 3.81 m away is a 0.67 m radius lamp: more than the 0.5 m allowed.
    LightEstimate broad = estimateOf(lightAt(-50.0, 40.0, 10.0));
    lumis::placeLights(broad, kPanorama, {ceilingAt(2.6)}, nullptr);
    EXPECT_EQ(broad.lights[0].placement, LightPlacement::None);
    LightPlacementOptions unchecked;
    unchecked.max_lamp_radius_m = 0.0;
    lumis::placeLights(broad, kPanorama, {ceilingAt(2.6)}, nullptr, unchecked);
    EXPECT_EQ(broad.lights[0].placement, LightPlacement::Plane);
}

TEST(LightPlacement, HitsOutsideTheRangeAreIgnored)
{
    const Light up = lightAt(0.0, 90.0);
    // 0.1 m above the camera: nearer than min_distance_m.
    EXPECT_FALSE(lumis::castLightRay(kPanorama, up.direction, {ceilingAt(0.25)}, nullptr).has_value());
    // 30 m above: beyond max_distance_m.
    EXPECT_FALSE(lumis::castLightRay(kPanorama, up.direction, {ceilingAt(30.15)}, nullptr).has_value());
    LightPlacementOptions far;
    far.max_distance_m = 50.0;
    const auto hit = lumis::castLightRay(kPanorama, up.direction, {ceilingAt(30.15)}, nullptr, far);
    ASSERT_TRUE(hit.has_value());
    EXPECT_NEAR(hit->distance_m, 30.0, 1e-9);
}

TEST(LightPlacement, MalformedTrianglesAreSkipped)
{
    lumis::Mesh m = wallAt(-2.5);
    m.triangles.push_back({0, 1, 99});
    m.triangles.push_back({-1, 1, 2});
    const auto hit = lumis::castLightRay(kPanorama, lightAt(-90.0, 0.0).direction, {}, &m);
    ASSERT_TRUE(hit.has_value());
    EXPECT_NEAR(hit->distance_m, 2.8, 1e-9);
}

TEST(LightPlacement, OptionsAreValidatedNamingTheField)
{
    const double nan = std::numeric_limits<double>::quiet_NaN();
    LightPlacementOptions o;
    o.min_distance_m = -1.0;
    EXPECT_TRUE(contains(errorOf([&] { lumis::validate(o); }), "light placement.min_distance_m"));
    o = {};
    o.max_distance_m = 0.1; // below min
    EXPECT_TRUE(contains(errorOf([&] { lumis::validate(o); }), "light placement.max_distance_m"));
    o = {};
    o.max_distance_m = 5000.0;
    EXPECT_TRUE(contains(errorOf([&] { lumis::validate(o); }), "light placement.max_distance_m"));
    o = {};
    o.max_lamp_radius_m = nan;
    EXPECT_TRUE(contains(errorOf([&] { lumis::validate(o); }), "light placement.max_lamp_radius_m"));
    LightEstimate e = estimateOf(lightAt(0.0, 45.0));
    o = {};
    o.min_distance_m = nan;
    EXPECT_THROW(lumis::placeLights(e, kPanorama, {}, nullptr, o), lumis::Error);
}

} // namespace
