// A light pin's distance (LightPin::distance_m): a pinned distance places the light at
// panorama position + distance · direction exactly; a pin without one leaves the light
// directional; pinOf carries a placed light's distance; bad distances are refused naming the field.
#include <lumis/core/error.hpp>
#include <lumis/core/lights/light_pins.hpp>
#include "support/error_text.hpp"
#include "support/synthetic_panorama.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace {

using lumis::Light;
using lumis::LightEstimate;
using lumis::LightPin;
using lumis::LightPlacement;
using lumis::test::contains;
using lumis::test::directionFromDegrees;
using lumis::test::errorOf;

Light detectedAt(double azimuth_deg, double elevation_deg)
{
    Light l;
    l.id = 3;
    l.direction = directionFromDegrees(azimuth_deg, elevation_deg);
    l.azimuth_deg = azimuth_deg;
    l.elevation_deg = elevation_deg;
    l.irradiance = 2.0;
    l.angular_radius_deg = 1.9;
    return l;
}

LightPin pinAt(double azimuth_deg, double elevation_deg)
{
    LightPin pin;
    pin.match_azimuth_deg = pin.azimuth_deg = azimuth_deg;
    pin.match_elevation_deg = pin.elevation_deg = elevation_deg;
    pin.irradiance = 2.0;
    return pin;
}

TEST(LightPinDistance, PinnedDistanceGivesOriginPlusDistanceAlongTheDirection)
{
    const glm::dvec3 origin(0.3, 0.5, 0.15);
    LightEstimate e;
    e.lights = {detectedAt(-81.9, 39.1)};
    LightPin pin = pinAt(-82.0, 39.0);
    pin.distance_m = 1.82;
    lumis::applyLightPins(e, {pin}, origin);
    ASSERT_EQ(e.lights.size(), 1u);
    const Light& l = e.lights[0];
    EXPECT_EQ(l.id, 3);
    EXPECT_EQ(l.placement, LightPlacement::Pinned);
    EXPECT_EQ(l.distance_m, 1.82);
    EXPECT_EQ(l.position, origin + 1.82 * l.direction); // exactly the same arithmetic
    EXPECT_STREQ(lumis::toString(l.placement), "pinned");
}

TEST(LightPinDistance, PinWithoutDistanceIsDirectionalAndClearsAnOldPosition)
{
    LightEstimate e;
    Light placed = detectedAt(10.0, 50.0);
    placed.placement = LightPlacement::Mesh;
    placed.distance_m = 2.0;
    placed.position = glm::dvec3(1.0, 2.0, 3.0);
    e.lights = {placed};
    lumis::applyLightPins(e, {pinAt(12.0, 50.0)}); // the direction moved: the old position is void
    EXPECT_EQ(e.lights[0].placement, LightPlacement::None);
    EXPECT_EQ(e.lights[0].distance_m, 0.0);
    EXPECT_EQ(e.lights[0].position, glm::dvec3(0.0));
}

TEST(LightPinDistance, AddedPinWithDistanceIsPlaced)
{
    LightEstimate e; // nothing detected: the pin adds its light
    LightPin pin = pinAt(0.0, 90.0);
    pin.distance_m = 2.5;
    lumis::applyLightPins(e, {pin}, glm::dvec3(1.0, 1.0, 0.0));
    ASSERT_EQ(e.lights.size(), 1u);
    EXPECT_EQ(e.lights[0].placement, LightPlacement::Pinned);
    EXPECT_NEAR(e.lights[0].position.z, 2.5, 1e-12);
    EXPECT_NEAR(e.lights[0].position.x, 1.0, 1e-12);
}

TEST(LightPinDistance, PinOfCarriesAPlacedLightsDistance)
{
    Light l = detectedAt(20.0, 30.0);
    EXPECT_FALSE(lumis::pinOf(l).distance_m.has_value());
    l.placement = LightPlacement::Plane;
    l.distance_m = 2.75;
    const LightPin pin = lumis::pinOf(l);
    ASSERT_TRUE(pin.distance_m.has_value());
    EXPECT_EQ(*pin.distance_m, 2.75);
    EXPECT_NO_THROW(lumis::validate(pin));
}

TEST(LightPinDistance, BadDistancesAreRefusedNamingTheField)
{
    for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(), -1.0, 0.0,
                       lumis::kMaxLightDistance * 2.0}) {
        LightPin pin = pinAt(0.0, 45.0);
        pin.distance_m = bad;
        const std::string text = errorOf([&] { lumis::validate(pin, "$.settings.estimate.light_pins[0]"); });
        EXPECT_TRUE(contains(text, "$.settings.estimate.light_pins[0].distance_m")) << text;
    }
    LightPin ok = pinAt(0.0, 45.0);
    ok.distance_m = lumis::kMaxLightDistance;
    EXPECT_NO_THROW(lumis::validate(ok));
}

} // namespace
