// The AR camera from an ArUco marker: synthetic, anti-aliased renders of a printed marker at known
// poses (support/marker_scene.hpp): a sweep of distances, tilts and yaws against the true pose;
// corner accuracy against cornerSubPix; the flip ambiguity; a marker leaving the frame; lens
// distortion; uneven light; the world convention, the lost / recovered states and bad frames.
#include <lumis/core/error.hpp>
#include <lumis/core/tracking/camera_intrinsics.hpp>
#include <lumis/core/tracking/marker_tracker.hpp>
#include "support/marker_scene.hpp"

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <string>
#include <vector>

namespace {

using lumis::TrackingState;
using namespace lumis::test::marker_scene;

cv::Matx33d toMatx(const glm::dquat& q)
{
    const glm::dmat3 m = glm::mat3_cast(q);
    cv::Matx33d r;
    for (int row = 0; row < 3; ++row)
        for (int col = 0; col < 3; ++col)
            r(row, col) = m[col][row];
    return r;
}

double rotationErrorDeg(const cv::Matx33d& a, const cv::Matx33d& b)
{
    const cv::Matx33d d = a * b.t();
    const double c = std::clamp((cv::trace(d) - 1.0) / 2.0, -1.0, 1.0);
    // acos is imprecise near 0: use the skew part as well.
    const double s = 0.5 * std::sqrt((d(2, 1) - d(1, 2)) * (d(2, 1) - d(1, 2)) + (d(0, 2) - d(2, 0)) * (d(0, 2) - d(2, 0)) +
                                     (d(1, 0) - d(0, 1)) * (d(1, 0) - d(0, 1)));
    return std::atan2(s, c) * 180.0 / kPi;
}

lumis::MarkerTrackerOptions rawOptions(double length_m = 0.12)
{
    lumis::MarkerTrackerOptions o;
    o.marker_length_m = length_m;
    o.smoothing.enabled = false;
    return o;
}

// ---------------------------------------------------------------------------------------------
// Tracker accuracy and conventions

// Rotation about the marker's in-plane axes is ill-conditioned at frontal views: a 1° tilt moves
// the corners by ~f s² / (4 d²) · 0.0175 px, 0.016 px for a 12 cm marker at 2 m, below the corner
// noise. So the far half of the sweep uses a 20 cm print (≥ 100 px wide), the near half 12 cm.
TEST(MarkerTracking, SweepOfDistancesTiltsAndYawsIsWithinOneDegreeAndOnePercent)
{
    double worst_rot = 0, worst_dist = 0, worst_pos = 0;
    std::string worst_rot_at, worst_dist_at;
    int views = 0;
    std::uint64_t seed = 1;
    for (double distance : {0.3, 0.5, 0.8, 1.2, 1.6, 2.0})
        for (double tilt : {0.0, 15.0, 30.0, 45.0, 60.0})
            for (double yaw : {0.0, 50.0, 130.0, 245.0}) {
                MarkerScene scene;
                scene.length_m = distance <= 1.2 ? 0.12 : 0.20;
                // Marker off the image centre, camera rolled a little: no symmetric special cases.
                const Pose truth = orbitPose(distance, tilt, yaw, 7.0 - 0.05 * yaw, {0.02 * distance, -0.015 * distance, 0});
                lumis::MarkerTracker tracker(testIntrinsics(), rawOptions(scene.length_m)); // no history
                const lumis::TrackingResult r = tracker.update(renderMarker(scene, truth, seed++), 0.0);
                const std::string at = "d=" + std::to_string(distance) + " tilt=" + std::to_string(tilt) +
                                       " yaw=" + std::to_string(yaw);
                ASSERT_EQ(r.state, TrackingState::Tracking) << at;
                EXPECT_EQ(r.marker_id, scene.id);
                const double rot = rotationErrorDeg(toMatx(r.raw_pose.rotation), truth.R);
                const glm::dvec3 t_true(truth.t[0], truth.t[1], truth.t[2]);
                const double dist = std::abs(glm::length(r.raw_pose.translation) - glm::length(t_true)) / glm::length(t_true);
                const double pos = glm::distance(r.raw_pose.translation, t_true) / glm::length(t_true);
                EXPECT_LE(rot, 1.0) << at;
                EXPECT_LE(dist, 0.01) << at;
                EXPECT_LE(pos, 0.01) << at;
                EXPECT_LT(r.reprojection_error_px, 0.5) << at;
                if (rot > worst_rot)
                    worst_rot = rot, worst_rot_at = at;
                if (dist > worst_dist)
                    worst_dist = dist, worst_dist_at = at;
                worst_pos = std::max(worst_pos, pos);
                ++views;
            }
    std::cout << "[ sweep    ] " << views << " views: worst rotation error " << worst_rot << " deg (" << worst_rot_at
              << "), worst distance error " << 100 * worst_dist << " % (" << worst_dist_at
              << "), worst position error " << 100 * worst_pos << " % of the distance\n";
    RecordProperty("worst_rotation_error_deg", std::to_string(worst_rot));
    RecordProperty("worst_distance_error_percent", std::to_string(100 * worst_dist));
}

// The corner error of the edge fit against ArUco's cornerSubPix alone, on the same frames.
TEST(MarkerTracking, EdgeFitCornersBeatCornerSubPix)
{
    const MarkerScene scene;
    const double h = scene.length_m / 2;
    const cv::Vec3d square[4] = {{-h, h, 0}, {h, h, 0}, {h, -h, 0}, {-h, -h, 0}};
    double worst[2] = {0, 0};
    std::uint64_t seed = 500;
    for (double distance : {0.4, 1.0, 1.8})
        for (double tilt : {0.0, 55.0}) {
            const Pose truth = orbitPose(distance, tilt, 40, 4);
            const cv::Mat frame = renderMarker(scene, truth, seed++);
            for (int refine = 0; refine < 2; ++refine) {
                lumis::MarkerTrackerOptions o = rawOptions();
                o.refine_corners_on_edges = refine == 1;
                const lumis::TrackingResult r = lumis::MarkerTracker(testIntrinsics(), o).update(frame, 0);
                ASSERT_EQ(r.state, TrackingState::Tracking);
                for (int i = 0; i < 4; ++i) {
                    const cv::Vec2d p = project(testIntrinsics().K, truth, square[i]);
                    worst[refine] = std::max(worst[refine], std::hypot(r.corners[static_cast<std::size_t>(i)].x - p[0],
                                                                       r.corners[static_cast<std::size_t>(i)].y - p[1]));
                }
            }
        }
    std::cout << "[ corners  ] worst corner error: cornerSubPix " << worst[0] << " px, edge fit " << worst[1] << " px\n";
    EXPECT_LT(worst[1], 0.1);
    EXPECT_LT(worst[1], 0.5 * worst[0]);
}

// Far and small (20 px), IPPE's two poses fit the corners about equally; a tracker that followed
// the marker there keeps the right one, one that starts there picks the mirrored one.
TEST(MarkerTracking, FlipAmbiguityIsResolvedByThePreviousPose)
{
    MarkerScene scene;
    scene.length_m = 0.05;
    lumis::MarkerTracker following(testIntrinsics(), rawOptions(scene.length_m));
    int flipped_fresh = 0;
    for (int i = 0; i <= 40; ++i) {
        const Pose truth = orbitPose(std::min(0.6 + 0.1 * i, 2.5), 20, 30, 5); // walks back, then stays
        const cv::Mat frame = renderMarker(scene, truth, 1000 + static_cast<std::uint64_t>(i));
        const lumis::TrackingResult r = following.update(frame, i / 30.0);
        ASSERT_EQ(r.frames_since_seen, 0) << i;
        EXPECT_LT(rotationErrorDeg(toMatx(r.raw_pose.rotation), truth.R), 5.0) << i;
        const lumis::TrackingResult fresh = lumis::MarkerTracker(testIntrinsics(), rawOptions(scene.length_m)).update(frame, 0);
        if (fresh.state == TrackingState::Tracking && rotationErrorDeg(toMatx(fresh.raw_pose.rotation), truth.R) > 20.0)
            ++flipped_fresh;
    }
    EXPECT_GT(flipped_fresh, 5); // the ambiguity is real in these frames
}

// Sliding out of view, the marker is either measured right or not at all: ArUco can find a marker
// whose paper leaves the frame by the inner outline of its border, ~10 px inside the true one.
TEST(MarkerTracking, NoWrongPoseWhileTheMarkerLeavesTheFrame)
{
    MarkerScene scene;
    scene.length_m = 0.2;
    int measured = 0, dropped = 0;
    for (double pan = 0; pan <= 44; pan += 4) {
        const Pose truth = panned(orbitPose(0.55, 10, 50, 3), pan);
        lumis::MarkerTracker tracker(testIntrinsics(), rawOptions(scene.length_m));
        const lumis::TrackingResult r = tracker.update(renderMarker(scene, truth, 77), 0);
        if (r.state != TrackingState::Tracking) {
            ++dropped;
            continue;
        }
        ++measured;
        const glm::dvec3 t_true(truth.t[0], truth.t[1], truth.t[2]);
        EXPECT_LT(glm::distance(r.raw_pose.translation, t_true) / glm::length(t_true), 0.01) << pan;
        EXPECT_LT(rotationErrorDeg(toMatx(r.raw_pose.rotation), truth.R), 1.0) << pan;
    }
    EXPECT_GT(measured, 3);
    EXPECT_GT(dropped, 3);
}

TEST(MarkerTracking, WorldIsTheMarkerFrameWithZUpXRightYTop)
{
    // Camera 1 m straight above the marker, the marker's top edge at the top of the image:
    // image right = world +X, image down = world −Y, optical axis = world −Z.
    const Pose truth{cv::Matx33d(1, 0, 0, 0, -1, 0, 0, 0, -1), cv::Vec3d(0, 0, 1)};
    lumis::MarkerTracker tracker(testIntrinsics(), rawOptions());
    const lumis::TrackingResult r = tracker.update(renderMarker({}, truth, 3), 0.0);
    ASSERT_EQ(r.state, TrackingState::Tracking);
    EXPECT_LT(rotationErrorDeg(toMatx(r.raw_pose.rotation), truth.R), 1.0);
    const glm::dvec3 centre = r.cameraCentre();
    EXPECT_NEAR(centre.x, 0, 0.01);
    EXPECT_NEAR(centre.y, 0, 0.01);
    EXPECT_NEAR(centre.z, 1, 0.01); // above the floor

    // The PinholeCamera projects the marker's (+X, +Y) corner onto ArUco's second (top-right) corner.
    const lumis::PinholeCamera& cam = r.camera;
    const glm::dvec3 corner = cam.rotation * glm::dvec3(0.06, 0.06, 0) + cam.translation;
    EXPECT_NEAR(cam.fx * corner.x / corner.z + cam.cx, r.corners[1].x, 0.2);
    EXPECT_NEAR(cam.fy * corner.y / corner.z + cam.cy, r.corners[1].y, 0.2);
    EXPECT_EQ(cam.width, kWidth);
    EXPECT_EQ(cam.height, kHeight);
    EXPECT_DOUBLE_EQ(cam.fy, 1002);
}

TEST(MarkerTracking, CameraCentreIsAboveTheFloorFromEveryTiltedView)
{
    for (double tilt : {10.0, 40.0, 70.0})
        for (double yaw : {20.0, 200.0}) {
            const Pose truth = orbitPose(0.9, tilt, yaw, 3.0);
            const cv::Vec3d c = -(truth.R.t() * truth.t);
            const glm::dvec3 c_true(c[0], c[1], c[2]);
            lumis::MarkerTracker tracker(testIntrinsics(), rawOptions());
            const lumis::TrackingResult r = tracker.update(renderMarker({}, truth, 11), 0.0);
            ASSERT_EQ(r.state, TrackingState::Tracking) << tilt << " " << yaw;
            EXPECT_GT(r.cameraCentre().z, 0.0);
            EXPECT_NEAR(r.cameraCentre().z, 0.9 * std::cos(rad(tilt)), 0.01);
            EXPECT_LT(glm::distance(r.cameraCentre(), c_true), 0.01);
        }
}

TEST(MarkerTracking, LostWhenTheMarkerLeavesTheViewAndRecoveredWhenItReturns)
{
    lumis::MarkerTrackerOptions options;
    options.marker_length_m = 0.12;
    options.lost_after_frames = 2;
    lumis::MarkerTracker tracker(testIntrinsics(), options);
    const Pose at = orbitPose(0.8, 35, 60);
    const Pose away = panned(at, 50); // the marker is ~50° off axis, outside the 65° wide view
    double time = 0;
    std::uint64_t seed = 100;
    lumis::TrackingResult r;
    for (int i = 0; i < 5; ++i)
        r = tracker.update(renderMarker({}, at, seed++), time += 1.0 / 30);
    ASSERT_EQ(r.state, TrackingState::Tracking);
    const lumis::RigidPose held = r.smoothed_pose;
    for (int i = 1; i <= 6; ++i) {
        r = tracker.update(renderMarker({}, away, seed++), time += 1.0 / 30);
        EXPECT_EQ(r.frames_since_seen, i);
        EXPECT_EQ(r.state, i <= 2 ? TrackingState::Tracking : TrackingState::Lost) << i;
        EXPECT_EQ(r.smoothed_pose.translation, held.translation); // held, not extrapolated
        EXPECT_EQ(r.camera.translation, held.translation);
    }
    r = tracker.update(renderMarker({}, at, seed++), time += 1.0 / 30);
    EXPECT_EQ(r.state, TrackingState::Tracking);
    EXPECT_EQ(r.frames_since_seen, 0);
    EXPECT_EQ(r.smoothed_pose.translation, r.raw_pose.translation); // smoothing restarted after Lost
    EXPECT_LT(rotationErrorDeg(toMatx(r.smoothed_pose.rotation), at.R), 1.0);
}

// The frame through a lens with barrel distortion: each distorted pixel samples the ideal render
// where its undistorted position falls.
cv::Mat distortFrame(const cv::Mat& ideal, const lumis::CameraIntrinsics& lens)
{
    std::vector<cv::Point2f> pixels, ideal_pixels;
    for (int y = 0; y < ideal.rows; ++y)
        for (int x = 0; x < ideal.cols; ++x)
            pixels.emplace_back(static_cast<float>(x), static_cast<float>(y));
    cv::undistortPoints(pixels, ideal_pixels, lens.K, lens.distortion, cv::noArray(), lens.K,
                        cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 20, 1e-6));
    const cv::Mat map = cv::Mat(ideal_pixels).reshape(2, ideal.rows);
    cv::Mat out;
    cv::remap(ideal, out, map, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(90));
    return out;
}

