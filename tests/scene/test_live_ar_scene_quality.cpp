// LiveArScene's cheaper pictures: renderModel is the composite's with_virtual pass alone, and the
// interactive quality (a smaller shadow map) draws nearly the full picture, still with the
// object's shadow, and gives the full picture back exactly when the quality returns to Full.
#include <lumis/core/capture/frame_source.hpp>
#include <lumis/core/image/image_io.hpp>
#include <lumis/core/pipeline/frame_pipeline.hpp>
#include <lumis/scene/ar/ar_scene.hpp>
#include <lumis/scene/live/live_ar_scene.hpp>

#include <lumis/scene/nodes/shadow_maps.hpp>
#include <lumis/scene/live/still_frame.hpp>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <string>

namespace {

using Quality = lumis::LiveArScene::RenderQuality;

const std::string kScene = std::string(LUMIS_SOURCE_DIR) + "/samples/ar_room/scene.json";
const std::string kMaterials = std::string(LUMIS_SOURCE_DIR) + "/materials";

double maxAbsDifference(const cv::Mat& a, const cv::Mat& b)
{
    cv::Mat difference;
    cv::absdiff(a, b, difference);
    double peak = 0.0;
    cv::minMaxLoc(difference.reshape(1), nullptr, &peak);
    return peak;
}

double meanAbsDifference(const cv::Mat& a, const cv::Mat& b)
{
    cv::Mat difference;
    cv::absdiff(a, b, difference);
    const cv::Scalar m = cv::mean(difference);
    return (m[0] + m[1] + m[2]) / 3.0;
}

// The sample room at 240 × 135, lit by one pipeline run on its panorama.
struct LitRoom {
    lumis::ArScene description = lumis::loadArScene(kScene, kMaterials);
    lumis::LiveArScene live{description, 240, 135};
    cv::Mat camera = lumis::readLinearImage(description.frame).rgb;

    LitRoom()
    {
        const cv::Mat pano = lumis::loadPanorama(description.panorama).rgb;
        lumis::Frame frame;
        frame.data = pano;
        frame.format = lumis::PixelFormat::RgbFloat;
        frame.width = pano.cols;
        frame.height = pano.rows;
        lumis::FramePipelineOptions options;
        options.filter_lights = false;
        lumis::FramePipeline pipeline(options);
        live.apply(pipeline.process(&frame, nullptr, live.demand(false)));
    }
};

TEST(LiveArSceneQuality, RenderModelDrawsTheObjectsAsTheCompositeDoes)
{
    LitRoom room;
    const lumis::ArFrame full = room.live.render(room.camera);
    const cv::Mat model = room.live.renderModel();
    ASSERT_EQ(model.type(), CV_32FC3);
    ASSERT_EQ(model.size(), full.composite.size());
    const cv::Mat object = full.mask > 0.99f;
    ASSERT_GT(cv::countNonZero(object), 100);
    cv::Mat difference = cv::abs(model - full.composite);
    difference.setTo(cv::Scalar::all(0.0), ~object);
    EXPECT_LT(cv::norm(difference, cv::NORM_INF), 1e-6);
    // Off the object the model shows the modelled floor, not the camera frame the composite has.
    EXPECT_GT(meanAbsDifference(model, full.composite), 1e-3);
}

TEST(LiveArSceneQuality, TheInteractivePictureIsCloseAndTheFullOneComesBackExactly)
{
    LitRoom room;
    const lumis::ArFrame full = room.live.render(room.camera);
    const lumis::ArFrame interactive = room.live.render(room.camera, Quality::Interactive);
    // Only the shadow's edge differs (a coarser map): a small mean, and a real shadow in both —
    // the floor under the object darker than the real-only floor there.
    const double mean = meanAbsDifference(interactive.composite, full.composite);
    EXPECT_GT(mean, 0.0) << "the interactive quality drew the full picture";
    EXPECT_LT(mean, 0.01);
    // The darkening: how much the composite takes from the camera frame (at the render's size).
    cv::Mat shown;
    cv::resize(room.camera, shown, full.composite.size(), 0, 0, cv::INTER_AREA);
    const cv::Mat full_shadow = shown - full.composite, interactive_shadow = shown - interactive.composite;
    cv::Mat floor_only;
    cv::compare(full.mask, 0.5f, floor_only, cv::CMP_LT); // outside the object itself
    const double full_darkening = cv::mean(full_shadow, floor_only)[1];
    const double interactive_darkening = cv::mean(interactive_shadow, floor_only)[1];
    EXPECT_GT(full_darkening, 0.0);
    EXPECT_NEAR(interactive_darkening, full_darkening, 0.25 * full_darkening);
    // Back to full: the same picture as before the interactive one, bit for bit.
    const lumis::ArFrame again = room.live.render(room.camera);
    EXPECT_EQ(maxAbsDifference(again.composite, full.composite), 0.0);
    // The interactive picture is repeatable too (its technique is kept between drags).
    const lumis::ArFrame interactive_again = room.live.render(room.camera, Quality::Interactive);
    EXPECT_EQ(maxAbsDifference(interactive_again.composite, interactive.composite), 0.0);
}

TEST(LiveArSceneQuality, TheScenesShadowLightCountCapsTheMaps)
{
    lumis::ArScene description = lumis::loadArScene(kScene, kMaterials);
    const cv::Mat camera = lumis::readLinearImage(description.frame).rgb;
    LitRoom lit; // the sample as it is: its lamp casts
    lit.live.render(lit.camera);
    EXPECT_EQ(lit.live.shadows().mapCount(), 1);
    description.catcher_shadow_lights = 0;
    lumis::LiveArScene none(description, 240, 135);
    none.setLights(lumis::renderArScene(description, 64, 36).estimate);
    none.render(camera);
    EXPECT_EQ(none.shadows().mapCount(), 0);
    EXPECT_EQ(none.shadows().maxShadowedLights(), 0);
}

} // namespace
