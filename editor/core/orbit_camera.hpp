#pragma once
// The free camera: orbits a target in lumis' Z-up world (yaw about +Z, pitch above the XY
// plane), pans the target in the view plane, zooms by distance, and frames a box (focus).
#include <editor/core/view_camera.hpp>

#include <lumis/core/spatial/aabb.hpp>

#include <glm/vec3.hpp>

namespace lumis::editor {

class OrbitCamera {
public:
    glm::dvec3 target{0.0};
    double distance = 3.0;    // metres from the target, in [kMinDistance, kMaxDistance]
    double yaw_deg = -90.0;   // direction from the target to the eye, about +Z from +X (−90: eye on −Y)
    double pitch_deg = 25.0;  // elevation of the eye above the target, in [−kMaxPitch, kMaxPitch]
    double fov_y_deg = 45.0;  // vertical field of view
    double near = 0.01, far = 200.0;

    static constexpr double kMinDistance = 0.01, kMaxDistance = 1000.0;
    static constexpr double kMaxPitch = 89.0; // short of the pole, where yaw is undefined
    static constexpr double kOrbitDegPerPixel = 0.4;

    // A pointer drag of (dx, dy) pixels: right turns the camera around the target, down looks from higher.
    void orbit(double dx_px, double dy_px);
    // A drag that moves the scene with the pointer: the target moves in the view plane by the
    // metres (dx, dy) pixels cover at the target's depth in a viewport `viewport_height` high.
    void pan(double dx_px, double dy_px, double viewport_height);
    // Wheel steps: positive comes closer (each step 10 % of the distance).
    void zoom(double steps);
    // Looks at the box's centre from a distance at which its bounding sphere fills the view.
    void focus(const Aabb& bounds);

    glm::dvec3 eye() const;
    glm::dmat4 view() const;
    glm::dmat4 projection(double aspect) const;
    ViewCamera viewCamera(double width, double height) const;
};

} // namespace lumis::editor
