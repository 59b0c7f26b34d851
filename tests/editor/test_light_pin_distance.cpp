// The light panel's distance field (LightPinEdit::setPinDistance): a typed distance places the
// pinned light (one SetSettings, undone and redone like the other pin edits), 0 or none takes it
// away, a bad value is refused with a message naming the pin and distance_m and leaves the
// document as it was, and pinning a placed light keeps its distance.
#include "editor_test_support.hpp"

#include <editor/core/light_pin_edit.hpp>

#include <lumis/core/sphere/equirect.hpp>
#include <support/error_text.hpp>

#include <limits>

using namespace lumis;
using namespace lumis::editor;
using test::contains;
using test::errorOf;

namespace {

Light lampAt(double azimuth_deg, double elevation_deg)
{
    Light l;
    l.direction = equirect::directionFromAngles(equirect::radians(azimuth_deg), equirect::radians(elevation_deg));
    l.azimuth_deg = azimuth_deg;
    l.elevation_deg = elevation_deg;
    l.irradiance = 0.95;
    l.irradiance_rgb = glm::dvec3(0.95);
    l.angular_radius_deg = 1.89;
    return l;
}

struct Fixture {
    SceneDocument doc = test::emptyDocument();
    CommandStack stack{doc};
    LightPinEdit edit{stack, doc};
    const std::vector<LightPin>& pins() const { return doc.settings().estimate.light_pins; }
};

TEST(LightPinDistance, ATypedDistanceIsOneUndoableStep)
{
    Fixture f;
    const std::size_t pin = f.edit.pin(lampAt(98.13, 39.12));
    EXPECT_FALSE(f.pins()[pin].distance_m);
    const std::size_t steps = f.stack.size();

    f.edit.setPinDistance(pin, 1.8228);
    EXPECT_EQ(f.pins()[pin].distance_m, 1.8228);
    EXPECT_EQ(f.stack.size(), steps + 1);
    EXPECT_EQ(f.pins()[pin].azimuth_deg, 98.13); // the rest of the pin is as it was

    f.stack.undo();
    EXPECT_FALSE(f.pins()[pin].distance_m);
    f.stack.redo();
    EXPECT_EQ(f.pins()[pin].distance_m, 1.8228);

    f.edit.setPinDistance(pin, 0.0); // the field's "none"
    EXPECT_FALSE(f.pins()[pin].distance_m);
    f.stack.undo();
    EXPECT_EQ(f.pins()[pin].distance_m, 1.8228);
    f.edit.setPinDistance(pin, std::nullopt);
    EXPECT_FALSE(f.pins()[pin].distance_m);

    const std::size_t before = f.stack.size();
    f.edit.setPinDistance(pin, 0.0); // already none: no step to undo
    EXPECT_EQ(f.stack.size(), before);
}

TEST(LightPinDistance, ABadDistanceIsRefusedWithAMessageAndChangesNothing)
{
    Fixture f;
    const std::size_t pin = f.edit.pin(lampAt(98.13, 39.12));
    f.edit.setPinDistance(pin, 1.82);
    const std::size_t steps = f.stack.size();
    for (const double bad : {-2.0, 1001.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
        const std::string error = errorOf([&] { f.edit.setPinDistance(pin, bad); });
        EXPECT_TRUE(contains(error, "light pin 0.distance_m: expected metres in (0, 1000], not ")) << error;
        EXPECT_EQ(f.pins()[pin].distance_m, 1.82) << bad;
        EXPECT_EQ(f.stack.size(), steps) << bad;
    }
    EXPECT_TRUE(contains(errorOf([&] { f.edit.setPinDistance(pin, -2.0); }), "not -2"));
    EXPECT_TRUE(contains(errorOf([&] { f.edit.setPinDistance(3, 1.0); }), "no light pin 3 to place"));
    const std::size_t suppressing = f.edit.suppress(lampAt(-90.0, 10.0));
    EXPECT_TRUE(contains(errorOf([&] { f.edit.setPinDistance(suppressing, 1.0); }), "holds no light to place"));
}

TEST(LightPinDistance, PinningAPlacedLightKeepsItsDistanceAndTheValueEditorKeepsIt)
{
    Fixture f;
    Light placed = lampAt(98.13, 39.12);
    placed.placement = LightPlacement::Plane;
    placed.distance_m = 2.5;
    const std::size_t pin = f.edit.pin(placed);
    EXPECT_EQ(f.pins()[pin].distance_m, 2.5);

    LightPin values = f.pins()[pin];
    values.irradiance = 1.5; // the pin editor hands the whole pin back
    f.edit.setPinValues(pin, values);
    EXPECT_EQ(f.pins()[pin].distance_m, 2.5);
    EXPECT_EQ(f.pins()[pin].irradiance, 1.5);
}

} // namespace