TEST(MarkerTracking, LensDistortionIsRemovedBeforeThePose)
{
    lumis::CameraIntrinsics lens = testIntrinsics();
    lens.distortion = {-0.28, 0.09, 0.0005, -0.0003, 0}; // a wide webcam: ~90 px at the frame corners
    // The marker towards a frame corner, where the distortion is largest.
    const Pose truth = orbitPose(0.9, 35, 120, 4, {-0.22, 0.12, 0});
    const cv::Mat frame = distortFrame(renderMarker({}, truth, 21), lens);
    const glm::dvec3 t_true(truth.t[0], truth.t[1], truth.t[2]);
    const lumis::TrackingResult r = lumis::MarkerTracker(lens, rawOptions()).update(frame, 0);
    ASSERT_EQ(r.state, TrackingState::Tracking);
    const double rot = rotationErrorDeg(toMatx(r.raw_pose.rotation), truth.R);
    const double pos = glm::distance(r.raw_pose.translation, t_true) / glm::length(t_true);
    EXPECT_LT(rot, 1.0);
    EXPECT_LT(pos, 0.01);
    // The reported corners are frame (distorted) pixels: project the true corner through the lens.
    std::vector<cv::Point2d> corner;
    cv::projectPoints(std::vector<cv::Point3d>{{-0.06, 0.06, 0}}, cv::Mat(truth.R), cv::Mat(truth.t), lens.K,
                      lens.distortion, corner);
    EXPECT_LT(std::hypot(r.corners[0].x - corner[0].x, r.corners[0].y - corner[0].y), 0.3);
    // Ignoring the distortion is measurably wrong on the same frame: the test sees the lens.
    const lumis::TrackingResult pinhole = lumis::MarkerTracker(testIntrinsics(), rawOptions()).update(frame, 0);
    ASSERT_EQ(pinhole.state, TrackingState::Tracking);
    const double rot_pinhole = rotationErrorDeg(toMatx(pinhole.raw_pose.rotation), truth.R);
    std::cout << "[ lens     ] rotation error " << rot << " deg with the distortion, " << rot_pinhole << " deg without\n";
    EXPECT_GT(rot_pinhole, 3 * std::max(rot, 0.1));
}

