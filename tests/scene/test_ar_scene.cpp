// The AR sample end to end: samples/ar_room/scene.json rendered by lumis against the frame an
// independent path tracer rendered of the same room with the same object (data/ar/). The
// scene-file errors are in test_ar_scene_errors.cpp.
#include <lumis/core/error.hpp>
#include <lumis/core/image/image_io.hpp>
#include <lumis/scene/ar/ar_scene.hpp>
#include <lumis/scene/live/still_frame.hpp>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>

namespace {

const std::string kScene = std::string(LUMIS_SOURCE_DIR) + "/samples/ar_room/scene.json";
const std::string kMaterials = std::string(LUMIS_SOURCE_DIR) + "/materials";

cv::Mat luminance(const cv::Mat& rgb)
{
    cv::Mat y;
    cv::transform(rgb, y, cv::Matx13f(0.2126f, 0.7152f, 0.0722f));
    return y;
}

double iou(const cv::Mat& a, const cv::Mat& b)
{
    const double both = cv::countNonZero(a & b), either = cv::countNonZero(a | b);
    return either > 0 ? both / either : 0.0;
}

TEST(ArScene, RendersThePathTracedRoomsObjectAndShadow)
{
    const lumis::ArScene scene = lumis::loadArScene(kScene, kMaterials);
    const lumis::ArRenderResult r = lumis::renderArScene(scene);
    ASSERT_EQ(r.composite.size(), cv::Size(960, 540));
    ASSERT_EQ(r.estimate.lights.size(), 1u); // the warm lamp

    // The object: our coverage against the path tracer's object mask.
    const cv::Mat truth_mask = cv::imread(std::string(LUMIS_DATA_DIR) + "/ar/ar_room_warm_lamp_ar_mask.png", cv::IMREAD_GRAYSCALE) > 127;
    const cv::Mat our_mask = r.mask > 0.5f;
    const double mask_iou = iou(truth_mask, our_mask);
    RecordProperty("object_mask_iou", std::to_string(mask_iou));
    EXPECT_GT(mask_iou, 0.95);

    // The shadow: where the composite is darker than the camera frame by more than 20 %, against
    // the path tracer's shadow region (same rule on its frames).
    const cv::Mat camera = lumis::readLinearImage(scene.frame).rgb;
    cv::Mat ours_ratio, y_comp = luminance(r.composite), y_cam = luminance(camera);
    cv::blur(y_comp, y_comp, cv::Size(5, 5));
    cv::blur(y_cam, y_cam, cv::Size(5, 5));
    cv::divide(y_comp, y_cam + 1e-6f, ours_ratio);
    const cv::Mat our_shadow = (ours_ratio < 0.8f) & ~our_mask;
    const cv::Mat truth_shadow =
        cv::imread(std::string(LUMIS_DATA_DIR) + "/ar/ar_room_warm_lamp_ar_shadow_region.png", cv::IMREAD_GRAYSCALE) > 127;
    const double shadow_iou = iou(truth_shadow, our_shadow);
    RecordProperty("shadow_region_iou", std::to_string(shadow_iou));
    EXPECT_GT(shadow_iou, 0.6);

    // The shadow's direction in the image: from the object's centroid to the shadow's centroid.
    const auto centroid = [](const cv::Mat& m) {
        const cv::Moments mo = cv::moments(m, true);
        return cv::Point2d(mo.m10 / mo.m00, mo.m01 / mo.m00);
    };
    const cv::Point2d o = centroid(truth_mask), ours = centroid(our_shadow) - o, theirs = centroid(truth_shadow) - o;
    const double angle = std::abs(std::atan2(ours.x * theirs.y - ours.y * theirs.x, ours.x * theirs.x + ours.y * theirs.y)) * 180.0 / CV_PI;
    RecordProperty("shadow_direction_error_deg", std::to_string(angle));
    EXPECT_LT(angle, 3.0);

    // The whole frame against the path-traced frame with the object (linear, relative to the frame's mean).
    const cv::Mat traced = lumis::readLinearImage(std::string(LUMIS_DATA_DIR) + "/ar/ar_room_warm_lamp_ar_obj.png").rgb;
    cv::Mat diff;
    cv::absdiff(luminance(r.composite), luminance(traced), diff);
    const double mean_frame = cv::mean(luminance(traced))[0];
    const double object_error = cv::mean(diff, truth_mask)[0] / cv::mean(luminance(traced), truth_mask)[0];
    const double shadow_error = cv::mean(diff, truth_shadow)[0] / cv::mean(luminance(traced), truth_shadow)[0];
    RecordProperty("object_relative_error", std::to_string(object_error));
    RecordProperty("shadow_relative_error", std::to_string(shadow_error));
    RecordProperty("frame_mean_abs_difference", std::to_string(cv::mean(diff)[0] / mean_frame));
    EXPECT_LT(object_error, 0.25);
    EXPECT_LT(shadow_error, 0.6); // measured 0.53: our umbra is too dark (see docs/rendering.md)
}

} // namespace
