#pragma once
// The AR camera's pose from one printed ArUco marker lying flat on the floor.
//
// The marker defines lumis' world (Z up, metres): the origin is the centre of the marker's black
// square, +Z points up out of the printed face, +X points towards the marker's right edge and +Y
// towards its top edge, "right" and "top" as the marker image is drawn (cv::aruco::drawMarker,
// first corner top-left). Place the marker with its top edge away from you and +Y points away.
// The camera that results follows lumis' PinholeCamera (OpenCV): x_cam = R x_world + t.
//
// Per frame: ArUco detection (cornerSubPix corners), a line fit to each outer edge of the black
// square for unbiased corners, undistortion, both IPPE_SQUARE poses polished by Levenberg–Marquardt,
// the flip decision, then the bounded-lag pose filter. Accuracy is that of a ~1/30 px corner: the
// tilt of a frontal marker is the weak direction (error ∝ d² / (f s²)): keep the printed marker
// at least ~100 px wide in the image for 1° (a 20 cm print at 2 m with f = 1000 px).
#include <lumis/core/spatial/pinhole_camera.hpp>
#include <lumis/core/tracking/camera_intrinsics.hpp>
#include <lumis/core/tracking/pose_filter.hpp>

#include <opencv2/core/mat.hpp>

#include <array>
#include <memory>

namespace lumis {

// ArUco / AprilTag dictionaries; the values are cv::aruco::PREDEFINED_DICTIONARY_NAME's.
enum class MarkerDictionary {
    Aruco4x4_50 = 0, Aruco4x4_100, Aruco4x4_250, Aruco4x4_1000,
    Aruco5x5_50, Aruco5x5_100, Aruco5x5_250, Aruco5x5_1000,
    Aruco6x6_50, Aruco6x6_100, Aruco6x6_250, Aruco6x6_1000,
    Aruco7x7_50, Aruco7x7_100, Aruco7x7_250, Aruco7x7_1000,
    ArucoOriginal, AprilTag16h5, AprilTag25h9, AprilTag36h10, AprilTag36h11,
};

struct MarkerTrackerOptions {
    // 4×4 bits has the biggest cells for a given printed size, so it is found farthest away, at
    // the steepest tilt and with the most blur; 50 codes keep the minimum Hamming distance at 4
    // (100+ codes: 3 or less), so a misread or a stray square rarely decodes as a valid marker.
    MarkerDictionary dictionary = MarkerDictionary::Aruco4x4_50;
    int marker_id = -1;           // the marker that defines the world; −1: any (see update())
    double marker_length_m = 0.15; // side of the black square (its outer edge), metres, as printed
    // After ArUco's cornerSubPix, fit a line to each outer edge of the black square and intersect
    // them (unbiased, ~0.03 px instead of ~0.1–0.5 px on renders); ArUco's corners where it fails.
    bool refine_corners_on_edges = true;
    // Smooths the world → camera pose (R, t): t is the marker centre in the camera, so a rotation
    // lag pivots about the marker and content on it stays registered. enabled = false: raw pose.
    PoseFilterOptions smoothing;
    int lost_after_frames = 2;    // frames without the marker that still count as Tracking (pose held)
    double max_reprojection_error_px = 2.0; // RMS over the corners; worse is treated as not seen
    // IPPE's two solutions are ambiguous (the flip) when the second's reprojection error is below
    // max(ambiguity_ratio × best, best + ambiguity_margin_px); then the one nearer the previous
    // pose wins.
    double ambiguity_ratio = 2.0;
    double ambiguity_margin_px = 0.3;
};

enum class TrackingState {
    NeverSeen, // no marker yet: the camera has no pose
    Tracking,  // the marker is seen (or was, less than lost_after_frames frames ago)
    Lost,      // not seen for longer: the last pose is held
};

struct TrackingResult {
    TrackingState state = TrackingState::NeverSeen;
    PinholeCamera camera;             // intrinsics (undistorted pinhole) + the smoothed pose
                                      // (identity until the marker is first seen)
    RigidPose raw_pose;               // world → camera, this frame's measurement (or the last one)
    RigidPose smoothed_pose;          // world → camera, after the pose filter
    double reprojection_error_px = 0; // RMS of the last measurement's corners
    int frames_since_seen = 0;        // 0 when the marker was measured in this frame
    int marker_id = -1;               // the marker that defines the world (−1: none yet)
    std::array<cv::Point2f, 4> corners{}; // its last measured corners, frame pixels, in ArUco order
                                          // (top-left, top-right, bottom-right, bottom-left of the marker)
    double timestamp_s = 0;

    glm::dvec3 cameraCentre() const; // −Rᵀ t of the smoothed pose, world metres
};

// One tracker per camera stream; not thread-safe (update() reuses per-frame buffers).
class MarkerTracker {
public:
    // Throws lumis::Error for invalid intrinsics or options (non-positive marker length, …).
    explicit MarkerTracker(const CameraIntrinsics& intrinsics, const MarkerTrackerOptions& options = {});
    ~MarkerTracker();
    MarkerTracker(MarkerTracker&&) noexcept;
    MarkerTracker& operator=(MarkerTracker&&) noexcept;

    // Detects the marker in an 8-bit gray, RGB or RGBA frame of the intrinsics' size and returns
    // the camera. A frame without the marker is a state (Tracking while within lost_after_frames,
    // then Lost with the pose held), never an exception. With marker_id = −1 the tracker keeps the
    // marker it already follows and otherwise takes the lowest id in view (a switch restarts the
    // smoothing: another marker is another world). Throws lumis::Error for an empty frame, another
    // pixel type, another size (see CameraIntrinsics::scaledTo) or a non-finite timestamp.
    TrackingResult update(const cv::Mat& gray_or_rgb8, double timestamp_s);

    // Forgets the pose: the next update() starts as if the marker was never seen.
    void reset();

    const CameraIntrinsics& intrinsics() const;
    const MarkerTrackerOptions& options() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace lumis