// A light falling off across the floor (gain 1.3 → 0.4 over the frame, ~±10 % across the marker):
// the corners and the pose stay put.
TEST(MarkerTracking, UnevenLightDoesNotMoveTheCorners)
{
    const MarkerScene scene;
    const double h = scene.length_m / 2;
    double worst_corner = 0, worst_rot = 0;
    std::uint64_t seed = 300;
    for (double tilt : {10.0, 50.0})
        for (double yaw : {20.0, 160.0}) {
            const Pose truth = orbitPose(0.6, tilt, yaw, 3);
            cv::Mat frame = renderMarker(scene, truth, seed++), lit;
            cv::Mat gain(frame.size(), CV_32F);
            for (int y = 0; y < gain.rows; ++y)
                for (int x = 0; x < gain.cols; ++x)
                    gain.at<float>(y, x) = static_cast<float>(1.3 - 0.6 * x / kWidth - 0.3 * y / kHeight);
            frame.convertTo(lit, CV_32F);
            cv::Mat(lit.mul(gain)).convertTo(frame, CV_8U);
            const lumis::TrackingResult r = lumis::MarkerTracker(testIntrinsics(), rawOptions()).update(frame, 0);
            ASSERT_EQ(r.state, TrackingState::Tracking);
            const cv::Vec3d square[4] = {{-h, h, 0}, {h, h, 0}, {h, -h, 0}, {-h, -h, 0}};
            for (std::size_t i = 0; i < 4; ++i) {
                const cv::Vec2d p = project(testIntrinsics().K, truth, square[i]);
                worst_corner = std::max(worst_corner, std::hypot(r.corners[i].x - p[0], r.corners[i].y - p[1]));
            }
            worst_rot = std::max(worst_rot, rotationErrorDeg(toMatx(r.raw_pose.rotation), truth.R));
        }
    std::cout << "[ light    ] uneven light: worst corner error " << worst_corner << " px, rotation " << worst_rot << " deg\n";
    EXPECT_LT(worst_corner, 0.1);
    EXPECT_LT(worst_rot, 0.5);
}

