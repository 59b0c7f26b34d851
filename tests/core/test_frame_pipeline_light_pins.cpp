// FramePipelineOptions::light_pins: the user's pins hold on every frame the estimate is reported
// (detected, kept as unchanged, before and after the filter confirms), once per estimate, with
// and without the filter; a pin out of range is refused by the constructor.
#include <lumis/core/pipeline/frame_pipeline.hpp>
#include "support/error_text.hpp"
#include "support/synthetic_panorama.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace {

using namespace lumis::test;
using lumis::RejectionReason;

lumis::Frame panoramaFrame(const std::vector<DiscLight>& lights, std::uint32_t seed) { return noisyRoomFrame(lights, seed); }

const DiscLight kLamp{directionFromDegrees(30.0, 45.0), 3.0, {20.0, 18.0, 15.0}};
const DiscLight kReflection{directionFromDegrees(-100.0, 20.0), 3.0, {10.0, 10.0, 12.0}};

lumis::PipelineDemand lightsOnly()
{
    lumis::PipelineDemand d;
    d.lights = true;
    return d;
}

std::vector<lumis::LightPin> userPins()
{
    lumis::LightPin lamp; // the lamp moved a little and made brighter
    lamp.match_azimuth_deg = 30.0;
    lamp.match_elevation_deg = 45.0;
    lamp.azimuth_deg = 33.0;
    lamp.elevation_deg = 44.0;
    lamp.irradiance = 7.0;
    lamp.colour = {1.0, 0.9, 0.8};
    lamp.angular_radius_deg = 2.0;
    lumis::LightPin reflection; // not a light, says the user
    reflection.match_azimuth_deg = -101.0;
    reflection.match_elevation_deg = 21.0;
    reflection.suppress = true;
    lumis::LightPin window; // a light the detector does not see
    window.match_azimuth_deg = window.azimuth_deg = -10.0;
    window.match_elevation_deg = window.elevation_deg = -30.0;
    window.irradiance = 0.5;
    return {lamp, reflection, window};
}

// The estimate as the pins make it: the lamp (id kept) at its pinned place, the window, and the
// reflection among the rejected as suppressed, once.
void expectPinned(const lumis::LightEstimate& e, bool tracked, const std::string& when)
{
    ASSERT_EQ(e.lights.size(), 2u) << when;
    const lumis::Light& lamp = e.lights[0];
    EXPECT_DOUBLE_EQ(lamp.irradiance, 7.0) << when;
    EXPECT_LT(angleBetweenDeg(lamp.direction, directionFromDegrees(33.0, 44.0)), 1e-9) << when;
    if (tracked) {
        EXPECT_GT(lamp.id, 0) << when;
    }
    EXPECT_DOUBLE_EQ(e.lights[1].irradiance, 0.5) << when;
    EXPECT_EQ(e.lights[1].id, 0) << when;
    int suppressed = 0;
    for (const lumis::RejectedLight& r : e.rejected)
        if (r.reason == RejectionReason::Suppressed) {
            ++suppressed;
            EXPECT_LT(angleBetweenDeg(r.light.direction, kReflection.direction), 1.0) << when;
        }
    EXPECT_EQ(suppressed, 1) << when;
}

TEST(FramePipelineLightPins, HoldOnEveryReportedFrameOfAFilteredStream)
{
    lumis::FramePipelineOptions options; // change detection on: frames after the first are kept
    options.light_pins = userPins();
    lumis::FramePipeline pipeline(options);
    const lumis::Frame frame = panoramaFrame({kLamp, kReflection}, 1);
    int lamp_id = -1;
    for (int f = 0; f < 6; ++f) {
        const lumis::FrameOutputs& out = pipeline.process(&frame, nullptr, lightsOnly());
        ASSERT_TRUE(out.lights_updated) << f;
        expectPinned(out.estimate, true, "frame " + std::to_string(f));
        if (lamp_id < 0)
            lamp_id = out.estimate.lights[0].id;
        EXPECT_EQ(out.estimate.lights[0].id, lamp_id) << f; // raw (NotReady) and confirmed alike
    }
    EXPECT_EQ(pipeline.stats(lumis::Stage::Lights).runs, 1);
    EXPECT_EQ(pipeline.process(nullptr, nullptr, lightsOnly()).estimate.state, lumis::EstimateState::Ok);
    // A frame without a 360° frame reports the last estimate: the pins are not applied twice.
    const lumis::FrameOutputs& idle = pipeline.process(nullptr, nullptr, lightsOnly());
    EXPECT_FALSE(idle.lights_updated);
    expectPinned(idle.estimate, true, "no 360° frame");
}

TEST(FramePipelineLightPins, HoldWithoutTheFilterAndWithoutPinsTheDetectionIsUntouched)
{
    lumis::FramePipelineOptions plain;
    plain.filter_lights = false;
    lumis::FramePipelineOptions pinned = plain;
    pinned.light_pins = userPins();
    const lumis::Frame frame = panoramaFrame({kLamp, kReflection}, 2);
    lumis::FramePipeline with(pinned), without(plain);
    const lumis::LightEstimate& detected = without.process(&frame, nullptr, lightsOnly()).estimate;
    ASSERT_EQ(detected.lights.size(), 2u);
    for (const lumis::RejectedLight& r : detected.rejected)
        EXPECT_NE(r.reason, RejectionReason::Suppressed);
    expectPinned(with.process(&frame, nullptr, lightsOnly()).estimate, false, "unfiltered");
}

TEST(FramePipelineLightPins, APinOutOfRangeIsRefusedByName)
{
    lumis::FramePipelineOptions options;
    options.light_pins = userPins();
    options.light_pins[1].irradiance = std::numeric_limits<double>::quiet_NaN();
    const std::string message = errorOf([&] { lumis::FramePipeline pipeline(options); });
    EXPECT_TRUE(contains(message, "light_pins[1].irradiance")) << message;
}

} // namespace
