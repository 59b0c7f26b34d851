#include <editor/core/orbit_camera.hpp>

#include <glm/geometric.hpp>
#include <glm/gtc/constants.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>

namespace lumis::editor {

namespace {
constexpr double kDeg = glm::pi<double>() / 180.0;
constexpr glm::dvec3 kUp(0.0, 0.0, 1.0);
} // namespace

glm::dvec3 OrbitCamera::eye() const
{
    const double p = pitch_deg * kDeg, y = yaw_deg * kDeg;
    return target + distance * glm::dvec3(std::cos(p) * std::cos(y), std::cos(p) * std::sin(y), std::sin(p));
}

glm::dmat4 OrbitCamera::view() const { return glm::lookAt(eye(), target, kUp); }

glm::dmat4 OrbitCamera::projection(double aspect) const
{
    return glm::perspective(fov_y_deg * kDeg, aspect > 0.0 ? aspect : 1.0, near, far);
}

ViewCamera OrbitCamera::viewCamera(double width, double height) const
{
    ViewCamera c;
    c.width = std::max(width, 1.0);
    c.height = std::max(height, 1.0);
    c.view = view();
    c.projection = projection(c.width / c.height);
    return c;
}

void OrbitCamera::orbit(double dx_px, double dy_px)
{
    yaw_deg = std::fmod(yaw_deg - dx_px * kOrbitDegPerPixel, 360.0);
    pitch_deg = std::clamp(pitch_deg + dy_px * kOrbitDegPerPixel, -kMaxPitch, kMaxPitch);
}

void OrbitCamera::pan(double dx_px, double dy_px, double viewport_height)
{
    const double metres_per_pixel = 2.0 * distance * std::tan(0.5 * fov_y_deg * kDeg) / std::max(viewport_height, 1.0);
    const glm::dvec3 forward = glm::normalize(target - eye());
    const glm::dvec3 right = glm::normalize(glm::cross(forward, kUp)); // |pitch| < 90°: never parallel
    const glm::dvec3 up = glm::cross(right, forward);
    // The scene follows the pointer: the target moves the other way.
    target += (-dx_px * right + dy_px * up) * metres_per_pixel;
}

void OrbitCamera::zoom(double steps) { distance = std::clamp(distance * std::pow(0.9, steps), kMinDistance, kMaxDistance); }

void OrbitCamera::focus(const Aabb& bounds)
{
    target = 0.5 * (bounds.min + bounds.max);
    const double radius = std::max(0.5 * glm::length(bounds.max - bounds.min), 0.05);
    // The sphere touches the vertical field of view, with a margin.
    distance = std::clamp(1.1 * radius / std::sin(0.5 * fov_y_deg * kDeg), kMinDistance, kMaxDistance);
}

} // namespace lumis::editor
