// The AR camera from an ArUco marker: synthetic, anti-aliased renders of a printed marker at known
// poses (a sweep of distances, tilts and yaws against the true pose), the world convention, the
// lost / recovered states and bad frames; the intrinsics files (round trips, the forms OpenCV and
// ROS write, every error) and scaledTo; the pose filter (jitter, bounded lag, reset, determinism).
#include "core/error.hpp"
#include "core/tracking/camera_intrinsics.hpp"
#include "core/tracking/marker_tracker.hpp"
#include "core/tracking/pose_filter.hpp"
#include "support/temp_dir.hpp"

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <gtest/gtest.h>
#include <opencv2/aruco.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace {

using lumis::TrackingState;
using lumis::test::TempDir;

constexpr double kPi = 3.14159265358979323846;
constexpr int kWidth = 1280, kHeight = 720;
double rad(double deg) { return deg * kPi / 180.0; }

lumis::CameraIntrinsics testIntrinsics()
{
    lumis::CameraIntrinsics c;
    c.K = cv::Matx33d(1000, 0, 641.3, 0, 1002, 357.8, 0, 0, 1);
    c.width = kWidth;
    c.height = kHeight;
    return c;
}

// ---------------------------------------------------------------------------------------------
// Synthetic scene: a printed marker (black square of side `length_m`, 1.5 cells of white paper
// around it) on the floor, world = marker frame, seen by a camera with testIntrinsics().

struct Pose { // world → camera, x_cam = R x + t
    cv::Matx33d R;
    cv::Vec3d t;
};

// A camera `distance_m` from `aim`, its optical axis `tilt_deg` from straight down, coming from
// azimuth `yaw_deg` (from +X towards +Y), the far side of the floor at the top of the image, then
// rolled about its optical axis.
Pose orbitPose(double distance_m, double tilt_deg, double yaw_deg, double roll_deg = 0, cv::Vec3d aim = {})
{
    const double th = rad(tilt_deg), ps = rad(yaw_deg);
    const cv::Vec3d h(-std::cos(ps), -std::sin(ps), 0), z(0, 0, 1); // towards the marker, horizontal
    const cv::Vec3d forward = std::sin(th) * h - std::cos(th) * z;
    const cv::Vec3d up = std::cos(th) * h + std::sin(th) * z;
    const cv::Vec3d centre = aim - distance_m * forward;
    cv::Vec3d y_cam = -up, z_cam = forward, x_cam = y_cam.cross(z_cam);
    const double r = rad(roll_deg);
    const cv::Vec3d x_rolled = std::cos(r) * x_cam + std::sin(r) * y_cam;
    y_cam = z_cam.cross(x_rolled);
    x_cam = x_rolled;
    Pose p;
    p.R = cv::Matx33d(x_cam[0], x_cam[1], x_cam[2], y_cam[0], y_cam[1], y_cam[2], z_cam[0], z_cam[1], z_cam[2]);
    p.t = -(p.R * centre);
    return p;
}

// The same camera turned about its own vertical axis (a pan), e.g. to look away from the marker.
Pose panned(const Pose& p, double pan_deg)
{
    const double a = rad(pan_deg);
    const cv::Matx33d q(std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a));
    return {q * p.R, q * p.t};
}

struct MarkerScene {
    double length_m = 0.12;
    int id = 7;
    int supersample = 4;
    double noise_sigma = 2.0; // gray levels
    float black = 25, white = 230, background = 90;
};

cv::Vec2d project(const cv::Matx33d& K, const Pose& p, const cv::Vec3d& x)
{
    const cv::Vec3d c = K * (p.R * x + p.t);
    return {c[0] / c[2], c[1] / c[2]};
}

