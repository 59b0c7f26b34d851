// A scene's estimate settings reach the pipeline (applyEstimateSettings: detection_ratio,
// min_power_fraction, light_pins), and `lumis render` obeys a pin: the AR room
// (samples/ar_room) rendered with a suppressing pin on its lamp has no light and no lamp
// shadow; a pin that moves the lamp moves the shadow.
#include <lumis/core/image/image_io.hpp>
#include <lumis/scene/document/commands.hpp>
#include <lumis/scene/document/document_file.hpp>
#include <lumis/scene/live/still_frame.hpp>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace {

const std::string kScene = std::string(LUMIS_SOURCE_DIR) + "/samples/ar_room/scene.json";
const std::string kMaterials = std::string(LUMIS_SOURCE_DIR) + "/materials";

TEST(EstimateSettings, ThresholdsAndPinsReachThePipelineOptions)
{
    lumis::EstimateSettings unset;
    lumis::FramePipelineOptions options = lumis::FramePipelineOptions::stillFrame(lumis::PinholeCamera{});
    const lumis::LightDetectionOptions defaults = options.detection;
    lumis::applyEstimateSettings(unset, options);
    EXPECT_EQ(options.detection.detection_ratio, defaults.detection_ratio); // unset: the pipeline's own
    EXPECT_EQ(options.detection.min_power_fraction, defaults.min_power_fraction);
    EXPECT_TRUE(options.light_pins.empty());

    lumis::EstimateSettings set;
    set.detection_ratio = 25.0;
    set.min_power_fraction = 0.02;
    lumis::LightPin pin;
    pin.suppress = true;
    pin.match_azimuth_deg = 40.0;
    set.light_pins = {pin, lumis::LightPin{}};
    lumis::applyEstimateSettings(set, options);
    EXPECT_EQ(options.detection.detection_ratio, 25.0);
    EXPECT_EQ(options.detection.min_power_fraction, 0.02);
    EXPECT_EQ(options.light_pins, set.light_pins);
}

void setSettings(lumis::SceneDocument& doc, const lumis::SceneSettings& settings)
{
    lumis::SetSettings command(settings);
    doc.apply(command); // checked as a scene file's settings are
}

cv::Mat luminance(const cv::Mat& rgb)
{
    cv::Mat y;
    cv::transform(rgb, y, cv::Matx13f(0.2126f, 0.7152f, 0.0722f));
    return y;
}

// Mean of composite ÷ camera frame over the path tracer's shadow region of the lamp: < 1 where
// the virtual sphere shadows the floor.
double shadowRatio(const lumis::ArRenderResult& r, const lumis::SceneDocument& doc)
{
    const cv::Mat camera = lumis::readLinearImage(doc.resolvePath(doc.settings().frame)).rgb;
    const cv::Mat region =
        cv::imread(std::string(LUMIS_DATA_DIR) + "/ar/ar_room_warm_lamp_ar_shadow_region.png", cv::IMREAD_GRAYSCALE) > 127;
    cv::Mat ratio;
    cv::divide(luminance(r.composite), luminance(camera) + 1e-6f, ratio);
    return cv::mean(ratio, region)[0];
}

TEST(EstimateSettings, RenderWithASuppressingPinLosesTheLampAndItsShadow)
{
    lumis::SceneDocument doc = lumis::loadSceneDocument(kScene, kMaterials);
    const lumis::ArRenderResult plain = lumis::renderArScene(doc);
    ASSERT_EQ(plain.estimate.lights.size(), 1u); // the warm lamp
    const lumis::Light lamp = plain.estimate.lights[0];

    lumis::SceneSettings settings = doc.settings();
    lumis::LightPin pin = lumis::pinOf(lamp);
    pin.suppress = true;
    settings.estimate.light_pins = {pin};
    setSettings(doc, settings);
    const lumis::ArRenderResult suppressed = lumis::renderArScene(doc);
    EXPECT_TRUE(suppressed.estimate.lights.empty());
    int by_user = 0;
    for (const lumis::RejectedLight& r : suppressed.estimate.rejected)
        by_user += r.reason == lumis::RejectionReason::Suppressed ? 1 : 0;
    EXPECT_EQ(by_user, 1);

    const double with_lamp = shadowRatio(plain, doc), without = shadowRatio(suppressed, doc);
    RecordProperty("shadow_ratio_with_lamp", std::to_string(with_lamp));
    RecordProperty("shadow_ratio_suppressed", std::to_string(without));
    EXPECT_LT(with_lamp, 0.8);            // the lamp's shadow is there
    EXPECT_GT(without, with_lamp + 0.1);  // and gone with the lamp

    // The lamp pinned 90° further round: lit from there, its shadow leaves the region.
    pin = lumis::pinOf(lamp);
    pin.azimuth_deg = lamp.azimuth_deg > 0.0 ? lamp.azimuth_deg - 90.0 : lamp.azimuth_deg + 90.0;
    settings.estimate.light_pins = {pin};
    setSettings(doc, settings);
    const lumis::ArRenderResult moved = lumis::renderArScene(doc);
    ASSERT_EQ(moved.estimate.lights.size(), 1u);
    EXPECT_NEAR(moved.estimate.lights[0].azimuth_deg, pin.azimuth_deg, 1e-9);
    EXPECT_DOUBLE_EQ(moved.estimate.lights[0].irradiance, lamp.irradiance);
    const double moved_ratio = shadowRatio(moved, doc);
    RecordProperty("shadow_ratio_moved", std::to_string(moved_ratio));
    EXPECT_GT(moved_ratio, with_lamp + 0.1);
}

} // namespace