TEST(MarkerTracking, BlackAndMarkerlessFramesAreAStateNotAnException)
{
    lumis::MarkerTracker tracker(testIntrinsics(), rawOptions());
    const cv::Mat black = cv::Mat::zeros(kHeight, kWidth, CV_8UC1);
    lumis::TrackingResult r;
    ASSERT_NO_THROW(r = tracker.update(black, 0.0));
    EXPECT_EQ(r.state, TrackingState::NeverSeen);
    EXPECT_EQ(r.marker_id, -1);
    ASSERT_NO_THROW(r = tracker.update(cv::Mat(kHeight, kWidth, CV_8UC3, cv::Scalar(255, 255, 255)), 0.1));
    EXPECT_EQ(r.state, TrackingState::NeverSeen);
    r = tracker.update(renderMarker({}, orbitPose(1.0, 20, 0), 5), 0.2);
    EXPECT_EQ(r.state, TrackingState::Tracking);
    tracker.reset();
    r = tracker.update(black, 0.3);
    EXPECT_EQ(r.state, TrackingState::NeverSeen);
}

TEST(MarkerTracking, RgbAndRgbaFramesGiveTheGrayFramesPose)
{
    const cv::Mat gray = renderMarker({}, orbitPose(0.7, 30, 80), 9);
    cv::Mat rgb, rgba;
    cv::cvtColor(gray, rgb, cv::COLOR_GRAY2RGB);
    cv::cvtColor(gray, rgba, cv::COLOR_GRAY2RGBA);
    lumis::MarkerTracker a(testIntrinsics(), rawOptions()), b(testIntrinsics(), rawOptions()),
        c(testIntrinsics(), rawOptions());
    const lumis::TrackingResult ra = a.update(gray, 0), rb = b.update(rgb, 0), rc = c.update(rgba, 0);
    ASSERT_EQ(ra.state, TrackingState::Tracking);
    EXPECT_EQ(ra.raw_pose.translation, rb.raw_pose.translation);
    EXPECT_EQ(ra.raw_pose.translation, rc.raw_pose.translation);
}

