#pragma once
// The marker tracker's test scene: a printed ArUco marker (DICT_4X4_50, black square of side
// `length_m`, 1.5 cells of white paper around it) on the floor, world = marker frame, seen by a
// 1280×720 webcam with testIntrinsics() from a known pose.
//
// Not synthetic_marker.hpp's clean 640×360 view (fixed 3× supersampling, no noise, one grey
// floor): this render sizes its texture to the view, supersamples `supersample`× with pixel
// centres kept exact, takes the ink, paper and floor levels as parameters and adds Gaussian
// noise, which is what corner and pose accuracy are measured against. The short names live in
// their own namespace; a test takes them with `using namespace lumis::test::marker_scene`.
#include <lumis/core/tracking/camera_intrinsics.hpp>

#include <opencv2/core/mat.hpp>
#include <opencv2/core/matx.hpp>

#include <cstdint>

namespace lumis::test::marker_scene {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr int kWidth = 1280, kHeight = 720;
inline double rad(double deg) { return deg * kPi / 180.0; }

// fx 1000, fy 1002, the principal point off the image centre, no distortion; kWidth × kHeight.
CameraIntrinsics testIntrinsics();

struct Pose { // world → camera, x_cam = R x + t
    cv::Matx33d R;
    cv::Vec3d t;
};

// A camera `distance_m` from `aim`, its optical axis `tilt_deg` from straight down, coming from
// azimuth `yaw_deg` (from +X towards +Y), the far side of the floor at the top of the image, then
// rolled about its optical axis.
Pose orbitPose(double distance_m, double tilt_deg, double yaw_deg, double roll_deg = 0, cv::Vec3d aim = {});

// The same camera turned about its own vertical axis (a pan), e.g. to look away from the marker.
Pose panned(const Pose& p, double pan_deg);

struct MarkerScene {
    double length_m = 0.12;
    int id = 7;
    int supersample = 4;
    double noise_sigma = 2.0; // gray levels
    float black = 25, white = 230, background = 90;
};

// The pixel where the world point `x` lands (pinhole, no distortion).
cv::Vec2d project(const cv::Matx33d& K, const Pose& p, const cv::Vec3d& x);

// Renders the marker with the plane homography H = K [r1 r2 t] at `supersample`× inside the
// paper's bounding box, area-averages it down (pixel centres kept exact) and adds noise: a
// kWidth × kHeight CV_8UC1 frame. Fails the current test (EXPECT) if the paper is behind the camera.
cv::Mat renderMarker(const MarkerScene& scene, const Pose& pose, std::uint64_t seed);

} // namespace lumis::test::marker_scene
