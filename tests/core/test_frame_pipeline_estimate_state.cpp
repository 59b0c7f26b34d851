// The live estimate's state and timestamp (as ARCore's LightEstimate): NotReady before the first
// 360° frame and while the light filter has confirmed nothing yet, with the raw detections as the
// lights (so the first frames are lit, with the ids they keep), Ok from the frame the filter
// confirms on; every estimate carries the capture time of its frame.
#include <lumis/core/pipeline/frame_pipeline.hpp>
#include "support/synthetic_panorama.hpp"

#include <gtest/gtest.h>

namespace {

using namespace lumis::test;
using lumis::EstimateState;

lumis::Frame panoramaFrame(const std::vector<DiscLight>& lights, std::uint32_t seed, double timestamp_s)
{
    lumis::Frame frame = noisyRoomFrame(lights, seed);
    frame.timestamp_s = timestamp_s;
    return frame;
}

const DiscLight kLamp{directionFromDegrees(30.0, 45.0), 3.0, {20.0, 18.0, 15.0}};
const DiscLight kSecond{directionFromDegrees(-100.0, 20.0), 3.0, {10.0, 10.0, 12.0}};

lumis::PipelineDemand lightsOnly()
{
    lumis::PipelineDemand d;
    d.lights = true;
    return d;
}

lumis::FramePipelineOptions everyFrame()
{
    lumis::FramePipelineOptions o;
    o.change_mean_threshold = o.change_peak_threshold = 0.0; // detection runs on every frame
    return o;
}

TEST(EstimateState, NotReadyWithTheRawDetectionsUntilTheFilterConfirmsThenOk)
{
    lumis::FramePipeline filtered(everyFrame());
    lumis::FramePipelineOptions raw_options = everyFrame();
    raw_options.filter_lights = false;
    lumis::FramePipeline raw(raw_options);

    // Before any 360° frame there is no estimate.
    EXPECT_EQ(filtered.process(nullptr, nullptr, lightsOnly()).estimate.state, EstimateState::NotReady);
    lumis::FramePipeline fresh(everyFrame());
    EXPECT_EQ(fresh.process(nullptr, nullptr, lightsOnly()).estimate.state, EstimateState::NotReady);

    const int confirm = filtered.options().light_filter.confirm_frames;
    ASSERT_EQ(confirm, 3);
    std::vector<int> first_ids;
    for (int i = 0; i < 6; ++i) {
        const double t = 10.0 + 0.033 * i;
        const lumis::Frame pano = panoramaFrame({kLamp, kSecond}, static_cast<std::uint32_t>(i + 1), t);
        const lumis::FrameOutputs& r = raw.process(&pano, nullptr, lightsOnly());
        const std::vector<lumis::Light> raw_lights = r.estimate.lights;
        EXPECT_EQ(r.estimate.state, EstimateState::Ok) << "without the filter every estimate is the frame's own";
        const lumis::FrameOutputs& out = filtered.process(&pano, nullptr, lightsOnly());
        SCOPED_TRACE("frame " + std::to_string(i));
        EXPECT_TRUE(out.lights_updated);
        EXPECT_DOUBLE_EQ(out.estimate.timestamp_s, t);
        ASSERT_EQ(out.estimate.lights.size(), 2u) << "lit from the first frame on";
                // The frame the filter confirms on is the first Ok one (the third with three detections).
        EXPECT_EQ(out.estimate.state, i < confirm - 1 ? EstimateState::NotReady : EstimateState::Ok);
        if (out.estimate.state == EstimateState::NotReady) {
            ASSERT_EQ(raw_lights.size(), 2u);
            for (std::size_t k = 0; k < 2; ++k) { // exactly the raw detections
                EXPECT_EQ(out.estimate.lights[k].direction, raw_lights[k].direction);
                EXPECT_EQ(out.estimate.lights[k].irradiance, raw_lights[k].irradiance);
            }
        }
        // Each light keeps the id it had while NotReady.
        std::vector<int> ids;
        for (std::size_t k = 0; k < 2; ++k) {
            const bool is_lamp = angleBetweenDeg(out.estimate.lights[k].direction, kLamp.direction) < 1.0;
            ids.push_back(is_lamp ? out.estimate.lights[k].id : -out.estimate.lights[k].id);
            EXPECT_GT(out.estimate.lights[k].id, 0);
        }
        std::sort(ids.begin(), ids.end());
        if (first_ids.empty())
            first_ids = ids;
        EXPECT_EQ(ids, first_ids);
    }
}

TEST(EstimateState, ARoomWithoutLightsIsOkOnceTheFilterCouldHaveConfirmedOne)
{
    lumis::FramePipeline pipeline(everyFrame());
    for (int i = 0; i < 4; ++i) {
        const lumis::Frame pano = panoramaFrame({}, static_cast<std::uint32_t>(i + 1), 0.5 * i);
        const lumis::FrameOutputs& out = pipeline.process(&pano, nullptr, lightsOnly());
        EXPECT_TRUE(out.estimate.lights.empty());
        EXPECT_EQ(out.estimate.state, i < 2 ? EstimateState::NotReady : EstimateState::Ok) << "frame " << i;
    }
}

TEST(EstimateState, ConfirmingAtOnceIsOkFromTheFirstFrame)
{
    lumis::FramePipelineOptions o = everyFrame();
    o.light_filter.confirm_frames = 1;
    lumis::FramePipeline pipeline(o);
    const lumis::Frame pano = panoramaFrame({kLamp}, 1, 3.25);
    const lumis::FrameOutputs& out = pipeline.process(&pano, nullptr, lightsOnly());
    EXPECT_EQ(out.estimate.state, EstimateState::Ok);
    EXPECT_EQ(out.estimate.lights.size(), 1u);
    EXPECT_DOUBLE_EQ(out.estimate.timestamp_s, 3.25);
}

TEST(EstimateState, AFrameKeptAsUnchangedCarriesItsOwnTimestamp)
{
    lumis::FramePipeline pipeline; // change detection on: the same room keeps its detection
    const lumis::Frame first = panoramaFrame({kLamp}, 1, 1.0);
    pipeline.process(&first, nullptr, lightsOnly());
    lumis::Frame same = first;
    same.timestamp_s = 1.5;
    const lumis::FrameOutputs& out = pipeline.process(&same, nullptr, lightsOnly());
    EXPECT_EQ(pipeline.stats(lumis::Stage::Lights).skipped_unchanged, 1);
    EXPECT_TRUE(out.lights_updated);
    EXPECT_DOUBLE_EQ(out.estimate.timestamp_s, 1.5);
    EXPECT_EQ(out.estimate.lights.size(), 1u);
    EXPECT_EQ(toString(out.estimate.state), std::string("not_ready"));
    EXPECT_EQ(toString(EstimateState::Ok), std::string("ok"));
}

} // namespace
