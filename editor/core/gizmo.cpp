#include <editor/core/gizmo.hpp>

#include <editor/core/detail/convex_polygon.hpp>
#include <editor/core/transform_math.hpp>

#include <lumis/core/error.hpp>

#include <glm/geometric.hpp>
#include <glm/gtc/constants.hpp>
#include <glm/matrix.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace lumis::editor {

namespace {

constexpr double kDeg = glm::pi<double>() / 180.0;
constexpr int kRingSegments = 64;
constexpr double kPlaneOffset = 0.2;  // the plane squares start this far out along both axes
constexpr double kMinFactor = 0.01;   // a scale drag never reaches 0 (each scale must stay > 0)
constexpr double kCentreRadius = 1.5; // × pick_radius_px around the centre handle

glm::dvec3 viewDirection(const ViewCamera& camera, const glm::dvec3& at)
{
    const glm::dvec3 d = at - camera.eye();
    const double l = glm::length(d);
    return l > 0.0 ? d / l : glm::dvec3(0, 0, -1);
}

// Rotation about a unit axis (Rodrigues).
glm::dmat3 rotationAbout(const glm::dvec3& axis, double radians)
{
    const double c = std::cos(radians), s = std::sin(radians);
    const glm::dmat3 k(glm::dvec3(0, axis.z, -axis.y), glm::dvec3(-axis.z, 0, axis.x), glm::dvec3(axis.y, -axis.x, 0));
    return glm::dmat3(1.0) + s * k + (1.0 - c) * (k * k);
}

glm::dmat3 orthonormal(const glm::dmat3& m)
{
    const Transform t = decompose(glm::dmat4(m));
    return rotationMatrix(t.rotation_deg);
}

glm::dvec3 anyPerpendicular(const glm::dvec3& axis)
{
    return glm::normalize(glm::cross(axis, std::abs(axis.z) < 0.9 ? glm::dvec3(0, 0, 1) : glm::dvec3(1, 0, 0)));
}

double unwrap(double angle) // into (−π, π]
{
    while (angle > glm::pi<double>())
        angle -= 2.0 * glm::pi<double>();
    while (angle <= -glm::pi<double>())
        angle += 2.0 * glm::pi<double>();
    return angle;
}

bool finite(const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

} // namespace

double distanceToSegment(const glm::dvec2& p, const glm::dvec2& a, const glm::dvec2& b)
{
    const glm::dvec2 ab = b - a;
    const double l2 = glm::dot(ab, ab);
    const double t = l2 > 0.0 ? std::clamp(glm::dot(p - a, ab) / l2, 0.0, 1.0) : 0.0;
    return glm::length(p - (a + t * ab));
}

std::optional<double> closestOnLine(const Ray& ray, const glm::dvec3& origin, const glm::dvec3& direction,
                                    double grazing_deg)
{
    // Closest points of two lines: with w = ray.origin − origin, b = u·v,
    // t_line = (u·w − b (v·w)) / (1 − b²) for unit u (the line) and v (the ray).
    const double b = glm::dot(direction, ray.direction);
    const double sin2 = 1.0 - b * b;
    const double min_sin = std::sin(std::max(grazing_deg, 1e-6) * kDeg);
    if (!(sin2 > min_sin * min_sin))
        return std::nullopt;
    const glm::dvec3 w = ray.origin - origin;
    const double t = (glm::dot(direction, w) - b * glm::dot(ray.direction, w)) / sin2;
    if (!std::isfinite(t))
        return std::nullopt;
    return t;
}

std::optional<glm::dvec3> intersectRayPlane(const Ray& ray, const glm::dvec3& point, const glm::dvec3& normal,
                                            double grazing_deg)
{
    const double d = glm::dot(ray.direction, normal);
    if (!(std::abs(d) > std::sin(std::max(grazing_deg, 1e-6) * kDeg)))
        return std::nullopt;
    const double t = glm::dot(point - ray.origin, normal) / d;
    if (!(t >= 0.0) || !std::isfinite(t))
        return std::nullopt;
    return ray.at(t);
}

double snapTo(double value, double step)
{
    if (!(step > 0.0))
        return value;
    return std::round(value / step) * step;
}

GizmoFrame gizmoFrame(const SceneDocument& document, NodeId node, GizmoSpace space, const ViewCamera& camera,
                      const GizmoOptions& options)
{
    const glm::dmat4 world = worldMatrix(document, node);
    GizmoFrame f;
    f.origin = glm::dvec3(world[3]);
    f.axes = space == GizmoSpace::Local ? orthonormal(glm::dmat3(world)) : glm::dmat3(1.0);
    f.length = camera.worldPerPixel(f.origin) * options.size_px;
    return f;
}

std::vector<HandleShape> handleShapes(GizmoMode mode, const GizmoFrame& frame, const ViewCamera& camera,
                                      const GizmoOptions& options)
{
    std::vector<HandleShape> shapes;
    const glm::dvec3 view = viewDirection(camera, frame.origin);
    const double min_sin = std::sin(options.grazing_deg * kDeg);
    const auto origin_px = camera.project(frame.origin);
    if (!origin_px)
        return shapes; // the node is behind the camera: no gizmo
    for (int i = 0; i < 3; ++i) {
        const glm::dvec3 axis = frame.axes[i];
        if (mode == GizmoMode::Translate || mode == GizmoMode::Scale) {
            HandleShape s{{HandleKind::Axis, i}, {}, true};
            const auto end = camera.project(frame.origin + axis * frame.length);
            s.points = {*origin_px, end.value_or(*origin_px)};
            const double along = std::abs(glm::dot(axis, view));
            s.usable = end.has_value() && std::sqrt(std::max(0.0, 1.0 - along * along)) > min_sin;
            shapes.push_back(std::move(s));
        }
        if (mode == GizmoMode::Translate) {
            HandleShape s{{HandleKind::Plane, i}, {}, std::abs(glm::dot(axis, view)) > min_sin};
            const glm::dvec3 a = frame.axes[(i + 1) % 3] * frame.length, b = frame.axes[(i + 2) % 3] * frame.length;
            const double s0 = kPlaneOffset, s1 = kPlaneOffset + options.plane_handle;
            for (const auto& [u, v] : {std::pair{s0, s0}, std::pair{s1, s0}, std::pair{s1, s1}, std::pair{s0, s1}}) {
                const auto p = camera.project(frame.origin + u * a + v * b);
                if (!p) {
                    s.usable = false;
                    continue;
                }
                s.points.push_back(*p);
            }
            shapes.push_back(std::move(s));
        }
        if (mode == GizmoMode::Rotate) {
            HandleShape s{{HandleKind::Ring, i}, {}, true};
            const glm::dvec3 u = frame.axes[(i + 1) % 3], v = frame.axes[(i + 2) % 3];
            for (int k = 0; k <= kRingSegments; ++k) {
                const double a = 2.0 * glm::pi<double>() * k / kRingSegments;
                if (const auto p = camera.project(frame.origin + frame.length * (std::cos(a) * u + std::sin(a) * v)))
                    s.points.push_back(*p);
            }
            s.usable = s.points.size() >= 2;
            shapes.push_back(std::move(s));
        }
    }
    if (mode == GizmoMode::Scale)
        shapes.push_back({{HandleKind::Centre, -1}, {*origin_px}, true});
    return shapes;
}

GizmoHandle hitTest(GizmoMode mode, const GizmoFrame& frame, const ViewCamera& camera, const glm::dvec2& pixel,
                    const GizmoOptions& options)
{
    GizmoHandle best;
    double best_distance = std::numeric_limits<double>::infinity();
    for (const HandleShape& s : handleShapes(mode, frame, camera, options)) {
        if (!s.usable || s.points.empty())
            continue;
        double d = std::numeric_limits<double>::infinity();
        switch (s.handle.kind) {
        case HandleKind::Axis:
            d = distanceToSegment(pixel, s.points[0], s.points[1]);
            if (d > options.pick_radius_px)
                d = std::numeric_limits<double>::infinity();
            break;
        case HandleKind::Plane:
            if (detail::insideConvex(pixel, s.points))
                d = 0.5; // inside a square wins over an axis passing near it
            break;
        case HandleKind::Ring:
            for (std::size_t k = 0; k + 1 < s.points.size(); ++k)
                d = std::min(d, distanceToSegment(pixel, s.points[k], s.points[k + 1]));
            if (d > options.pick_radius_px)
                d = std::numeric_limits<double>::infinity();
            break;
        case HandleKind::Centre:
            if (glm::length(pixel - s.points[0]) <= kCentreRadius * options.pick_radius_px)
                d = 0.0; // the centre wins over the axes that start there
            break;
        case HandleKind::None:
            break;
        }
        if (d < best_distance) {
            best_distance = d;
            best = s.handle;
        }
    }
    return best;
}

std::optional<GizmoDrag> GizmoDrag::begin(GizmoMode mode, const GizmoHandle& handle, const GizmoFrame& frame,
                                          const SceneDocument& document, NodeId node, const ViewCamera& camera,
                                          const glm::dvec2& pixel, const GizmoOptions& options)
{
    const Node* n = document.node(node);
    if (!n || handle.kind == HandleKind::None || handle.axis > 2)
        return std::nullopt;
    const bool fits = (mode == GizmoMode::Translate && (handle.kind == HandleKind::Axis || handle.kind == HandleKind::Plane)) ||
                      (mode == GizmoMode::Rotate && handle.kind == HandleKind::Ring) ||
                      (mode == GizmoMode::Scale && (handle.kind == HandleKind::Axis || handle.kind == HandleKind::Centre));
    if (!fits || (handle.kind != HandleKind::Centre && handle.axis < 0) || !(frame.length > 0.0))
        return std::nullopt;
    GizmoDrag d;
    d.mode_ = mode;
    d.handle_ = handle;
    d.frame_ = frame;
    d.options_ = options;
    d.node_ = node;
    d.start_ = n->transform;
    d.start_world_ = worldMatrix(document, node);
    d.parent_world_ = parentWorldMatrix(document, node);
    d.start_pixel_ = pixel;
    if (mode == GizmoMode::Scale) // the node's own axes, whatever the frame shows
        d.frame_.axes = orthonormal(glm::dmat3(d.start_world_));
    const Ray ray = camera.ray(pixel);
    const int i = handle.axis;
    if (handle.kind == HandleKind::Axis) {
        const auto t = closestOnLine(ray, d.frame_.origin, d.frame_.axes[i], options.grazing_deg);
        if (!t)
            return std::nullopt;
        d.start_t_ = *t;
    } else if (handle.kind == HandleKind::Plane) {
        const auto p = intersectRayPlane(ray, frame.origin, frame.axes[i], options.grazing_deg);
        if (!p)
            return std::nullopt;
        d.start_point_ = *p;
    } else if (handle.kind == HandleKind::Ring) {
        const glm::dvec3 axis = frame.axes[i];
        const auto p = intersectRayPlane(ray, frame.origin, axis, options.grazing_deg);
        if (p && glm::length(*p - frame.origin) > 1e-6 * frame.length) {
            d.start_point_ = *p;
        } else {
            // Edge-on ring: turn by the drag along the ring's tangent on screen at the grab point.
            const glm::dvec3 nearest = ray.at(std::max(0.0, glm::dot(frame.origin - ray.origin, ray.direction)));
            glm::dvec3 radial = nearest - frame.origin;
            radial -= glm::dot(radial, axis) * axis;
            radial = glm::length(radial) > 1e-9 * frame.length ? glm::normalize(radial) : anyPerpendicular(axis);
            const glm::dvec3 on_ring = frame.origin + radial * frame.length;
            const auto a = camera.project(on_ring);
            const auto b = camera.project(on_ring + glm::cross(axis, radial) * (0.1 * frame.length));
            if (!a || !b || !(glm::length(*b - *a) > 1e-6))
                return std::nullopt;
            d.screen_rotation_ = true;
            d.screen_tangent_ = glm::normalize(*b - *a);
        }
    }
    return d;
}

std::optional<Transform> GizmoDrag::update(const ViewCamera& camera, const glm::dvec2& pixel, const GizmoSnap& snap)
{
    const Ray ray = camera.ray(pixel);
    const int i = handle_.axis;
    Transform t = start_;
    const glm::dmat3 parent_linear(parent_world_);
    if (mode_ == GizmoMode::Translate) {
        glm::dvec3 delta(0.0);
        if (handle_.kind == HandleKind::Axis) {
            const auto at = closestOnLine(ray, frame_.origin, frame_.axes[i], options_.grazing_deg);
            if (!at)
                return std::nullopt;
            double moved = *at - start_t_;
            if (snap.enabled)
                moved = snapTo(moved, snap.translate_step);
            delta = frame_.axes[i] * moved;
        } else {
            const auto p = intersectRayPlane(ray, frame_.origin, frame_.axes[i], options_.grazing_deg);
            if (!p)
                return std::nullopt;
            const glm::dvec3 a = frame_.axes[(i + 1) % 3], b = frame_.axes[(i + 2) % 3];
            double da = glm::dot(*p - start_point_, a), db = glm::dot(*p - start_point_, b);
            if (snap.enabled) {
                da = snapTo(da, snap.translate_step);
                db = snapTo(db, snap.translate_step);
            }
            delta = a * da + b * db;
        }
        // A world move, in the parent's frame.
        t.position = start_.position + glm::inverse(parent_linear) * delta;
        if (!finite(t.position))
            return std::nullopt;
        amount_ = delta;
        return t;
    }
    if (mode_ == GizmoMode::Rotate) {
        const glm::dvec3 axis = frame_.axes[i];
        double angle = 0.0;
        if (screen_rotation_) {
            angle = glm::dot(pixel - start_pixel_, screen_tangent_) / options_.size_px; // a ring radius: 1 rad
        } else {
            const auto p = intersectRayPlane(ray, frame_.origin, axis, options_.grazing_deg);
            if (!p || !(glm::length(*p - frame_.origin) > 1e-6 * frame_.length))
                return std::nullopt;
            const glm::dvec3 v0 = glm::normalize(start_point_ - frame_.origin), v1 = glm::normalize(*p - frame_.origin);
            const double step = std::atan2(glm::dot(glm::cross(v0, v1), axis), glm::dot(v0, v1));
            angle = last_angle_ + unwrap(step - unwrap(last_angle_)); // past ±180° without a jump
        }
        if (!std::isfinite(angle))
            return std::nullopt;
        last_angle_ = angle;
        double degrees = angle / kDeg;
        if (snap.enabled)
            degrees = snapTo(degrees, snap.angle_step_deg);
        // Turn the world rotation about the world axis, then back into the parent's frame.
        const glm::dmat3 parent_rotation = orthonormal(parent_linear);
        const glm::dmat3 local = glm::transpose(parent_rotation) * rotationAbout(axis, degrees * kDeg) *
                                 parent_rotation * rotationMatrix(start_.rotation_deg);
        t.rotation_deg = eulerDegrees(local);
        if (!finite(t.rotation_deg))
            return std::nullopt;
        amount_ = glm::dvec3(0.0);
        amount_[i] = degrees;
        return t;
    }
    // Scale.
    glm::dvec3 factor(1.0);
    if (handle_.kind == HandleKind::Axis) {
        const auto at = closestOnLine(ray, frame_.origin, frame_.axes[i], options_.grazing_deg);
        if (!at)
            return std::nullopt;
        factor[i] = 1.0 + (*at - start_t_) / frame_.length;
    } else {
        const glm::dvec2 d = pixel - start_pixel_;
        factor = glm::dvec3(1.0 + (d.x - d.y) / options_.size_px); // right or up grows
    }
    for (int k = 0; k < 3; ++k) {
        if (snap.enabled)
            factor[k] = 1.0 + snapTo(factor[k] - 1.0, snap.scale_step);
        factor[k] = std::max(factor[k], kMinFactor);
        if (!std::isfinite(factor[k]))
            return std::nullopt;
    }
    t.scale = start_.scale * factor;
    amount_ = factor;
    return t;
}

} // namespace lumis::editor
