// Light pins (light_pins.hpp): the user's lights over the detector's. Replaced values in closed
// form, matching across the azimuth seam and at the poles, two pins near one light, suppression,
// promotion of a rejected candidate, the match radius, pinOf round trips and validate().
#include <lumis/core/error.hpp>
#include <lumis/core/lights/detail/light_properties.hpp>
#include <lumis/core/lights/light_pins.hpp>
#include "support/error_text.hpp"
#include "support/synthetic_panorama.hpp"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

namespace {

using lumis::Light;
using lumis::LightEstimate;
using lumis::LightPin;
using lumis::RejectionReason;
using lumis::test::angleBetweenDeg;
using lumis::test::contains;
using lumis::test::directionFromDegrees;
using lumis::test::errorOf;

constexpr double kPi = std::numbers::pi;
double rad(double deg) { return deg * kPi / 180.0; }

// A measured light as the detector fills it (completeLight), with a tracker id.
Light detected(double azimuth_deg, double elevation_deg, double irradiance, int id, double radius_deg = 1.0)
{
    Light l;
    l.id = id;
    l.direction = directionFromDegrees(azimuth_deg, elevation_deg);
    l.irradiance_rgb = glm::dvec3(irradiance);
    l.solid_angle_sr = 2.0 * kPi * (1.0 - std::cos(rad(radius_deg)));
    lumis::completeLight(l);
    return l;
}

LightPin pinAt(double match_az, double match_el, double az, double el, double irradiance = 1.0)
{
    LightPin p;
    p.match_azimuth_deg = match_az;
    p.match_elevation_deg = match_el;
    p.azimuth_deg = az;
    p.elevation_deg = el;
    p.irradiance = irradiance;
    return p;
}

LightPin suppressAt(double az, double el)
{
    LightPin p = pinAt(az, el, 0.0, 0.0);
    p.suppress = true;
    return p;
}

// Light has no operator==: the fields detection and pins set.
bool same(const Light& a, const Light& b)
{
    return a.id == b.id && a.direction == b.direction && a.color == b.color && a.irradiance_rgb == b.irradiance_rgb &&
           a.irradiance == b.irradiance && a.solid_angle_sr == b.solid_angle_sr && a.angular_radius_deg == b.angular_radius_deg &&
           a.shadow_softness == b.shadow_softness && a.intensity == b.intensity && a.saturated == b.saturated;
}

const Light* lightWithId(const LightEstimate& e, int id)
{
    for (const Light& l : e.lights)
        if (l.id == id)
            return &l;
    return nullptr;
}

TEST(LightPins, ReplacesTheMatchedLightsValuesInClosedFormAndKeepsItsId)
{
    LightEstimate e;
    e.total_irradiance = 4.0 * kPi * 0.5; // mean luminance 0.5
    e.lights = {detected(-100.0, 40.0, 1.0, 3), detected(30.0, 10.0, 0.5, 7)};
    LightPin pin = pinAt(30.0, 10.0, 32.0, 12.0, 5.0);
    pin.colour = {2.0, 1.0, 0.5};
    pin.angular_radius_deg = 3.0;
    lumis::applyLightPins(e, {pin});

    ASSERT_EQ(e.lights.size(), 2u);
    const Light& l = e.lights[0]; // now the strongest: first
    EXPECT_EQ(l.id, 7);
    EXPECT_EQ(e.lights[1].id, 3);
    const glm::dvec3 want(std::sin(rad(32.0)) * std::cos(rad(12.0)), std::cos(rad(32.0)) * std::cos(rad(12.0)), std::sin(rad(12.0)));
    EXPECT_LT(glm::length(l.direction - want), 1e-12);
    EXPECT_NEAR(l.azimuth_deg, 32.0, 1e-9);
    EXPECT_NEAR(l.elevation_deg, 12.0, 1e-9);
    EXPECT_EQ(l.color, glm::dvec3(1.0, 0.5, 0.25));
    const double colour_luminance = 0.2126 * 1.0 + 0.7152 * 0.5 + 0.0722 * 0.25;
    EXPECT_NEAR(l.irradiance_rgb.r, 5.0 / colour_luminance, 1e-6);
    EXPECT_NEAR(l.irradiance_rgb.g, 2.5 / colour_luminance, 1e-6);
    EXPECT_NEAR(l.irradiance_rgb.b, 1.25 / colour_luminance, 1e-6);
    EXPECT_NEAR(0.2126 * l.irradiance_rgb.r + 0.7152 * l.irradiance_rgb.g + 0.0722 * l.irradiance_rgb.b, 5.0, 1e-6);
    EXPECT_DOUBLE_EQ(l.irradiance, 5.0);
    EXPECT_DOUBLE_EQ(l.angular_radius_deg, 3.0);
    const double omega = 2.0 * kPi * (1.0 - std::cos(rad(3.0)));
    EXPECT_NEAR(l.solid_angle_sr, omega, 1e-15);
    EXPECT_NEAR(l.shadow_softness, std::tan(rad(3.0)) / std::tan(rad(15.0)), 1e-12); // docs/lights.md: a 3° lamp ≈ 0.2
    EXPECT_NEAR(l.intensity, 5.0 / omega, 1e-9);
    EXPECT_NEAR(l.relative_intensity, 5.0 / omega / 0.5, 1e-9);
    EXPECT_FALSE(l.saturated);
    // The other light is untouched.
    EXPECT_TRUE(same(e.lights[1], detected(-100.0, 40.0, 1.0, 3)));
}

TEST(LightPins, MatchAcrossTheAzimuthSeam)
{
    LightEstimate e;
    e.lights = {detected(179.5, 5.0, 1.0, 1), detected(170.0, 0.0, 2.0, 2)};
    // −179.5° is 1° from 179.5° across the seam (not 359°); 170° is 11° from −179° on the equator.
    lumis::applyLightPins(e, {pinAt(-179.5, 5.0, -179.0, 5.0, 3.0), pinAt(-179.0, 0.0, -178.0, 0.0, 0.5)});
    ASSERT_EQ(e.lights.size(), 3u);
    const Light* moved = lightWithId(e, 1);
    ASSERT_NE(moved, nullptr);
    EXPECT_NEAR(moved->azimuth_deg, -179.0, 1e-9);
    EXPECT_DOUBLE_EQ(moved->irradiance, 3.0);
    ASSERT_NE(lightWithId(e, 2), nullptr);
    EXPECT_TRUE(same(*lightWithId(e, 2), detected(170.0, 0.0, 2.0, 2))); // out of reach: kept
    const Light* added = lightWithId(e, 0);
    ASSERT_NE(added, nullptr);
    EXPECT_NEAR(added->azimuth_deg, -178.0, 1e-9);
    // A pin's azimuth of −180 is the seam itself, reported as +180 (the convention's (−180, 180]).
    LightEstimate seam;
    lumis::applyLightPins(seam, {pinAt(-180.0, 0.0, -180.0, 0.0)});
    ASSERT_EQ(seam.lights.size(), 1u);
    EXPECT_NEAR(seam.lights[0].azimuth_deg, 180.0, 1e-9);
    EXPECT_LT(glm::length(seam.lights[0].direction - glm::dvec3(0.0, -1.0, 0.0)), 1e-12);
}

TEST(LightPins, MatchAtThePolesWhateverTheAzimuth)
{
    LightEstimate e;
    e.lights = {detected(0.0, 90.0, 1.0, 1), detected(10.0, -89.5, 1.0, 2)};
    // 5° from the zenith at any azimuth; −89.5° at 170° away in azimuth is 1° from the other.
    lumis::applyLightPins(e, {pinAt(-123.0, 85.0, 45.0, 90.0, 2.0), pinAt(-160.0, -89.5, -160.0, -89.0, 3.0)});
    ASSERT_EQ(e.lights.size(), 2u);
    const Light* zenith = lightWithId(e, 1);
    const Light* nadir = lightWithId(e, 2);
    ASSERT_NE(zenith, nullptr);
    ASSERT_NE(nadir, nullptr);
    EXPECT_DOUBLE_EQ(zenith->irradiance, 2.0);
    EXPECT_LT(glm::length(zenith->direction - glm::dvec3(0.0, 0.0, 1.0)), 1e-12);
    EXPECT_NEAR(zenith->elevation_deg, 90.0, 1e-9);
    EXPECT_NEAR(zenith->azimuth_deg, 45.0, 1e-9); // cos 90° is not exactly 0: the pin's azimuth stays
    EXPECT_DOUBLE_EQ(nadir->irradiance, 3.0);
    EXPECT_NEAR(nadir->elevation_deg, -89.0, 1e-9);
}

TEST(LightPins, TwoPinsNearOneLightClaimItOnceTheSecondAddsALight)
{
    LightEstimate e;
    e.lights = {detected(0.0, 0.0, 1.0, 4)};
    lumis::applyLightPins(e, {pinAt(1.0, 0.0, 1.0, 0.0, 2.0), pinAt(-1.0, 0.0, -1.0, 0.0, 1.5)});
    ASSERT_EQ(e.lights.size(), 2u);
    EXPECT_EQ(e.lights[0].id, 4); // the first pin's
    EXPECT_DOUBLE_EQ(e.lights[0].irradiance, 2.0);
    EXPECT_EQ(e.lights[1].id, 0); // the second found the light taken: a new one
    EXPECT_NEAR(e.lights[1].azimuth_deg, -1.0, 1e-9);
}

TEST(LightPins, EachPinTakesTheNearestLightNotYetClaimed)
{
    LightEstimate e;
    e.lights = {detected(0.0, 0.0, 1.0, 1), detected(4.0, 0.0, 1.0, 2)};
    // The first pin is nearer light 2 (1°) than light 1 (3°); the second then gets light 1.
    lumis::applyLightPins(e, {pinAt(3.0, 0.0, 3.0, 0.0, 5.0), pinAt(3.5, 0.0, 3.5, 0.0, 4.0)});
    ASSERT_EQ(e.lights.size(), 2u);
    EXPECT_EQ(e.lights[0].id, 2);
    EXPECT_DOUBLE_EQ(e.lights[0].irradiance, 5.0);
    EXPECT_EQ(e.lights[1].id, 1);
    EXPECT_DOUBLE_EQ(e.lights[1].irradiance, 4.0);
}

TEST(LightPins, MatchReachesExactlyTheMatchAngle)
{
    const auto matches = [](double offset_deg) {
        LightEstimate e;
        e.lights = {detected(0.0, 0.0, 1.0, 9)};
        lumis::applyLightPins(e, {pinAt(offset_deg, 0.0, offset_deg, 0.0, 2.0)});
        return e.lights.size() == 1;
    };
    EXPECT_TRUE(matches(lumis::kLightPinMatchDeg - 1e-6));
    EXPECT_FALSE(matches(lumis::kLightPinMatchDeg + 1e-6));
}

TEST(LightPins, SuppressMovesTheLightToTheRejectedWithItsMeasurements)
{
    LightEstimate e;
    const Light reflection = detected(60.0, -30.0, 2.0, 5);
    e.lights = {reflection, detected(-20.0, 50.0, 1.0, 6)};
    e.rejected.push_back({detected(120.0, 0.0, 0.1, 0), RejectionReason::Glare, "soft edges"});
    lumis::applyLightPins(e, {suppressAt(61.0, -31.0)});
    ASSERT_EQ(e.lights.size(), 1u);
    EXPECT_EQ(e.lights[0].id, 6);
    ASSERT_EQ(e.rejected.size(), 2u);
    EXPECT_EQ(e.rejected[0].reason, RejectionReason::Glare);
    EXPECT_EQ(e.rejected[1].reason, RejectionReason::Suppressed);
    EXPECT_TRUE(same(e.rejected[1].light, reflection)); // as measured, not moved to the pin
    EXPECT_TRUE(contains(e.rejected[1].detail, "suppressed by the user")) << e.rejected[1].detail;
    EXPECT_STREQ(lumis::toString(RejectionReason::Suppressed), "suppressed");
}

TEST(LightPins, SuppressWithNothingDetectedChangesNothing)
{
    LightEstimate e;
    e.lights = {detected(0.0, 0.0, 1.0, 1)};
    e.rejected.push_back({detected(90.0, 0.0, 0.1, 0), RejectionReason::Weak, "weak"});
    const LightEstimate before = e;
    lumis::applyLightPins(e, {suppressAt(90.0, 0.0), suppressAt(-90.0, 0.0)});
    ASSERT_EQ(e.lights.size(), 1u);
    EXPECT_TRUE(same(e.lights[0], before.lights[0]));
    ASSERT_EQ(e.rejected.size(), 1u);
    EXPECT_EQ(e.rejected[0].reason, RejectionReason::Weak); // a candidate stays what the detector said
}

TEST(LightPins, ARejectedCandidateIsPromotedWithThePinsValues)
{
    LightEstimate e;
    e.lights = {detected(0.0, 0.0, 1.0, 1)};
    e.rejected.push_back({detected(60.0, -20.0, 0.01, 0), RejectionReason::Weak, "0.1% < 0.5%"});
    e.rejected.push_back({detected(-60.0, -20.0, 0.02, 0), RejectionReason::Glare, "soft"});
    LightPin pin = lumis::pinOf(e.rejected[0].light);
    pin.irradiance = 0.5;
    lumis::applyLightPins(e, {pin});
    ASSERT_EQ(e.lights.size(), 2u);
    EXPECT_NEAR(e.lights[1].azimuth_deg, 60.0, 1e-9);
    EXPECT_DOUBLE_EQ(e.lights[1].irradiance, 0.5);
    ASSERT_EQ(e.rejected.size(), 1u);
    EXPECT_EQ(e.rejected[0].reason, RejectionReason::Glare);
}

TEST(LightPins, PinOfALightGivesTheSameLightBack)
{
    Light l;
    l.id = 12;
    l.direction = directionFromDegrees(-135.0, 25.0);
    l.irradiance_rgb = {2.0, 1.0, 0.5};
    l.solid_angle_sr = 0.01;
    lumis::completeLight(l);
    l.intensity = l.irradiance / l.solid_angle_sr;
    LightEstimate e;
    e.lights = {l};
    lumis::applyLightPins(e, {lumis::pinOf(l)});
    ASSERT_EQ(e.lights.size(), 1u);
    const Light& p = e.lights[0];
    EXPECT_EQ(p.id, 12);
    EXPECT_LT(angleBetweenDeg(p.direction, l.direction), 1e-9);
    EXPECT_LT(glm::length(p.irradiance_rgb - l.irradiance_rgb), 1e-12);
    EXPECT_LT(glm::length(p.color - l.color), 1e-15);
    EXPECT_NEAR(p.angular_radius_deg, l.angular_radius_deg, 1e-12);
    EXPECT_NEAR(p.solid_angle_sr, l.solid_angle_sr, 1e-12);
    EXPECT_NEAR(p.shadow_softness, l.shadow_softness, 1e-12);
    EXPECT_NEAR(p.intensity, l.intensity, 1e-9);
}

TEST(LightPins, NoPinsLeaveTheEstimateAsItIs)
{
    LightEstimate e;
    e.lights = {detected(0.0, 0.0, 1.0, 1), detected(10.0, 0.0, 2.0, 2)}; // not sorted: left so
    e.rejected.push_back({detected(90.0, 0.0, 0.1, 0), RejectionReason::Weak, "weak"});
    const LightEstimate before = e;
    lumis::applyLightPins(e, {});
    ASSERT_EQ(e.lights.size(), 2u);
    EXPECT_TRUE(same(e.lights[0], before.lights[0]));
    EXPECT_TRUE(same(e.lights[1], before.lights[1]));
    EXPECT_EQ(e.rejected.size(), 1u);
}

TEST(LightPins, ValidateNamesTheFieldOutOfRange)
{
    EXPECT_NO_THROW(lumis::validate(LightPin{}));
    EXPECT_NO_THROW(lumis::validate(pinAt(-180.0, -90.0, 180.0, 90.0)));
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    struct Case {
        void (*spoil)(LightPin&, double);
        double value;
        const char* field;
    };
    const Case cases[] = {
        {[](LightPin& p, double v) { p.match_azimuth_deg = v; }, nan, "match_azimuth_deg"},
        {[](LightPin& p, double v) { p.match_azimuth_deg = v; }, 180.5, "match_azimuth_deg"},
        {[](LightPin& p, double v) { p.match_elevation_deg = v; }, nan, "match_elevation_deg"},
        {[](LightPin& p, double v) { p.match_elevation_deg = v; }, -90.5, "match_elevation_deg"},
        {[](LightPin& p, double v) { p.azimuth_deg = v; }, nan, "azimuth_deg"},
        {[](LightPin& p, double v) { p.azimuth_deg = v; }, -inf, "azimuth_deg"},
        {[](LightPin& p, double v) { p.elevation_deg = v; }, nan, "elevation_deg"},
        {[](LightPin& p, double v) { p.elevation_deg = v; }, 91.0, "elevation_deg"},
        {[](LightPin& p, double v) { p.colour.r = v; }, nan, "colour.r"},
        {[](LightPin& p, double v) { p.colour.g = v; }, -0.1, "colour.g"},
        {[](LightPin& p, double v) { p.colour.b = v; }, inf, "colour.b"},
        {[](LightPin& p, double v) { p.colour = glm::dvec3(v); }, 0.0, "colour"},
        {[](LightPin& p, double v) { p.irradiance = v; }, nan, "irradiance"},
        {[](LightPin& p, double v) { p.irradiance = v; }, -1.0, "irradiance"},
        {[](LightPin& p, double v) { p.irradiance = v; }, inf, "irradiance"},
        {[](LightPin& p, double v) { p.angular_radius_deg = v; }, nan, "angular_radius_deg"},
        {[](LightPin& p, double v) { p.angular_radius_deg = v; }, 0.0, "angular_radius_deg"},
        {[](LightPin& p, double v) { p.angular_radius_deg = v; }, 90.5, "angular_radius_deg"},
    };
    for (const Case& c : cases) {
        LightPin pin;
        c.spoil(pin, c.value);
        const std::string message = errorOf([&] { lumis::validate(pin, "settings.estimate.light_pins[2]"); });
        EXPECT_TRUE(contains(message, std::string("settings.estimate.light_pins[2].") + c.field)) << c.field << ": " << message;
    }
    // A suppressing pin's values are checked too: a file with NaN in it is refused either way.
    LightPin suppress = suppressAt(0.0, 0.0);
    suppress.irradiance = nan;
    EXPECT_THROW(lumis::validate(suppress), lumis::Error);
}

} // namespace
