#pragma once
// The transform gizmo's maths (drawing is the app's): handles placed at a node in world or
// local axes and sized in pixels, hit-testing a pixel against their projection, and a drag →
// the node's new local transform, with snapping. Every function answers for any camera
// (view_camera.hpp) and refuses rather than produce NaN or Inf: an axis seen end-on, a plane
// seen edge-on, a drag of zero length.
#include <editor/core/view_camera.hpp>

#include <lumis/scene/document/scene_document.hpp>

#include <glm/mat3x3.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <optional>
#include <vector>

namespace lumis::editor {

enum class GizmoMode { Translate, Rotate, Scale };
enum class GizmoSpace { World, Local };

enum class HandleKind {
    None,
    Axis,   // translate / scale along axis
    Plane,  // translate in the plane whose normal is axis (a small square between the other two)
    Ring,   // rotate about axis
    Centre, // scale uniformly
};
struct GizmoHandle {
    HandleKind kind = HandleKind::None;
    int axis = -1; // 0, 1, 2 = X, Y, Z
    bool operator==(const GizmoHandle&) const = default;
};

struct GizmoOptions {
    double size_px = 100.0;      // axis length and ring radius on screen
    double pick_radius_px = 8.0; // how near a pixel must be to a handle
    double plane_handle = 0.25;  // the plane squares' side, as a fraction of the axis length
    double grazing_deg = 4.0;    // an axis within this of the view ray (a plane within it of edge-on) is refused
};

// Where the gizmo is: the node's world origin, its axes (world: the identity; local: the node's
// world rotation, unit columns) and the world length of one axis (size_px at its depth). Scale
// acts on the node's own axes (a world-axis scale of a turned node would shear it): draw the
// scale gizmo with GizmoSpace::Local.
struct GizmoFrame {
    glm::dvec3 origin{0.0};
    glm::dmat3 axes{1.0};
    double length = 1.0;
};
GizmoFrame gizmoFrame(const SceneDocument& document, NodeId node, GizmoSpace space, const ViewCamera& camera,
                      const GizmoOptions& options = {});

// The handles of a mode in pixels, for drawing and hit-testing: an axis is a segment, a plane a
// quad, a ring a closed polyline (the points in front of the camera), the centre a point.
struct HandleShape {
    GizmoHandle handle;
    std::vector<glm::dvec2> points;
    bool usable = true; // false when seen end-on / edge-on (drawn faded, not hit)
};
std::vector<HandleShape> handleShapes(GizmoMode mode, const GizmoFrame& frame, const ViewCamera& camera,
                                      const GizmoOptions& options = {});
// The handle nearest the pixel within pick_radius_px (planes and the centre: inside them);
// None when none is.
GizmoHandle hitTest(GizmoMode mode, const GizmoFrame& frame, const ViewCamera& camera, const glm::dvec2& pixel,
                    const GizmoOptions& options = {});

// Pixel distance from `p` to the segment a–b.
double distanceToSegment(const glm::dvec2& p, const glm::dvec2& a, const glm::dvec2& b);
// The parameter t of the point origin + t·direction (unit) on the line nearest the ray;
// nullopt when the ray is within `grazing_deg` of parallel to the line.
std::optional<double> closestOnLine(const Ray& ray, const glm::dvec3& origin, const glm::dvec3& direction,
                                    double grazing_deg);
// Where the ray meets the plane through `point` with unit `normal`; nullopt when it runs within
// `grazing_deg` of the plane, or the meeting is behind the ray's origin.
std::optional<glm::dvec3> intersectRayPlane(const Ray& ray, const glm::dvec3& point, const glm::dvec3& normal,
                                            double grazing_deg);
// `value` to the nearest multiple of `step` (step <= 0: unchanged).
double snapTo(double value, double step);

struct GizmoSnap {
    bool enabled = false;
    double translate_step = 0.1; // metres, the moved distance along each axis
    double angle_step_deg = 15.0;
    double scale_step = 0.1;     // of the scale factor
};

// One drag of a handle, from the press to the release. The app runs its transforms as
// SetTransform commands inside a gesture (one undo step).
class GizmoDrag {
public:
    // Nullopt when the handle cannot be dragged from this view (end-on axis, edge-on plane,
    // None) or the pointer's ray misses what it would slide on.
    static std::optional<GizmoDrag> begin(GizmoMode mode, const GizmoHandle& handle, const GizmoFrame& frame,
                                          const SceneDocument& document, NodeId node, const ViewCamera& camera,
                                          const glm::dvec2& pixel, const GizmoOptions& options = {});
    // The node's local transform for the pointer at `pixel`: the start transform moved, turned
    // or scaled by the drag. Nullopt when this pixel gives no answer (its ray runs along what
    // the handle slides on): keep the last one.
    std::optional<Transform> update(const ViewCamera& camera, const glm::dvec2& pixel, const GizmoSnap& snap);

    NodeId node() const { return node_; }
    const Transform& startTransform() const { return start_; }
    // What the last update did, for the status line: metres moved (translate), degrees (rotate),
    // the factor per axis (scale).
    const glm::dvec3& amount() const { return amount_; }

private:
    GizmoDrag() = default;

    GizmoMode mode_ = GizmoMode::Translate;
    GizmoHandle handle_;
    GizmoFrame frame_;
    GizmoOptions options_;
    NodeId node_ = kNoNode;
    Transform start_;
    glm::dmat4 start_world_{1.0}, parent_world_{1.0};
    glm::dvec2 start_pixel_{0.0};
    glm::dvec3 start_point_{0.0}; // where the grab ray met the plane / the ring's plane
    double start_t_ = 0.0;        // along the axis
    double last_angle_ = 0.0;     // rotate: the angle so far, unwrapped past ±180°
    bool screen_rotation_ = false; // rotate with the ring edge-on: the drag along the ring's screen tangent
    glm::dvec2 screen_tangent_{0.0}; // unit, pixels
    glm::dvec3 amount_{0.0};
};

} // namespace lumis::editor
