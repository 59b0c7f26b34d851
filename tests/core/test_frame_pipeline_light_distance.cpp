// FramePipelineOptions::panorama_position with a pinned distance: the reported lamp is placed at
// panorama_position + distance · direction, on a filtered stream as on a single frame; a position
// that is not finite and a pin's bad distance are refused by the constructor, by name.
#include <lumis/core/pipeline/frame_pipeline.hpp>
#include "support/error_text.hpp"
#include "support/synthetic_panorama.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace {

using namespace lumis::test;

lumis::Frame lampFrame(std::uint32_t seed)
{
    return noisyRoomFrame({DiscLight{directionFromDegrees(30.0, 45.0), 3.0, {20.0, 18.0, 15.0}}}, seed);
}

lumis::FramePipelineOptions pinnedAt(double distance_m, bool filter)
{
    lumis::FramePipelineOptions options;
    options.filter_lights = filter;
    options.panorama_position = {0.3, 0.5, 0.15};
    lumis::LightPin lamp;
    lamp.match_azimuth_deg = lamp.azimuth_deg = 30.0;
    lamp.match_elevation_deg = lamp.elevation_deg = 45.0;
    lamp.irradiance = 5.0;
    lamp.distance_m = distance_m;
    options.light_pins = {lamp};
    return options;
}

lumis::PipelineDemand lightsOnly()
{
    lumis::PipelineDemand d;
    d.lights = true;
    return d;
}

void expectPlaced(const lumis::LightEstimate& e, const std::string& when)
{
    ASSERT_EQ(e.lights.size(), 1u) << when;
    const lumis::Light& lamp = e.lights[0];
    EXPECT_EQ(lamp.placement, lumis::LightPlacement::Pinned) << when;
    EXPECT_EQ(lamp.distance_m, 1.82) << when;
    const glm::dvec3 expected = glm::dvec3(0.3, 0.5, 0.15) + 1.82 * lamp.direction;
    EXPECT_EQ(lamp.position, expected) << when;
    EXPECT_LT(angleBetweenDeg(lamp.direction, directionFromDegrees(30.0, 45.0)), 1e-9) << when;
}

TEST(FramePipelineLightDistance, PinnedDistancePlacesTheReportedLampUnfiltered)
{
    lumis::FramePipeline pipeline(pinnedAt(1.82, false));
    const lumis::Frame frame = lampFrame(1);
    expectPlaced(pipeline.process(&frame, nullptr, lightsOnly()).estimate, "unfiltered");
}

TEST(FramePipelineLightDistance, PinnedDistancePlacesTheReportedLampOnAFilteredStream)
{
    lumis::FramePipeline pipeline(pinnedAt(1.82, true));
    for (std::uint32_t k = 1; k <= 6; ++k) {
        const lumis::Frame frame = lampFrame(k);
        expectPlaced(pipeline.process(&frame, nullptr, lightsOnly()).estimate, "frame " + std::to_string(k));
    }
}

TEST(FramePipelineLightDistance, BadPositionAndDistanceAreRefusedByName)
{
    lumis::FramePipelineOptions nan_position = pinnedAt(1.82, false);
    nan_position.panorama_position.y = std::numeric_limits<double>::quiet_NaN();
    const std::string position_error = errorOf([&] { lumis::FramePipeline p(nan_position); });
    EXPECT_TRUE(contains(position_error, "panorama_position")) << position_error;
    EXPECT_TRUE(contains(position_error, "axis y")) << position_error;

    const std::string distance_error = errorOf([&] { lumis::FramePipeline p(pinnedAt(-2.0, false)); });
    EXPECT_TRUE(contains(distance_error, "frame pipeline: light_pins[0].distance_m")) << distance_error;
}

} // namespace
