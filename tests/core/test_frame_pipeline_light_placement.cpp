// FramePipelineOptions::real_planes / real_mesh: after the pins, each unpinned light the detector
// reports is placed on the real geometry (placeLights). A ceiling at 2.6 m gives the closed-form
// distance (2.6 − z₀) / d.z along the reported direction; a mesh triangle does the same; a pinned
// distance wins over the ceiling; a ceiling whose polygon lies elsewhere leaves the light
// directional; no geometry leaves it directional; bad placement limits are refused by name.
#include <lumis/core/pipeline/frame_pipeline.hpp>
#include "support/error_text.hpp"
#include "support/synthetic_panorama.hpp"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

namespace {

using namespace lumis::test;

const glm::dvec3 kPanorama(0.3, 0.5, 0.15);
constexpr double kCeiling = 2.6;

lumis::Frame lampFrame(std::uint32_t seed)
{
    return noisyRoomFrame({DiscLight{directionFromDegrees(30.0, 45.0), 3.0, {20.0, 18.0, 15.0}}}, seed);
}

// The horizontal square |x − cx|, |y − cy| <= half at z = height, facing down, role Ceiling.
lumis::Plane ceilingSquare(double half, double cx = 0.0, double cy = 0.0)
{
    lumis::Plane p;
    p.normal = {0.0, 0.0, -1.0};
    p.offset = -kCeiling;
    p.centre = {cx, cy, kCeiling};
    p.orientation = glm::dmat3(glm::dvec3(1, 0, 0), glm::dvec3(0, -1, 0), p.normal);
    p.polygon = {{-half, -half}, {half, -half}, {half, half}, {-half, half}};
    p.role = lumis::PlaneRole::Ceiling;
    return p;
}

lumis::FramePipelineOptions optionsWith(std::vector<lumis::Plane> planes)
{
    lumis::FramePipelineOptions o;
    o.filter_lights = false;
    o.panorama_position = kPanorama;
    o.real_planes = std::move(planes);
    return o;
}

const lumis::Light& onlyLamp(lumis::FramePipeline& pipeline)
{
    const lumis::Frame frame = lampFrame(1);
    lumis::PipelineDemand demand;
    demand.lights = true;
    const lumis::LightEstimate& e = pipeline.process(&frame, nullptr, demand).estimate;
    if (e.lights.size() != 1)
        throw std::runtime_error("expected one lamp, found " + std::to_string(e.lights.size()));
    return e.lights[0];
}

void expectOnTheCeiling(const lumis::Light& lamp, lumis::LightPlacement placement)
{
    EXPECT_EQ(lamp.placement, placement);
    const double expected = (kCeiling - kPanorama.z) / lamp.direction.z; // along the reported direction
    EXPECT_NEAR(lamp.distance_m, expected, 1e-9);
    EXPECT_NEAR(lamp.position.z, kCeiling, 1e-9);
    EXPECT_NEAR(glm::length(lamp.position - (kPanorama + lamp.distance_m * lamp.direction)), 0.0, 1e-12);
    // And against the true direction (30°, 45°): the detector is within a fraction of a degree.
    EXPECT_NEAR(lamp.distance_m, (kCeiling - kPanorama.z) / std::sin(glm::radians(45.0)), 0.02);
}

TEST(FramePipelineLightPlacement, ACeilingPlaneGivesTheClosedFormDistance)
{
    lumis::FramePipeline pipeline(optionsWith({ceilingSquare(3.0)}));
    expectOnTheCeiling(onlyLamp(pipeline), lumis::LightPlacement::Plane);
}

TEST(FramePipelineLightPlacement, AMeshCeilingGivesTheSameDistance)
{
    auto mesh = std::make_shared<lumis::Mesh>();
    mesh->vertices = {{-3, -3, kCeiling}, {3, -3, kCeiling}, {3, 3, kCeiling}, {-3, 3, kCeiling}};
    mesh->triangles = {{0, 2, 1}, {0, 3, 2}}; // facing down, into the room
    lumis::FramePipelineOptions o = optionsWith({});
    o.real_mesh = mesh;
    lumis::FramePipeline pipeline(o);
    expectOnTheCeiling(onlyLamp(pipeline), lumis::LightPlacement::Mesh);
}

TEST(FramePipelineLightPlacement, APinnedDistanceWinsOverTheCeiling)
{
    lumis::FramePipelineOptions o = optionsWith({ceilingSquare(3.0)});
    lumis::LightPin pin;
    pin.match_azimuth_deg = pin.azimuth_deg = 30.0;
    pin.match_elevation_deg = pin.elevation_deg = 45.0;
    pin.irradiance = 5.0;
    pin.distance_m = 1.82;
    o.light_pins = {pin};
    lumis::FramePipeline pipeline(o);
    const lumis::Light& lamp = onlyLamp(pipeline);
    EXPECT_EQ(lamp.placement, lumis::LightPlacement::Pinned);
    EXPECT_EQ(lamp.distance_m, 1.82);
    EXPECT_EQ(lamp.position, kPanorama + 1.82 * lamp.direction);
}

TEST(FramePipelineLightPlacement, ACeilingElsewhereOrNoGeometryLeavesTheLampDirectional)
{
    // The lamp's ray meets z = 2.6 near (1.53, 2.62): a 1 m square about (−2, −2) is not there.
    lumis::FramePipeline elsewhere(optionsWith({ceilingSquare(0.5, -2.0, -2.0)}));
    const lumis::Light& missed = onlyLamp(elsewhere);
    EXPECT_EQ(missed.placement, lumis::LightPlacement::None);
    EXPECT_EQ(missed.distance_m, 0.0);

    lumis::FramePipeline bare(optionsWith({}));
    EXPECT_EQ(onlyLamp(bare).placement, lumis::LightPlacement::None);
}

TEST(FramePipelineLightPlacement, BadPlacementLimitsAreRefusedByName)
{
    lumis::FramePipelineOptions o = optionsWith({ceilingSquare(3.0)});
    o.light_placement.max_distance_m = 0.1; // below min_distance_m
    const std::string error = errorOf([&] { lumis::FramePipeline p(o); });
    EXPECT_TRUE(contains(error, "light placement.max_distance_m")) << error;
}

} // namespace