TEST(MarkerTracking, FollowsOnlyTheRequestedMarkerId)
{
    const cv::Mat frame = renderMarker({}, orbitPose(0.7, 30, 80), 9); // id 7
    lumis::MarkerTrackerOptions other = rawOptions(), same = rawOptions();
    other.marker_id = 3;
    same.marker_id = 7;
    EXPECT_EQ(lumis::MarkerTracker(testIntrinsics(), other).update(frame, 0).state, TrackingState::NeverSeen);
    const lumis::TrackingResult r = lumis::MarkerTracker(testIntrinsics(), same).update(frame, 0);
    EXPECT_EQ(r.state, TrackingState::Tracking);
    EXPECT_EQ(r.marker_id, 7);
}

TEST(MarkerTracking, BadFramesAndOptionsThrowLumisError)
{
    lumis::MarkerTracker tracker(testIntrinsics(), rawOptions());
    EXPECT_THROW(tracker.update(cv::Mat(), 0), lumis::Error);
    EXPECT_THROW(tracker.update(cv::Mat::zeros(kHeight, kWidth, CV_32FC1), 0), lumis::Error);
    EXPECT_THROW(tracker.update(cv::Mat::zeros(kHeight, kWidth, CV_16UC1), 0), lumis::Error);
    EXPECT_THROW(tracker.update(cv::Mat::zeros(480, 640, CV_8UC1), 0), lumis::Error);
    EXPECT_THROW(tracker.update(cv::Mat::zeros(kHeight, kWidth, CV_8UC1), std::nan("")), lumis::Error);
    lumis::MarkerTrackerOptions bad = rawOptions();
    bad.marker_length_m = 0;
    EXPECT_THROW(lumis::MarkerTracker(testIntrinsics(), bad), lumis::Error);
    bad = rawOptions();
    bad.lost_after_frames = -1;
    EXPECT_THROW(lumis::MarkerTracker(testIntrinsics(), bad), lumis::Error);
    bad = rawOptions();
    bad.smoothing.max_lag_m = 0;
    EXPECT_THROW(lumis::MarkerTracker(testIntrinsics(), bad), lumis::Error);
    lumis::CameraIntrinsics no_focal = testIntrinsics();
    no_focal.K(0, 0) = 0;
    EXPECT_THROW(lumis::MarkerTracker(no_focal, rawOptions()), lumis::Error);
}

} // namespace
