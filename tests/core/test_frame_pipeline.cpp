// The frame pipeline: stages nobody consumes never run (counted), dependencies run when a
// consumer needs them, intervals and change detection hold (and a change is never missed),
// local samples only for objects in view, stitching, the light filter inside the pipeline, and
// the errors for inconsistent options and demands.
#include <lumis/core/capture/dual_fisheye.hpp>
#include <lumis/core/error.hpp>
#include <lumis/core/pipeline/frame_pipeline.hpp>
#include "support/synthetic_marker.hpp"
#include "support/synthetic_panorama.hpp"

#include <gtest/gtest.h>

#include <string>

namespace {

using lumis::Stage;
using namespace lumis::test;

lumis::Frame panoramaFrame(const std::vector<DiscLight>& lights, std::uint32_t seed = 1, int width = 512)
{
    return noisyRoomFrame(lights, seed, width);
}

const DiscLight kLamp{directionFromDegrees(30.0, 45.0), 3.0, {20.0, 18.0, 15.0}};

lumis::FramePipelineOptions smallOptions()
{
    lumis::FramePipelineOptions o;
    o.cube_map.size = 32;
    o.prefilter.levels = 3;
    o.prefilter.samples = 4;
    return o;
}

lumis::Frame arFrame(const glm::dvec3& camera_centre)
{
    lumis::Frame frame;
    frame.data = renderMarkerView(smallArCamera(), lookAt(camera_centre, glm::dvec3(0.0)));
    frame.format = lumis::PixelFormat::Rgb8;
    frame.width = frame.data.cols;
    frame.height = frame.data.rows;
    return frame;
}

TEST(FramePipeline, StagesNobodyConsumesNeverRun)
{
    lumis::FramePipeline pipeline(smallOptions());
    const lumis::Frame pano = panoramaFrame({kLamp});
    const lumis::Frame ar = arFrame({0.3, -0.8, 0.6});
    lumis::PipelineDemand lights_only;
    lights_only.lights = true;
    for (int i = 0; i < 5; ++i) {
        const lumis::FrameOutputs& out = pipeline.process(&pano, &ar, lights_only);
        EXPECT_EQ(out.cube_map, nullptr);
        EXPECT_EQ(out.ar_frame, nullptr);
        EXPECT_FALSE(out.tracking.has_value());
        EXPECT_LT(out.stage_ms[static_cast<std::size_t>(Stage::CubeMap)], 0.0);
    }
    EXPECT_GE(pipeline.stats(Stage::Lights).runs, 1);
    EXPECT_EQ(pipeline.stats(Stage::Lights).runs + pipeline.stats(Stage::Lights).skipped_unchanged, 5);
    for (Stage s : {Stage::CubeMap, Stage::Prefilter, Stage::DecodeAr, Stage::Tracking, Stage::LocalSamples, Stage::Stitch}) {
        const lumis::StageStats st = pipeline.stats(s);
        EXPECT_EQ(st.runs + st.skipped_interval + st.skipped_unchanged, 0) << lumis::toString(s);
    }

    // No demand at all: not even the frames are decoded.
    lumis::FramePipeline idle(smallOptions());
    for (int i = 0; i < 3; ++i)
        idle.process(&pano, &ar, lumis::PipelineDemand{});
    for (std::size_t s = 0; s < lumis::kStageCount; ++s)
        EXPECT_EQ(idle.stats(static_cast<Stage>(s)).runs, 0) << lumis::toString(static_cast<Stage>(s));
    EXPECT_EQ(idle.framesProcessed(), 3);
}

TEST(FramePipeline, ASharpEnvironmentBuildsTheCubeButNoPrefilterAndNoLights)
{
    lumis::FramePipeline pipeline(smallOptions());
    lumis::PipelineDemand mirror;
    mirror.environment = true;
    const lumis::Frame pano = panoramaFrame({kLamp});
    const lumis::FrameOutputs& out = pipeline.process(&pano, nullptr, mirror);
    ASSERT_NE(out.cube_map, nullptr);
    EXPECT_EQ(out.cube_map->size, 32);
    EXPECT_EQ(out.cube_faces_rebuilt, 6);
    EXPECT_EQ(out.prefiltered, nullptr);
    EXPECT_EQ(pipeline.stats(Stage::Lights).runs, 0);
    EXPECT_EQ(pipeline.stats(Stage::Prefilter).runs, 0);
    EXPECT_EQ(pipeline.stats(Stage::DecodePanorama).runs, 1);

    // Glossy materials add the prefiltered chain on top of the cube.
    lumis::PipelineDemand glossy;
    glossy.glossy_environment = true;
    const lumis::FrameOutputs& g = pipeline.process(&pano, nullptr, glossy);
    ASSERT_NE(g.prefiltered, nullptr);
    EXPECT_TRUE(g.prefiltered_updated);
    EXPECT_EQ(g.prefiltered->levels.size(), 3u);
}

TEST(FramePipeline, IntervalsHoldPerStage)
{
    lumis::FramePipelineOptions o = smallOptions();
    o.change_mean_threshold = o.change_peak_threshold = 0.0; // every frame counts as changed
    o.interval[static_cast<std::size_t>(Stage::CubeMap)] = 4;
    o.interval[static_cast<std::size_t>(Stage::Lights)] = 2;
    lumis::FramePipeline pipeline(o);
    lumis::PipelineDemand demand;
    demand.lights = demand.environment = true;
    for (int i = 0; i < 12; ++i) {
        const lumis::Frame pano = panoramaFrame({kLamp}, static_cast<std::uint32_t>(i + 1));
        const lumis::FrameOutputs& out = pipeline.process(&pano, nullptr, demand);
        EXPECT_EQ(out.lights_updated, i % 2 == 0) << i;
        EXPECT_EQ(out.cube_faces_rebuilt > 0, i % 4 == 0) << i;
        ASSERT_EQ(out.estimate.lights.size(), i < 4 ? out.estimate.lights.size() : 1u) << i; // confirmed after 3 runs
    }
    EXPECT_EQ(pipeline.stats(Stage::Lights).runs, 6);
    EXPECT_EQ(pipeline.stats(Stage::Lights).skipped_interval, 6);
    EXPECT_EQ(pipeline.stats(Stage::CubeMap).runs, 3);
    EXPECT_EQ(pipeline.stats(Stage::CubeMap).skipped_interval, 9);
}

TEST(FramePipeline, AStaticRoomIsSkippedUntilTheForcedRunAndANewLampIsNeverMissed)
{
    lumis::FramePipelineOptions o = smallOptions();
    o.max_unchanged_frames = 5;
    lumis::FramePipeline pipeline(o);
    lumis::PipelineDemand demand;
    demand.lights = demand.glossy_environment = true;
    // The same room with new sensor noise every frame: frame 0 runs, 1–5 keep, 6 is forced, …
    for (int i = 0; i < 12; ++i) {
        const lumis::Frame pano = panoramaFrame({kLamp}, static_cast<std::uint32_t>(i + 1));
        pipeline.process(&pano, nullptr, demand);
    }
    EXPECT_EQ(pipeline.stats(Stage::Lights).runs, 2);
    EXPECT_EQ(pipeline.stats(Stage::Lights).skipped_unchanged, 10);
    EXPECT_EQ(pipeline.stats(Stage::CubeMap).runs, 2);
    EXPECT_EQ(pipeline.stats(Stage::Prefilter).runs, 2);             // only after the cube changed
    EXPECT_EQ(pipeline.stats(Stage::Prefilter).skipped_unchanged, 10);
    EXPECT_EQ(pipeline.stats(Stage::DecodePanorama).runs, 2); // skipped frames are not even linearised

    // A second, small lamp switches on: that very frame runs.
    const DiscLight small{directionFromDegrees(-120.0, 10.0), 1.5, {15.0, 15.0, 15.0}};
    const lumis::Frame lit = panoramaFrame({kLamp, small}, 99);
    const lumis::FrameOutputs& out = pipeline.process(&lit, nullptr, demand);
    EXPECT_TRUE(out.lights_updated);
    EXPECT_GT(out.cube_faces_rebuilt, 0);
    EXPECT_EQ(pipeline.stats(Stage::Lights).runs, 3);
}

TEST(FramePipeline, TheLightFilterKeepsIdsAndDropsASwitchedOffLampWithinItsLatency)
{
    lumis::FramePipelineOptions o = smallOptions();
    o.change_mean_threshold = o.change_peak_threshold = 0.0;
    lumis::FramePipeline pipeline(o);
    lumis::PipelineDemand demand;
    demand.lights = true;
    const DiscLight second{directionFromDegrees(-100.0, 20.0), 3.0, {10.0, 10.0, 12.0}};
    int lamp_id = -1;
    int off_at = 10, gone_at = -1;
    for (int i = 0; i < 30; ++i) {
        std::vector<DiscLight> lights{kLamp};
        if (i < off_at)
            lights.push_back(second);
        const lumis::Frame pano = panoramaFrame(lights, static_cast<std::uint32_t>(i + 1));
        const lumis::FrameOutputs& out = pipeline.process(&pano, nullptr, demand);
        for (std::size_t k = 0; k < out.estimate.lights.size(); ++k)
            if (angleBetweenDeg(out.estimate.lights[k].direction, kLamp.direction) < 1.0) {
                if (lamp_id < 0)
                    lamp_id = out.estimate.lights[k].id;
                EXPECT_EQ(out.estimate.lights[k].id, lamp_id) << "frame " << i;
            }
        if (i >= off_at && out.estimate.lights.size() == 1 && gone_at < 0)
            gone_at = i;
    }
    ASSERT_GE(gone_at, 0);
    EXPECT_EQ(gone_at - off_at, o.light_filter.drop_frames - 1);
}

TEST(FramePipeline, LocalSamplesOnlyForObjectsInViewAndTrackingFeedsTheCamera)
{
    lumis::FramePipelineOptions o = smallOptions();
    o.ar_intrinsics = smallArCamera();
    lumis::FramePipeline pipeline(o);
    lumis::PipelineDemand demand;
    demand.local_samples.push_back({1, {{-0.1, -0.1, 0.0}, {0.1, 0.1, 0.2}}});  // on the marker
    demand.local_samples.push_back({2, {{-0.1, 5.0, 0.0}, {0.1, 5.2, 0.2}}});   // behind the camera's view
    const lumis::Frame ar = arFrame({0.0, -0.8, 0.6});
    const lumis::FrameOutputs& out = pipeline.process(nullptr, &ar, demand);
    ASSERT_TRUE(out.tracking.has_value());
    EXPECT_EQ(out.tracking->state, lumis::TrackingState::Tracking);
    EXPECT_NEAR(glm::length(out.tracking->cameraCentre() - glm::dvec3(0.0, -0.8, 0.6)), 0.0, 0.01);
    EXPECT_EQ(out.local_samples.count(1), 1u);
    EXPECT_EQ(out.local_samples.count(2), 0u);
    EXPECT_EQ(pipeline.stats(Stage::Tracking).runs, 1);   // a dependency of the local samples
    EXPECT_EQ(pipeline.stats(Stage::Lights).runs, 0);

    // Without intrinsics the pose cannot be computed: a clear error, not a wrong answer.
    lumis::FramePipeline blind(smallOptions());
    try {
        blind.process(nullptr, &ar, demand);
        FAIL() << "the pose needs intrinsics";
    } catch (const lumis::Error& e) {
        EXPECT_NE(std::string(e.what()).find("intrinsics"), std::string::npos) << e.what();
    }
}

TEST(FramePipeline, DualFisheyeFramesAreStitchedBeforeDetection)
{
    lumis::FramePipelineOptions o = smallOptions();
    o.dual_fisheye = lumis::defaultThetaS(640, 320);
    o.stitched_width = 512;
    lumis::FramePipeline pipeline(o);
    const lumis::Frame pano = panoramaFrame({kLamp}, 1, 1024);
    lumis::Frame dual;
    dual.data = lumis::renderDualFisheye(pano.data, *o.dual_fisheye);
    dual.format = lumis::PixelFormat::RgbFloat;
    dual.width = dual.data.cols;
    dual.height = dual.data.rows;
    lumis::PipelineDemand demand;
    demand.lights = true;
    o.light_filter.confirm_frames = 1;
    lumis::FramePipelineOptions raw = o;
    raw.filter_lights = false;
    lumis::FramePipeline unfiltered(raw);
    const lumis::FrameOutputs& out = unfiltered.process(&dual, nullptr, demand);
    ASSERT_NE(out.panorama, nullptr);
    EXPECT_EQ(out.panorama->width(), 512);
    ASSERT_EQ(out.estimate.lights.size(), 1u);
    EXPECT_LT(angleBetweenDeg(out.estimate.lights[0].direction, kLamp.direction), 0.3);
    EXPECT_EQ(unfiltered.stats(Stage::Stitch).runs, 1);
}

TEST(FramePipeline, BadOptionsAndFramesGetClearErrors)
{
    lumis::FramePipelineOptions o = smallOptions();
    o.interval[static_cast<std::size_t>(Stage::Prefilter)] = 0;
    EXPECT_THROW(lumis::FramePipeline{o}, lumis::Error);
    o = smallOptions();
    o.cube_map.size = 24; // not a power of two
    EXPECT_THROW(lumis::FramePipeline{o}, lumis::Error);
    o = smallOptions();
    o.change_peak_threshold = -1.0;
    EXPECT_THROW(lumis::FramePipeline{o}, lumis::Error);

    lumis::FramePipeline pipeline(smallOptions());
    lumis::Frame square;
    square.data = cv::Mat(64, 64, CV_32FC3, cv::Scalar::all(0.5));
    square.format = lumis::PixelFormat::RgbFloat;
    square.width = square.height = 64;
    lumis::PipelineDemand demand;
    demand.lights = true;
    EXPECT_THROW(pipeline.process(&square, nullptr, demand), lumis::Error); // not 2:1, no stitcher
}

} // namespace