// Renders the marker with the plane homography H = K [r1 r2 t] at `supersample`× inside the
// paper's bounding box, area-averages it down (pixel centres kept exact) and adds noise.
cv::Mat renderMarker(const MarkerScene& scene, const Pose& pose, std::uint64_t seed)
{
    const cv::Matx33d K = testIntrinsics().K;
    const int s = scene.supersample;
    const double L = scene.length_m;
    // Texture resolution about that of the supersampled image, cells of an even number of texels.
    double side_px = 0;
    for (int i = 0; i < 4; ++i) {
        const cv::Vec3d a((i == 1 || i == 2) ? L / 2 : -L / 2, i < 2 ? L / 2 : -L / 2, 0);
        const cv::Vec3d b((i == 0 || i == 1) ? L / 2 : -L / 2, (i == 0 || i == 3) ? L / 2 : -L / 2, 0);
        side_px = std::max(side_px, cv::norm(project(K, pose, a) - project(K, pose, b)));
    }
    const int cell = 2 * std::clamp(static_cast<int>(std::ceil(s * side_px / 12.0)), 1, 100);
    const int side = 6 * cell, quiet = 3 * cell / 2;
    cv::Mat code, tex;
    cv::aruco::drawMarker(cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50), scene.id, side, code, 1);
    code.convertTo(tex, CV_32F, (scene.white - scene.black) / 255.0, scene.black);
    cv::copyMakeBorder(tex, tex, quiet, quiet, quiet, quiet, cv::BORDER_CONSTANT, cv::Scalar(scene.white));

    cv::Mat image(kHeight, kWidth, CV_32F, cv::Scalar(scene.background));
    // The paper's corners bound the region to render; all must be in front of the camera.
    const double paper = L / 2 + quiet * L / side;
    double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
    for (int i = 0; i < 4; ++i) {
        const cv::Vec3d x((i & 1) ? paper : -paper, (i & 2) ? paper : -paper, 0);
        EXPECT_GT((pose.R * x + pose.t)[2], 0.05) << "test scene: paper behind the camera";
        const cv::Vec2d u = project(K, pose, x);
        x0 = std::min(x0, u[0]), y0 = std::min(y0, u[1]), x1 = std::max(x1, u[0]), y1 = std::max(y1, u[1]);
    }
    const cv::Rect roi = cv::Rect(cv::Point(static_cast<int>(std::floor(std::max(x0, -1e5))) - 2,
                                            static_cast<int>(std::floor(std::max(y0, -1e5))) - 2),
                                  cv::Point(static_cast<int>(std::ceil(std::min(x1, 1e5))) + 3,
                                            static_cast<int>(std::ceil(std::min(y1, 1e5))) + 3)) &
                         cv::Rect(0, 0, kWidth, kHeight);
    if (roi.area() > 0) {
        // Texel (i, j) → marker plane (X, Y, 1); the marker spans texels [quiet − ½, quiet + side − ½].
        const double k = L / side;
        const cv::Matx33d A(k, 0, (0.5 - quiet) * k - L / 2, 0, -k, L / 2 - (0.5 - quiet) * k, 0, 0, 1);
        const cv::Matx33d P(pose.R(0, 0), pose.R(0, 1), pose.t[0], pose.R(1, 0), pose.R(1, 1), pose.t[1],
                            pose.R(2, 0), pose.R(2, 1), pose.t[2]);
        // Low-res pixel u is the average of high-res pixels s·u … s·u + s − 1, centred at s·u + (s − 1)/2.
        const cv::Matx33d S(s, 0, -s * roi.x + (s - 1) / 2.0, 0, s, -s * roi.y + (s - 1) / 2.0, 0, 0, 1);
        cv::Mat fine, coarse;
        cv::warpPerspective(tex, fine, cv::Mat(S * K * P * A), cv::Size(s * roi.width, s * roi.height),
                            cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(scene.background));
        cv::resize(fine, coarse, roi.size(), 0, 0, cv::INTER_AREA);
        coarse.copyTo(image(roi));
    }
    cv::Mat noise(image.size(), CV_32F);
    cv::RNG rng(seed);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, scene.noise_sigma);
    cv::Mat out;
    cv::Mat(image + noise).convertTo(out, CV_8U);
    return out;
}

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
    int flipped_fresh = 0, measured = 0;
    for (int i = 0; i <= 40; ++i) {
        const Pose truth = orbitPose(std::min(0.6 + 0.1 * i, 2.5), 20, 30, 5); // walks back, then stays
        const cv::Mat frame = renderMarker(scene, truth, 1000 + static_cast<std::uint64_t>(i));
        const lumis::TrackingResult r = following.update(frame, i / 30.0);
        ASSERT_EQ(r.frames_since_seen, 0) << i;
        ++measured;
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
    for (double pan = 0; pan <= 44; pan += 2) {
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


// ---------------------------------------------------------------------------------------------
// Camera intrinsics files

void writeText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

// What OpenCV's calibration sample (samples/cpp/calibration.cpp) writes, extra keys included.
const char* kOpenCvSampleYaml = R"(%YAML:1.0
---
calibration_time: "Tue 02 Jan 2024 10:00:00 UTC"
nframes: 25
image_width: 1280
image_height: 720
board_width: 9
board_height: 6
square_size: 2.5000000000000001e-02
flags: 0
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 9.8512e+02, 0., 6.3871e+02, 0., 9.8633e+02, 3.5522e+02, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 5
   cols: 1
   dt: d
   data: [ -1.2e-01, 8.5e-02, 1.0e-04, -2.0e-04, -3.1e-02 ]
avg_reprojection_error: 3.1e-01
)";

TEST(CameraIntrinsics, ReadsWhatOpenCvsCalibrationSampleWrites)
{
    TempDir dir;
    writeText(dir.file("calib.yml"), kOpenCvSampleYaml);
    const lumis::CameraIntrinsics c = lumis::readCameraIntrinsics(dir.file("calib.yml"));
    EXPECT_EQ(c.width, 1280);
    EXPECT_EQ(c.height, 720);
    EXPECT_DOUBLE_EQ(c.fx(), 985.12);
    EXPECT_DOUBLE_EQ(c.fy(), 986.33);
    EXPECT_DOUBLE_EQ(c.cx(), 638.71);
    EXPECT_DOUBLE_EQ(c.cy(), 355.22);
    ASSERT_EQ(c.distortion.size(), 5u);
    EXPECT_DOUBLE_EQ(c.distortion[0], -0.12);
    EXPECT_DOUBLE_EQ(c.distortion[4], -0.031);
}

TEST(CameraIntrinsics, ReadsKAndDListsAndRosStyleMatrices)
{
    TempDir dir;
    writeText(dir.file("kd.yaml"), "%YAML:1.0\nimage_width: 640\nimage_height: 480\n"
                                   "K: [ 500, 0, 319.5, 0, 501, 239.5, 0, 0, 1 ]\nD: [ 0.1, -0.2, 0, 0 ]\n");
    const lumis::CameraIntrinsics kd = lumis::readCameraIntrinsics(dir.file("kd.yaml"));
    EXPECT_DOUBLE_EQ(kd.fy(), 501);
    EXPECT_DOUBLE_EQ(kd.cx(), 319.5);
    EXPECT_EQ(kd.distortion, (std::vector<double>{0.1, -0.2, 0, 0}));

    writeText(dir.file("ros.yaml"), "%YAML:1.0\nimage_width: 640\nimage_height: 480\ncamera_name: cam\n"
                                    "camera_matrix:\n  rows: 3\n  cols: 3\n  data: [500, 0, 320, 0, 500, 240, 0, 0, 1]\n"
                                    "distortion_model: plumb_bob\n"
                                    "distortion_coefficients:\n  rows: 1\n  cols: 5\n  data: [0.1, -0.2, 0, 0, 0]\n");
    const lumis::CameraIntrinsics ros = lumis::readCameraIntrinsics(dir.file("ros.yaml"));
    EXPECT_DOUBLE_EQ(ros.cy(), 240);
    EXPECT_EQ(ros.distortion.size(), 5u);

    writeText(dir.file("none.yml"), "%YAML:1.0\nimage_width: 640\nimage_height: 480\nK: [500, 0, 320, 0, 500, 240, 0, 0, 1]\n");
    EXPECT_TRUE(lumis::readCameraIntrinsics(dir.file("none.yml")).distortion.empty()); // none = no distortion
}

TEST(CameraIntrinsics, RoundTripsThroughYamlJsonAndXmlExactly)
{
    TempDir dir;
    lumis::CameraIntrinsics c = testIntrinsics();
    c.K(0, 0) = 1000.0 / 3.0; // not representable in short decimals
    c.K(0, 1) = 0.25;         // skew survives too
    c.distortion = {-0.123456789012345, 0.0876, 1e-5, -2e-4, -0.03, 0.001, 0.002, 0.003};
    for (const char* name : {"c.yml", "c.yaml", "c.json", "c.xml", "C.JSON"}) {
        lumis::writeCameraIntrinsics(dir.file(name), c);
        const lumis::CameraIntrinsics back = lumis::readCameraIntrinsics(dir.file(name));
        EXPECT_EQ(back.K, c.K) << name;
        EXPECT_EQ(back.distortion, c.distortion) << name;
        EXPECT_EQ(back.width, c.width) << name;
        EXPECT_EQ(back.height, c.height) << name;
    }
    std::ifstream json(dir.file("c.json"));
    const std::string text((std::istreambuf_iterator<char>(json)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("\"camera_matrix\""), std::string::npos);
    EXPECT_NE(text.find("\"distortion_coefficients\""), std::string::npos);
    c.distortion.clear(); // written without the key, read back as none
    lumis::writeCameraIntrinsics(dir.file("nodist.yml"), c);
    EXPECT_TRUE(lumis::readCameraIntrinsics(dir.file("nodist.yml")).distortion.empty());
}

// The message names the file and what is wrong in it.
void expectReadError(const std::string& path, const std::vector<std::string>& needles)
{
    try {
        lumis::readCameraIntrinsics(path);
        ADD_FAILURE() << path << ": no error";
    } catch (const lumis::Error& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find(path), std::string::npos) << message;
        for (const std::string& n : needles)
            EXPECT_NE(message.find(n), std::string::npos) << "'" << n << "' not in: " << message;
    }
}

TEST(CameraIntrinsics, EveryBadFileIsALumisErrorNamingTheFileAndKey)
{
    TempDir dir;
    const std::string head = "%YAML:1.0\nimage_width: 640\nimage_height: 480\n";
    const std::string dist = "distortion_coefficients: [0.1, 0, 0, 0, 0]\n";
    struct Case {
        const char* name;
        std::string text;
        std::vector<std::string> needles;
    };
    const std::vector<Case> cases = {
        {"garbage.yml", "%YAML:1.0\ncamera_matrix: [ 1, 2\n", {"not a valid"}},
        {"no_k.yml", head + dist, {"camera_matrix"}},
        {"k_2x3.yml", head + "camera_matrix: !!opencv-matrix\n  rows: 2\n  cols: 3\n  dt: d\n  data: [1,0,0,0,1,0]\n",
         {"camera_matrix", "2x3", "3x3"}},
        {"k_8.yml", head + "K: [500, 0, 320, 0, 500, 240, 0, 0]\n", {"K", "3x3"}},
        {"k_text.yml", head + "camera_matrix: \"pinhole\"\n", {"camera_matrix"}},
        {"k_word.yml", head + "camera_matrix: [500, 0, 320, 0, fx, 240, 0, 0, 1]\n", {"camera_matrix", "not a number"}},
        {"fx_neg.yml", head + "camera_matrix: [-500, 0, 320, 0, 500, 240, 0, 0, 1]\n", {"focal length"}},
        {"fy_zero.yml", head + "camera_matrix: [500, 0, 320, 0, 0, 240, 0, 0, 1]\n", {"focal length"}},
        {"k_nan.yml", head + "camera_matrix: [500, 0, .Nan, 0, 500, 240, 0, 0, 1]\n", {"camera_matrix", "non-finite"}},
        {"k_transposed.yml", head + "camera_matrix: [500, 0, 0, 0, 500, 0, 320, 240, 1]\n", {"camera_matrix", "transposed"}},
        {"d_3.yml", head + "K: [500, 0, 320, 0, 500, 240, 0, 0, 1]\nD: [0.1, 0.2, 0.3]\n", {"distortion_coefficients", "3"}},
        {"d_nan.yml", head + "K: [500, 0, 320, 0, 500, 240, 0, 0, 1]\nD: [0.1, .Nan, 0, 0, 0]\n", {"distortion_coefficients"}},
        {"d_2d.yml", head + "K: [500, 0, 320, 0, 500, 240, 0, 0, 1]\n"
                     "D: !!opencv-matrix\n  rows: 2\n  cols: 2\n  dt: d\n  data: [0,0,0,0]\n", {"D", "one row"}},
        {"no_width.yml", "%YAML:1.0\nimage_height: 480\nK: [500, 0, 320, 0, 500, 240, 0, 0, 1]\n", {"image_width"}},
        {"height_0.yml", "%YAML:1.0\nimage_width: 640\nimage_height: 0\nK: [500, 0, 320, 0, 500, 240, 0, 0, 1]\n",
         {"image_height"}},
        {"width_frac.yml", "%YAML:1.0\nimage_width: 640.5\nimage_height: 480\nK: [500, 0, 320, 0, 500, 240, 0, 0, 1]\n",
         {"image_width"}},
        {"bad.json", "{ \"image_width\": 640, \"image_height\": 480, \"camera_matrix\": [1, 2, 3] }", {"camera_matrix", "3x3"}},
    };
    for (const Case& c : cases) {
        writeText(dir.file(c.name), c.text);
        SCOPED_TRACE(c.name);
        expectReadError(dir.file(c.name), c.needles);
    }
    expectReadError(dir.file("missing.yml"), {"no such calibration file"});
    expectReadError(dir.path().string(), {"no such calibration file"}); // a directory

    EXPECT_THROW(lumis::writeCameraIntrinsics(dir.file("c.txt"), testIntrinsics()), lumis::Error);
    EXPECT_THROW(lumis::writeCameraIntrinsics(dir.file("no/such/dir/c.yml"), testIntrinsics()), lumis::Error);
    lumis::CameraIntrinsics invalid = testIntrinsics();
    invalid.width = 0;
    EXPECT_THROW(lumis::writeCameraIntrinsics(dir.file("c.yml"), invalid), lumis::Error);
}

TEST(CameraIntrinsics, ScaledToKeepsThePixelGridOfAResizedImage)
{
    lumis::CameraIntrinsics c = testIntrinsics();
    c.distortion = {0.1, -0.05, 0, 0, 0};
    const lumis::CameraIntrinsics half = c.scaledTo(640, 360);
    EXPECT_DOUBLE_EQ(half.fx(), 500);
    EXPECT_DOUBLE_EQ(half.fy(), 501);
    EXPECT_DOUBLE_EQ(half.cx(), (641.3 + 0.5) / 2 - 0.5); // edges at −½ and W − ½ scale, not centres
    EXPECT_DOUBLE_EQ(half.cy(), (357.8 + 0.5) / 2 - 0.5);
    EXPECT_EQ(half.width, 640);
    EXPECT_EQ(half.height, 360);
    EXPECT_EQ(half.distortion, c.distortion);
    // A point's pixel in the half-size image is where the 2×2 block holding it averages to.
    const cv::Vec3d x(0.3, -0.2, 1.7);
    const cv::Vec3d p = c.K * x, q = half.K * x;
    EXPECT_NEAR(q[0] / q[2], (p[0] / p[2] + 0.5) / 2 - 0.5, 1e-9);
    EXPECT_NEAR(q[1] / q[2], (p[1] / p[2] + 0.5) / 2 - 0.5, 1e-9);
    const lumis::CameraIntrinsics back = half.scaledTo(1280, 720);
    for (int i = 0; i < 9; ++i)
        EXPECT_NEAR(back.K.val[i], c.K.val[i], 1e-9);
    EXPECT_NO_THROW(c.scaledTo(1920, 1080));
    EXPECT_THROW(c.scaledTo(640, 480), lumis::Error); // 4:3 from 16:9: a crop, not a resize
    EXPECT_THROW(c.scaledTo(0, 360), lumis::Error);
    EXPECT_THROW(c.scaledTo(640, -1), lumis::Error);
}

// ---------------------------------------------------------------------------------------------
// Pose filter

glm::dquat smallRotation(const glm::dvec3& axis_angle_rad)
{
    const double a = glm::length(axis_angle_rad);
    return a < 1e-15 ? glm::dquat(1, 0, 0, 0) : glm::angleAxis(a, axis_angle_rad / a);
}

const lumis::RigidPose kStatic{glm::normalize(glm::dquat(0.9, 0.3, -0.2, 0.25)), glm::dvec3(0.05, -0.1, 0.9)};

TEST(PoseFilter, ReducesTheJitterOfANoisyStaticPose)
{
    lumis::PoseFilter filter; // the defaults the tracker uses
    std::mt19937 rng(42);
    std::normal_distribution<double> t_noise(0.0, 0.001), r_noise(0.0, rad(0.3)); // 1 mm, 0.3° per axis
    double raw_t = 0, raw_r = 0, out_t = 0, out_r = 0;
    int n = 0;
    for (int i = 0; i < 900; ++i) {
        lumis::RigidPose m = kStatic;
        m.translation += glm::dvec3(t_noise(rng), t_noise(rng), t_noise(rng));
        m.rotation = smallRotation({r_noise(rng), r_noise(rng), r_noise(rng)}) * m.rotation;
        const lumis::RigidPose f = filter.update(m, i / 30.0);
        if (i < 30)
            continue; // settled after a second
        const double mt = glm::distance(m.translation, kStatic.translation), ft = glm::distance(f.translation, kStatic.translation);
        const double mr = lumis::rotationAngleDeg(m.rotation, kStatic.rotation), fr = lumis::rotationAngleDeg(f.rotation, kStatic.rotation);
        raw_t += mt * mt, out_t += ft * ft, raw_r += mr * mr, out_r += fr * fr;
        ++n;
    }
    raw_t = std::sqrt(raw_t / n), out_t = std::sqrt(out_t / n), raw_r = std::sqrt(raw_r / n), out_r = std::sqrt(out_r / n);
    std::cout << "[ jitter   ] 30 fps, defaults: translation RMS " << 1000 * raw_t << " mm -> " << 1000 * out_t
              << " mm, rotation RMS " << raw_r << " deg -> " << out_r << " deg\n";
    EXPECT_LT(out_t, 0.6 * raw_t);
    EXPECT_LT(out_r, 0.6 * raw_r);
}

TEST(PoseFilter, LagStaysBoundedOnAMovingPose)
{
    lumis::PoseFilterOptions options;
    options.time_constant_s = 0.2; // heavy smoothing: the bound, not the smoothing, limits the lag
    lumis::PoseFilter filter(options);
    double worst_m = 0, worst_deg = 0;
    for (int i = 0; i < 120; ++i) {
        const double time = i / 30.0;
        lumis::RigidPose m;
        m.translation = glm::dvec3(0.4 * time, 0.1 * std::sin(3 * time), 1.0); // 0.4 m/s and more
        m.rotation = glm::angleAxis(rad(90.0 * time), glm::normalize(glm::dvec3(0.2, 1, 0.1)));
        const lumis::RigidPose f = filter.update(m, time);
        EXPECT_FALSE(i > 0 && filter.lastUpdateRestarted()) << i;
        worst_m = std::max(worst_m, glm::distance(f.translation, m.translation));
        worst_deg = std::max(worst_deg, lumis::rotationAngleDeg(f.rotation, m.rotation));
    }
    EXPECT_LE(worst_m, options.max_lag_m + 1e-12);
    EXPECT_LE(worst_deg, options.max_lag_deg + 1e-9);
    EXPECT_GT(worst_m, 0.9 * options.max_lag_m); // the bound was reached, so it was what held the lag
    EXPECT_GT(worst_deg, 0.9 * options.max_lag_deg);
}

TEST(PoseFilter, AJumpRestartsTheFilterAtTheMeasurement)
{
    lumis::PoseFilter filter;
    for (int i = 0; i < 30; ++i)
        filter.update(kStatic, i / 30.0);
    lumis::RigidPose step = kStatic; // 3 mm: smoothed, within the lag bound
    step.translation.x += 0.003;
    lumis::RigidPose f = filter.update(step, 1.0);
    EXPECT_FALSE(filter.lastUpdateRestarted());
    EXPECT_GT(glm::distance(f.translation, step.translation), 0.001);

    lumis::RigidPose jump = kStatic;
    jump.translation.z += 0.3;
    f = filter.update(jump, 1.0 + 1 / 30.0);
    EXPECT_TRUE(filter.lastUpdateRestarted());
    EXPECT_EQ(f.translation, jump.translation);

    lumis::RigidPose turn = jump;
    turn.rotation = glm::angleAxis(rad(30.0), glm::dvec3(0, 0, 1)) * jump.rotation;
    f = filter.update(turn, 1.0 + 2 / 30.0);
    EXPECT_TRUE(filter.lastUpdateRestarted());
    EXPECT_LT(lumis::rotationAngleDeg(f.rotation, turn.rotation), 1e-9);

    f = filter.update(kStatic, 0.5); // time went backwards: a new stream
    EXPECT_TRUE(filter.lastUpdateRestarted());
    EXPECT_EQ(f.translation, kStatic.translation);
}

TEST(PoseFilter, IsDeterministicAndIndependentOfTheFrameRate)
{
    // A 4 mm step (inside the lag bound) decays as exp(−t / τ) at 30 and at 60 fps alike.
    const lumis::PoseFilterOptions options;
    lumis::RigidPose step = kStatic;
    step.translation.y += 0.004;
    std::vector<double> remaining;
    for (int fps : {30, 60, 30}) {
        lumis::PoseFilter filter(options);
        filter.update(kStatic, 0.0);
        lumis::RigidPose f;
        for (int i = 1; i <= fps / 2; ++i)
            f = filter.update(step, static_cast<double>(i) / fps);
        remaining.push_back(glm::distance(f.translation, step.translation));
    }
    EXPECT_NEAR(remaining[0], 0.004 * std::exp(-0.5 / options.time_constant_s), 1e-12);
    EXPECT_NEAR(remaining[1], remaining[0], 1e-12);
    EXPECT_EQ(remaining[2], remaining[0]); // bit for bit

    lumis::PoseFilter filter(options);
    filter.update(kStatic, 0.0);
    const lumis::RigidPose same_time = filter.update(step, 0.0); // dt = 0: nothing moves
    EXPECT_EQ(same_time.translation, kStatic.translation);
}

TEST(PoseFilter, DisabledPassesTheMeasurementAndBadInputThrows)
{
    lumis::PoseFilterOptions off;
    off.enabled = false;
    lumis::PoseFilter filter(off);
    filter.update(kStatic, 0.0);
    lumis::RigidPose m = kStatic;
    m.translation.x += 0.002;
    EXPECT_EQ(filter.update(m, 1 / 30.0).translation, m.translation);

    lumis::PoseFilter on;
    EXPECT_THROW(on.update(kStatic, std::numeric_limits<double>::infinity()), lumis::Error);
    lumis::RigidPose nan_pose = kStatic;
    nan_pose.translation.x = std::nan("");
    EXPECT_THROW(on.update(nan_pose, 0.0), lumis::Error);
    for (const std::function<void(lumis::PoseFilterOptions&)>& spoil :
         std::vector<std::function<void(lumis::PoseFilterOptions&)>>{
             [](lumis::PoseFilterOptions& o) { o.time_constant_s = -1; },
             [](lumis::PoseFilterOptions& o) { o.time_constant_s = std::nan(""); },
             [](lumis::PoseFilterOptions& o) { o.max_lag_deg = 0; },
             [](lumis::PoseFilterOptions& o) { o.reset_distance_m = o.max_lag_m / 2; }}) {
        lumis::PoseFilterOptions o;
        spoil(o);
        EXPECT_THROW(lumis::PoseFilter{o}, lumis::Error);
    }
}

} // namespace
