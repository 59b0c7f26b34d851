#include <lumis/core/tracking/pose_filter.hpp>

#include <lumis/core/error.hpp>

#include <glm/geometric.hpp>

#include <cmath>
#include <string>

namespace lumis {
namespace {

constexpr double kPi = 3.14159265358979323846;

bool finite(const RigidPose& p)
{
    return std::isfinite(p.rotation.w) && std::isfinite(p.rotation.x) && std::isfinite(p.rotation.y) &&
           std::isfinite(p.rotation.z) && std::isfinite(p.translation.x) && std::isfinite(p.translation.y) &&
           std::isfinite(p.translation.z);
}

// Spherical interpolation from a (f = 0) to b (f = 1) along the shorter arc.
glm::dquat slerpShortest(const glm::dquat& a, glm::dquat b, double f)
{
    if (glm::dot(a, b) < 0.0)
        b = -b;
    return glm::normalize(glm::slerp(a, b, f));
}

} // namespace

double rotationAngleDeg(const glm::dquat& a, const glm::dquat& b)
{
    // The relative rotation's half angle from its vector and scalar parts: accurate near 0 and 180°.
    const glm::dquat r = glm::conjugate(glm::normalize(a)) * glm::normalize(b);
    const double s = glm::length(glm::dvec3(r.x, r.y, r.z));
    return 2.0 * std::atan2(s, std::abs(r.w)) * 180.0 / kPi;
}

PoseFilter::PoseFilter(PoseFilterOptions options) : options_(options)
{
    const PoseFilterOptions& o = options_;
    if (!(o.time_constant_s >= 0) || !std::isfinite(o.time_constant_s))
        throw Error("PoseFilterOptions: time_constant_s must be a finite number >= 0");
    if (!(o.max_lag_m > 0) || !(o.max_lag_deg > 0))
        throw Error("PoseFilterOptions: max_lag_m and max_lag_deg must be positive");
    if (!(o.reset_distance_m >= o.max_lag_m) || !(o.reset_angle_deg >= o.max_lag_deg))
        throw Error("PoseFilterOptions: reset_distance_m / reset_angle_deg must be at least max_lag_m / max_lag_deg");
}

RigidPose PoseFilter::update(const RigidPose& measured_in, double timestamp_s)
{
    if (!std::isfinite(timestamp_s))
        throw Error("PoseFilter::update: timestamp " + std::to_string(timestamp_s) + " is not finite");
    if (!finite(measured_in) || glm::length(measured_in.rotation) < 1e-12)
        throw Error("PoseFilter::update: the measured pose is not finite or its quaternion is zero");
    RigidPose measured = measured_in;
    measured.rotation = glm::normalize(measured.rotation);

    const double dt = timestamp_s - last_time_s_;
    restarted_ = !options_.enabled || !initialized_ || dt < 0.0 ||
                 glm::distance(filtered_.translation, measured.translation) > options_.reset_distance_m ||
                 rotationAngleDeg(filtered_.rotation, measured.rotation) > options_.reset_angle_deg;
    last_time_s_ = timestamp_s;
    if (restarted_) {
        filtered_ = measured;
        initialized_ = true;
        return filtered_;
    }

    // Exponential smoothing with a time constant, so the smoothing does not depend on the frame rate.
    const double alpha = options_.time_constant_s > 0 ? 1.0 - std::exp(-dt / options_.time_constant_s) : 1.0;
    glm::dvec3 t = filtered_.translation + alpha * (measured.translation - filtered_.translation);
    glm::dquat q = slerpShortest(filtered_.rotation, measured.rotation, alpha);

    // Bounded lag: pull the filtered pose onto the bound around the measurement if it is outside.
    const double lag_m = glm::distance(t, measured.translation);
    if (lag_m > options_.max_lag_m)
        t = measured.translation + (t - measured.translation) * (options_.max_lag_m / lag_m);
    const double lag_deg = rotationAngleDeg(q, measured.rotation);
    if (lag_deg > options_.max_lag_deg)
        q = slerpShortest(measured.rotation, q, options_.max_lag_deg / lag_deg);

    filtered_.translation = t;
    filtered_.rotation = q;
    return filtered_;
}

} // namespace lumis
