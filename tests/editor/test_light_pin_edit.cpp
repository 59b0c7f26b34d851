// The light panel's edits (light_pin_edit.hpp): detection parameters clamped to the sliders'
// ranges and reset to the default, a drag as one undo step, pin / promote / suppress / unpin /
// edit as SetSettings commands, the pin that holds a light, and clicking a light on the 360° view.
#include "editor_test_support.hpp"

#include <editor/core/light_pin_edit.hpp>

#include <lumis/core/lights/detect_incident_lights.hpp>
#include <lumis/core/sphere/equirect.hpp>
#include <support/error_text.hpp>

#include <limits>

using namespace lumis;
using namespace lumis::editor;
using test::contains;
using test::errorOf;

namespace {

Light lightAt(double azimuth_deg, double elevation_deg, double irradiance, double radius_deg = 1.0)
{
    Light l;
    l.direction = equirect::directionFromAngles(equirect::radians(azimuth_deg), equirect::radians(elevation_deg));
    l.azimuth_deg = azimuth_deg;
    l.elevation_deg = elevation_deg;
    l.irradiance = irradiance;
    l.irradiance_rgb = glm::dvec3(irradiance);
    l.angular_radius_deg = radius_deg;
    return l;
}

struct Fixture {
    SceneDocument doc = test::emptyDocument();
    CommandStack stack{doc};
    LightPinEdit edit{stack, doc};
    const EstimateSettings& estimate() const { return doc.settings().estimate; }
};

TEST(LightPinEdit, DetectionParametersAreClampedToTheSlidersAndResetToTheDefault)
{
    Fixture f;
    EXPECT_DOUBLE_EQ(effectiveDetectionRatio(f.estimate()), LightDetectionOptions{}.detection_ratio);
    EXPECT_DOUBLE_EQ(effectiveMinPowerFraction(f.estimate()), LightDetectionOptions{}.min_power_fraction);
    EXPECT_EQ(effectiveDetectionWidth(f.estimate()), LightDetectionOptions{}.working_width);

    f.edit.setDetectionRatio(500.0);
    EXPECT_EQ(f.estimate().detection_ratio, kDetectionRatioSliderMax);
    f.edit.setDetectionRatio(1.01);
    EXPECT_EQ(f.estimate().detection_ratio, kDetectionRatioSliderMin);
    f.edit.setDetectionRatio(std::nullopt);
    EXPECT_FALSE(f.estimate().detection_ratio.has_value());

    f.edit.setMinPowerFraction(0.5);
    EXPECT_EQ(f.estimate().min_power_fraction, kMinPowerFractionSliderMax);
    f.edit.setMinPowerFraction(-1.0);
    EXPECT_EQ(f.estimate().min_power_fraction, 0.0);
    EXPECT_DOUBLE_EQ(effectiveMinPowerFraction(f.estimate()), 0.0);

    f.edit.setDetectionWidth(10);
    EXPECT_EQ(f.estimate().detection_width, kDetectionWidthSliderMin);
    f.edit.setDetectionWidth(5000);
    EXPECT_EQ(f.estimate().detection_width, kDetectionWidthSliderMax);
    f.edit.setDetectionWidth(kFullResolutionDetectionWidth);
    EXPECT_EQ(f.estimate().detection_width, kFullResolutionDetectionWidth);
    f.edit.setDetectionWidth(0);
    EXPECT_EQ(f.estimate().detection_width, 0);

    const std::string message = errorOf([&] { f.edit.setDetectionRatio(std::numeric_limits<double>::quiet_NaN()); });
    EXPECT_TRUE(contains(message, "detection threshold")) << message;
}

TEST(LightPinEdit, ASliderDragIsOneUndoStep)
{
    Fixture f;
    f.edit.beginEdit();
    for (int step = 0; step <= 50; ++step)
        f.edit.setDetectionRatio(2.0 + step);
    f.edit.endEdit();
    EXPECT_EQ(f.estimate().detection_ratio, 52.0);
    EXPECT_EQ(f.stack.size(), 1u);
    f.stack.undo();
    EXPECT_FALSE(f.estimate().detection_ratio.has_value());
    f.stack.redo();
    EXPECT_EQ(f.estimate().detection_ratio, 52.0);
    // Outside a drag each change is its own step.
    f.edit.setMinPowerFraction(0.01);
    f.edit.setMinPowerFraction(0.02);
    EXPECT_EQ(f.stack.size(), 3u);
}

TEST(LightPinEdit, PinHoldsTheLightWithItsValuesAndFindsItAgain)
{
    Fixture f;
    const Light lamp = lightAt(-135.0, 30.0, 2.5, 3.0);
    const std::size_t index = f.edit.pin(lamp);
    ASSERT_EQ(f.estimate().light_pins.size(), 1u);
    const LightPin& pin = f.estimate().light_pins[index];
    EXPECT_FALSE(pin.suppress);
    EXPECT_DOUBLE_EQ(pin.match_azimuth_deg, -135.0);
    EXPECT_DOUBLE_EQ(pin.irradiance, 2.5);
    EXPECT_DOUBLE_EQ(pin.angular_radius_deg, 3.0);

    // The estimate with the pin applied: the panel finds which pin holds the light.
    LightEstimate estimate;
    estimate.lights = {lightAt(10.0, 0.0, 1.0), lamp};
    applyLightPins(estimate, f.estimate().light_pins);
    ASSERT_EQ(estimate.lights.size(), 2u);
    EXPECT_EQ(pinHolding(f.estimate().light_pins, estimate.lights[0]), index); // strongest first
    EXPECT_FALSE(pinHolding(f.estimate().light_pins, estimate.lights[1]).has_value());
    EXPECT_EQ(f.edit.pin(estimate.lights[0]), index); // pinned already: nothing new
    EXPECT_EQ(f.stack.size(), 1u);

    // Moved and recoloured: the match direction stays where the detector saw the light.
    LightPin values = pin;
    values.azimuth_deg = -120.0;
    values.colour = {1.0, 0.5, 0.2};
    values.match_azimuth_deg = 99.0; // ignored: an edit does not move the match
    f.edit.setPinValues(index, values);
    EXPECT_DOUBLE_EQ(f.estimate().light_pins[index].azimuth_deg, -120.0);
    EXPECT_DOUBLE_EQ(f.estimate().light_pins[index].match_azimuth_deg, -135.0);
    estimate.lights = {lightAt(10.0, 0.0, 1.0), lamp};
    applyLightPins(estimate, f.estimate().light_pins);
    EXPECT_NEAR(estimate.lights[0].azimuth_deg, -120.0, 1e-9);
    EXPECT_EQ(pinHolding(f.estimate().light_pins, estimate.lights[0]), index);

    values.irradiance = -1.0;
    const std::string message = errorOf([&] { f.edit.setPinValues(index, values); });
    EXPECT_TRUE(contains(message, "light pin 0.irradiance")) << message;
    EXPECT_DOUBLE_EQ(f.estimate().light_pins[index].irradiance, 2.5); // refused: unchanged

    f.edit.unpin(index);
    EXPECT_TRUE(f.estimate().light_pins.empty());
    f.stack.undo();
    EXPECT_EQ(f.estimate().light_pins.size(), 1u);
    EXPECT_TRUE(contains(errorOf([&] { f.edit.unpin(3); }), "no light pin 3"));
}

TEST(LightPinEdit, SuppressAndPromoteAreUndoablePins)
{
    Fixture f;
    const Light reflection = lightAt(60.0, -40.0, 0.8);
    f.edit.suppress(reflection);
    ASSERT_EQ(f.estimate().light_pins.size(), 1u);
    EXPECT_TRUE(f.estimate().light_pins[0].suppress);

    LightEstimate estimate;
    estimate.lights = {reflection};
    estimate.rejected.push_back({lightAt(-20.0, 10.0, 0.01), RejectionReason::Weak, "weak"});
    applyLightPins(estimate, f.estimate().light_pins);
    EXPECT_TRUE(estimate.lights.empty());
    ASSERT_EQ(estimate.rejected.size(), 2u);
    EXPECT_EQ(pinSuppressing(f.estimate().light_pins, estimate.rejected[1]), 0u);
    EXPECT_FALSE(pinSuppressing(f.estimate().light_pins, estimate.rejected[0]).has_value()); // the detector's own

    const std::size_t promoted = f.edit.promote(estimate.rejected[0]);
    EXPECT_EQ(promoted, 1u);
    estimate.lights = {reflection};
    estimate.rejected = {{lightAt(-20.0, 10.0, 0.01), RejectionReason::Weak, "weak"}};
    applyLightPins(estimate, f.estimate().light_pins);
    ASSERT_EQ(estimate.lights.size(), 1u);
    EXPECT_NEAR(estimate.lights[0].azimuth_deg, -20.0, 1e-9);
    EXPECT_EQ(estimate.rejected.size(), 1u);
    EXPECT_EQ(estimate.rejected[0].reason, RejectionReason::Suppressed);

    f.stack.undo();
    f.stack.undo();
    EXPECT_TRUE(f.estimate().light_pins.empty());
}

TEST(LightPinEdit, AClickOnTheViewFindsTheLightUnderItAcrossTheSeam)
{
    LightEstimate estimate;
    estimate.lights = {lightAt(0.0, 0.0, 1.0, 1.0), lightAt(179.0, 45.0, 1.0, 1.0), lightAt(90.0, -30.0, 1.0, 20.0)};
    const double w = 720.0, h = 360.0; // 2 px per degree
    EXPECT_EQ(lightAtViewPoint(estimate, 360.0 + 3.0, 180.0, w, h, 6.0), 0u);
    EXPECT_FALSE(lightAtViewPoint(estimate, 360.0 + 8.0, 180.0, w, h, 6.0).has_value());
    // 179° is at x = 718; a click at x = 1 (−179.5°) is 3 px away across the seam.
    EXPECT_EQ(lightAtViewPoint(estimate, 1.0, 90.0, w, h, 6.0), 1u);
    // A large light is hit anywhere on its disc (20° = 40 px).
    EXPECT_EQ(lightAtViewPoint(estimate, 540.0 + 35.0, 240.0, w, h, 6.0), 2u);
    EXPECT_FALSE(lightAtViewPoint(LightEstimate{}, 0.0, 0.0, w, h, 6.0).has_value());
}

} // namespace
