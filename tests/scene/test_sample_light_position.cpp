// The AR room sample's lamp, placed by its scene file: samples/ar_room/scene.json says where the
// 360° camera stood (panorama_position, the sphere's centre) and pins the lamp at its distance from
// there. Its settings on the pipeline, as `lumis live`, `lumis run` and the editor apply them
// (applyEstimateSettings and panoramaPositionOf), put the lamp where the path tracer had it:
// (0.3, 1.1, 1.3) in Blender's axes, (−1.1, 0.3, 1.3) in lumis' (data/ar's JSON).
#include <lumis/core/capture/file_sources.hpp>
#include <lumis/core/pipeline/frame_pipeline.hpp>
#include <lumis/scene/document/document_file.hpp>
#include <lumis/scene/live/still_frame.hpp>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

namespace {

const std::string kScene = std::string(LUMIS_SOURCE_DIR) + "/samples/ar_room/scene.json";
const std::string kMaterials = std::string(LUMIS_SOURCE_DIR) + "/materials";

TEST(SampleLightPosition, TheSampleRoomsLampIsPinnedWhereThePathTracerHadIt)
{
    const lumis::SceneDocument doc = lumis::loadSceneDocument(kScene, kMaterials);
    const lumis::SceneSettings& settings = doc.settings();
    ASSERT_TRUE(settings.panorama_position);
    lumis::FramePipelineOptions options = lumis::FramePipelineOptions::stillFrame(settings.camera);
    lumis::applyEstimateSettings(settings.estimate, options);
    options.panorama_position = lumis::panoramaPositionOf(settings);
    lumis::FramePipeline pipeline(options);
    const lumis::Frame panorama = lumis::readImageFrame(doc.resolvePath(settings.panorama));
    lumis::PipelineDemand demand;
    demand.lights = true;
    const lumis::LightEstimate& estimate = pipeline.process(&panorama, nullptr, demand).estimate;

    ASSERT_EQ(estimate.lights.size(), 1u);
    const lumis::Light& lamp = estimate.lights[0];
    EXPECT_EQ(lamp.placement, lumis::LightPlacement::Pinned);
    EXPECT_EQ(lamp.distance_m, 1.8228);
    const glm::dvec3 truth(-1.1, 0.3, 1.3);
    const double miss_m = glm::length(lamp.position - truth);
    ::testing::Test::RecordProperty("lamp_position_error_mm", std::to_string(miss_m * 1000.0));
    EXPECT_LT(miss_m, 0.001); // the pin holds the detector's direction, 0.003° (0.1 mm here) from the truth
    // The pin holds the detector's values: the lamp is as bright as detected, within rounding.
    EXPECT_NEAR(lamp.irradiance, 1.2631174, 1e-6);
}

} // namespace
