// The live AR scene: its demand comes from the materials in use (a diffuse scene builds no cube,
// a glossy one does, a local-IBL object asks for its own sample), the frame pipeline's outputs
// drive its nodes, and the live composite matches the one-shot renderer and follows a moving
// light.
#include <lumis/core/capture/frame_source.hpp>
#include <lumis/core/image/image_io.hpp>
#include <lumis/core/pipeline/frame_pipeline.hpp>
#include <lumis/core/sphere/equirect.hpp>
#include <lumis/scene/ar/ar_scene.hpp>
#include <lumis/scene/live/still_frame.hpp>
#include <lumis/scene/live/live_ar_scene.hpp>
#include "support/synthetic_panorama.hpp"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <string>

namespace {

const std::string kScene = std::string(LUMIS_SOURCE_DIR) + "/samples/ar_room/scene.json";
const std::string kMaterials = std::string(LUMIS_SOURCE_DIR) + "/materials";

lumis::ArScene sceneWith(const std::string& material, std::vector<std::string> variant = {})
{
    lumis::ArScene scene = lumis::loadArScene(kScene, kMaterials);
    scene.objects.at(0).material = material;
    scene.objects.at(0).parameters.clear();
    scene.objects.at(0).variant = std::move(variant);
    return scene;
}

TEST(LiveArScene, TheDemandIsWhatTheMaterialsRead)
{
    {
        lumis::LiveArScene diffuse(sceneWith("lambert"), 64, 36);
        const lumis::PipelineDemand d = diffuse.demand(false);
        EXPECT_TRUE(d.lights);
        EXPECT_TRUE(d.ambient_sh);
        EXPECT_FALSE(d.environment);
        EXPECT_FALSE(d.glossy_environment);
        EXPECT_FALSE(d.camera_pose);
        EXPECT_TRUE(d.local_samples.empty());
        const lumis::PipelineDemand tracked = diffuse.demand(true);
        EXPECT_TRUE(tracked.camera_pose);
        EXPECT_TRUE(tracked.ar_frame);
    }
    {
        lumis::LiveArScene glossy(sceneWith("fresnel"), 64, 36);
        EXPECT_TRUE(glossy.demand(false).glossy_environment);
    }
    {
        lumis::LiveArScene glass(sceneWith("refraction"), 64, 36);
        EXPECT_TRUE(glass.demand(false).environment);
        EXPECT_FALSE(glass.demand(false).glossy_environment);
    }
    {
        lumis::LiveArScene local(sceneWith("blinn_phong", {"IBL_REFLECTION", "IBL_LOCAL"}), 64, 36);
        const lumis::PipelineDemand d = local.demand(false);
        EXPECT_FALSE(d.glossy_environment);
        ASSERT_EQ(d.local_samples.size(), 1u);
        // The unit sphere model scaled 1 at (0.3, 0.5, 0): its box, in world space.
        const lumis::Aabb& box = d.local_samples[0].bounds;
        EXPECT_NEAR(0.5 * (box.min.x + box.max.x), 0.3, 0.02);
        EXPECT_NEAR(0.5 * (box.min.y + box.max.y), 0.5, 0.02);
        EXPECT_GT(box.max.z, box.min.z);
    }
}

lumis::Frame stillFrame(const cv::Mat& rgb)
{
    lumis::Frame f;
    f.data = rgb;
    f.format = lumis::PixelFormat::RgbFloat;
    f.width = rgb.cols;
    f.height = rgb.rows;
    return f;
}

double meanAbsDifference(const cv::Mat& a, const cv::Mat& b)
{
    cv::Mat d;
    cv::absdiff(a, b, d);
    const cv::Scalar m = cv::mean(d), level = cv::mean(b);
    return (m[0] + m[1] + m[2]) / (level[0] + level[1] + level[2]);
}

TEST(LiveArScene, PipelineFramesDriveTheNodesAndTheCompositeFollowsAMovingLight)
{
    const lumis::ArScene description = sceneWith("lambert");
    const cv::Mat pano = lumis::loadPanorama(description.panorama).rgb;
    const cv::Mat camera = lumis::readLinearImage(description.frame).rgb;
    const int w = 240, h = 135;

    lumis::LiveArScene live(description, w, h);
    lumis::FramePipelineOptions options;
    options.filter_lights = false; // a jump of 90° in one frame: raw detections, no hysteresis
    lumis::FramePipeline pipeline(options);
    const lumis::Frame frame = stillFrame(pano);
    const lumis::FrameOutputs& out = pipeline.process(&frame, nullptr, live.demand(false));
    ASSERT_TRUE(out.lights_updated);
    ASSERT_GE(out.estimate.lights.size(), 1u);
    EXPECT_EQ(out.cube_map, nullptr); // a diffuse scene builds no cube map
    const glm::dvec3 lamp = out.estimate.lights[0].direction; // `out` is overwritten by the next frame
    live.apply(out);
    live.render(camera);
    const lumis::ArFrame first = live.render(camera);

    // The one-shot renderer (its own full-resolution detection) draws the same frame.
    const lumis::ArRenderResult reference = lumis::renderArScene(description, w, h);
    const double against_one_shot = meanAbsDifference(first.composite, reference.composite);
    EXPECT_LT(against_one_shot, 0.01) << "live vs one-shot composite";

    // The room turned by 90° about +Z (columns shifted by a quarter): the lamp, and so the
    // shadow, move; the composite changes where the shadow was and where it goes.
    cv::Mat turned;
    const int quarter = pano.cols / 4;
    cv::hconcat(pano.colRange(quarter, pano.cols), pano.colRange(0, quarter), turned);
    const lumis::Frame turned_frame = stillFrame(turned);
    const lumis::FrameOutputs& moved = pipeline.process(&turned_frame, nullptr, live.demand(false));
    ASSERT_TRUE(moved.lights_updated);
    ASSERT_GE(moved.estimate.lights.size(), 1u);
    const double turn = lumis::test::angleBetweenDeg(moved.estimate.lights[0].direction, lamp);
    // Two directions at elevation e, 90° apart in azimuth: cos(angle) = sin² e.
    const double e = lumis::equirect::radians(moved.estimate.lights[0].elevation_deg);
    EXPECT_NEAR(turn, lumis::equirect::degrees(std::acos(std::sin(e) * std::sin(e))), 0.5);
    live.apply(moved);
    const lumis::ArFrame second = live.render(camera);
    EXPECT_GT(meanAbsDifference(second.composite, first.composite), 0.002);
    // Where nothing virtual is, nor its shadow, the composite is the camera frame in both.
    EXPECT_LT(std::abs(first.composite.at<cv::Vec3f>(2, 2)[1] - second.composite.at<cv::Vec3f>(2, 2)[1]), 1e-4f);
}

} // namespace
