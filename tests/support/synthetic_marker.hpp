#pragma once
// Synthetic AR camera frames: a printed ArUco marker (DICT_4X4_50) lying on the floor at the
// world origin (lumis' marker convention, lumis/core/tracking/marker_tracker.hpp), seen by a pinhole
// camera at a known pose, rendered at 3× and reduced so the edges are anti-aliased.
#include <lumis/core/tracking/camera_intrinsics.hpp>

#include <glm/vec3.hpp>
#include <opencv2/core/mat.hpp>
#include <opencv2/core/matx.hpp>

namespace lumis::test {

struct CameraPose {
    cv::Matx33d rotation;  // world → camera (OpenCV axes)
    cv::Vec3d translation; // world → camera
};

// A camera at `centre` (world, metres) looking at `target`, image up towards world +Z.
CameraPose lookAt(const glm::dvec3& centre, const glm::dvec3& target);

// 640×360, fx = fy = 500, principal point at the centre.
CameraIntrinsics smallArCamera();

// CV_8UC3 grey-on-grey frame (the floor at 140, the marker black and white), in all 3 channels.
cv::Mat renderMarkerView(const CameraIntrinsics& camera, const CameraPose& pose, int marker_id = 7, double marker_length_m = 0.15);

} // namespace lumis::test
