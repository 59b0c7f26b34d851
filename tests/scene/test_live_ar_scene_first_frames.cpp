// The live composite is lit from the first frame: while the light filter has confirmed nothing
// yet (NotReady) the scene gets the raw detections, so frame 0 looks like frame 3, not like a
// scene without its lamp (which it did before: the filter confirms on the third frame).
#include <lumis/core/capture/frame_source.hpp>
#include <lumis/core/image/image_io.hpp>
#include <lumis/core/pipeline/frame_pipeline.hpp>
#include <lumis/scene/ar/ar_scene.hpp>
#include <lumis/scene/live/live_ar_scene.hpp>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include <string>

namespace {

const std::string kScene = std::string(LUMIS_SOURCE_DIR) + "/samples/ar_room/scene.json";
const std::string kMaterials = std::string(LUMIS_SOURCE_DIR) + "/materials";

double meanAbsDifference(const cv::Mat& a, const cv::Mat& b)
{
    cv::Mat d;
    cv::absdiff(a, b, d);
    const cv::Scalar m = cv::mean(d), level = cv::mean(b);
    return (m[0] + m[1] + m[2]) / (level[0] + level[1] + level[2]);
}

TEST(LiveArSceneFirstFrames, TheFirstFramesCompositeIsLitLikeALaterOne)
{
    const lumis::ArScene description = lumis::loadArScene(kScene, kMaterials);
    const cv::Mat camera = lumis::readLinearImage(description.frame).rgb;
    lumis::Frame frame;
    frame.data = lumis::loadPanorama(description.panorama).rgb;
    frame.format = lumis::PixelFormat::RgbFloat;
    frame.width = frame.data.cols;
    frame.height = frame.data.rows;

    const int w = 240, h = 135;
    lumis::LiveArScene live(description, w, h);
    lumis::FramePipeline pipeline; // the light filter on, as `lumis live` runs it
    std::vector<cv::Mat> composites;
    std::vector<lumis::EstimateState> states;
    for (int i = 0; i < 4; ++i) {
        frame.timestamp_s = 0.04 * i;
        const lumis::FrameOutputs& out = pipeline.process(&frame, nullptr, live.demand(false));
        states.push_back(out.estimate.state);
        EXPECT_DOUBLE_EQ(out.estimate.timestamp_s, frame.timestamp_s);
        live.apply(out);
        if (i == 0)
            live.render(camera); // programs compile, the shadow map settles
        composites.push_back(live.render(camera).composite.clone());
    }
    using lumis::EstimateState;
    EXPECT_EQ(states, (std::vector<EstimateState>{EstimateState::NotReady, EstimateState::NotReady, EstimateState::Ok, EstimateState::Ok}));

    // The same scene without its lamp (what frame 0 showed before): the test can tell them apart.
    lumis::LiveArScene unlit(description, w, h);
    lumis::LightEstimate ambient_only = pipeline.process(&frame, nullptr, unlit.demand(false)).estimate;
    ambient_only.lights.clear();
    unlit.setLights(ambient_only);
    unlit.render(camera);
    const cv::Mat without_lamp = unlit.render(camera).composite;

    const double first_vs_later = meanAbsDifference(composites[0], composites[3]);
    const double unlit_vs_later = meanAbsDifference(without_lamp, composites[3]);
    RecordProperty("first_vs_later", std::to_string(first_vs_later));
    RecordProperty("unlit_vs_later", std::to_string(unlit_vs_later));
    EXPECT_LT(first_vs_later, 0.002);
    EXPECT_GT(unlit_vs_later, 10.0 * first_vs_later + 0.005);
    EXPECT_LT(meanAbsDifference(composites[1], composites[3]), 0.002);
}

} // namespace
