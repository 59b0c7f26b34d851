#pragma once
// Pose smoothing with bounded lag: exponential smoothing of translation and rotation (slerp) that
// removes the frame-to-frame jitter of a marker pose, but is never more than max_lag_m /
// max_lag_deg behind the measurement, and restarts on a jump. Deterministic: the output depends
// only on the measurements and their timestamps.
#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

namespace lumis {

// A rigid transform x' = rotation · x + translation (for the tracker: world → camera).
struct RigidPose {
    glm::dquat rotation{1.0, 0.0, 0.0, 0.0}; // unit quaternion (w, x, y, z)
    glm::dvec3 translation{0.0};
};

// The angle of rotation between two poses, degrees, in [0, 180].
double rotationAngleDeg(const glm::dquat& a, const glm::dquat& b);

struct PoseFilterOptions {
    bool enabled = true;          // false: the output is the measurement
    double time_constant_s = 0.1; // exponential smoothing: per frame the filter moves the fraction
                                  // 1 − exp(−dt / τ) towards the measurement (0.28 at 30 fps); 0 = none
    double max_lag_m = 0.005;     // the filtered translation stays within this of the measured one
    double max_lag_deg = 1.0;     // and the filtered rotation within this angle of the measured one
    double reset_distance_m = 0.10; // a measurement this far from the filtered pose restarts the
    double reset_angle_deg = 10.0;  // filter there (a real jump, or a re-detection after a loss)
};

class PoseFilter {
public:
    // Throws lumis::Error for a negative or non-finite time constant, non-positive lags or
    // reset thresholds smaller than the lags.
    explicit PoseFilter(PoseFilterOptions options = {});

    // Feeds one measurement taken at `timestamp_s` and returns the filtered pose. The first
    // measurement, one after reset(), a jump beyond the reset thresholds and a timestamp earlier
    // than the previous one restart the filter at the measurement. A repeated timestamp (dt = 0)
    // keeps the filtered pose except for the lag bound. Throws lumis::Error for a non-finite
    // timestamp or pose.
    RigidPose update(const RigidPose& measured, double timestamp_s);

    void reset() { initialized_ = false; }
    bool initialized() const { return initialized_; }
    const RigidPose& pose() const { return filtered_; } // the last output
    bool lastUpdateRestarted() const { return restarted_; }
    const PoseFilterOptions& options() const { return options_; }

private:
    PoseFilterOptions options_;
    RigidPose filtered_;
    double last_time_s_ = 0.0;
    bool initialized_ = false;
    bool restarted_ = false;
};

} // namespace lumis
