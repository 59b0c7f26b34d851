#include <lumis/scene/composite/receiver_region.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace lumis {
namespace {

struct FloorBox {
    double x0 = std::numeric_limits<double>::max(), y0 = x0;
    double x1 = -x0, y1 = -x0;
    void add(double x, double y, double margin)
    {
        x0 = std::min(x0, x - margin);
        y0 = std::min(y0, y - margin);
        x1 = std::max(x1, x + margin);
        y1 = std::max(y1, y + margin);
    }
};

// Where a sphere's shadow falls on the floor from one light, as a disc (centre, radius) that
// contains it; false when the light does not shine down past the sphere.
bool shadowDisc(const OccluderSphere& s, const RegionLight& l, double floor_z, double& cx, double& cy, double& radius)
{
    const double h = s.centre.z - floor_z;
    if (l.positioned) {
        const glm::dvec3 down = s.centre - l.position; // from the lamp through the centre
        const double lamp_h = l.position.z - floor_z;
        if (!(lamp_h > h + s.radius) || !(down.z < 0.0))
            return false;
        const double t = (floor_z - l.position.z) / down.z; // ray parameter at the floor
        const glm::dvec3 hit = l.position + t * down;
        // The shadow of a sphere of radius r at distance d from the lamp reaches r/(d − r) of the
        // way to the floor on each side (the cone's half-angle), plus the lamp's own penumbra.
        const double d = glm::length(down);
        const double spread = std::tan(std::asin(std::min(s.radius / d, 0.999)) + l.angular_radius_rad);
        cx = hit.x;
        cy = hit.y;
        radius = spread * glm::length(hit - l.position) / std::max(-down.z / d, 0.05);
        return true;
    }
    const glm::dvec3 dir = glm::normalize(l.direction);
    if (!(dir.z > 0.05))
        return false; // grazing or from below: unbounded
    cx = s.centre.x - dir.x * h / dir.z;
    cy = s.centre.y - dir.y * h / dir.z;
    radius = (s.radius + (h + s.radius) * std::tan(l.angular_radius_rad)) / dir.z;
    return true;
}

} // namespace

std::optional<ScreenRect> receiverRegion(const std::vector<OccluderSphere>& spheres, const std::vector<RegionLight>& lights,
                                         double floor_z, double floor_half_size, const osg::Matrixd& view_projection,
                                         int width, int height)
{
    if (spheres.empty())
        return ScreenRect{};
    FloorBox box;
    for (const OccluderSphere& s : spheres) {
        const double h = std::max(s.centre.z - floor_z, 0.0);
        // (r/D)²·(h/D) < cutoff beyond D = (r²h / cutoff)^(1/3); at least the sphere itself.
        const double occlusion = std::max(std::cbrt(s.radius * s.radius * std::max(h, s.radius) / kOcclusionCutoff), s.radius);
        box.add(s.centre.x, s.centre.y, occlusion);
        for (const RegionLight& l : lights) {
            double cx = 0, cy = 0, radius = 0;
            if (!shadowDisc(s, l, floor_z, cx, cy, radius))
                return std::nullopt;
            box.add(cx, cy, radius);
        }
    }
    box.x0 = std::max(box.x0, -floor_half_size);
    box.y0 = std::max(box.y0, -floor_half_size);
    box.x1 = std::min(box.x1, floor_half_size);
    box.y1 = std::min(box.y1, floor_half_size);
    if (box.x0 >= box.x1 || box.y0 >= box.y1)
        return ScreenRect{};
    double sx0 = width, sy0 = height, sx1 = 0, sy1 = 0;
    for (const double x : {box.x0, box.x1})
        for (const double y : {box.y0, box.y1}) {
            const osg::Vec4d clip = osg::Vec4d(x, y, floor_z, 1.0) * view_projection;
            if (!(clip.w() > 1e-6))
                return std::nullopt; // behind the camera: the projected box is not bounded
            const double px = (clip.x() / clip.w() * 0.5 + 0.5) * width, py = (clip.y() / clip.w() * 0.5 + 0.5) * height;
            sx0 = std::min(sx0, px);
            sy0 = std::min(sy0, py);
            sx1 = std::max(sx1, px);
            sy1 = std::max(sy1, py);
        }
    ScreenRect r;
    r.x = std::clamp(static_cast<int>(std::floor(sx0)) - 1, 0, width);
    r.y = std::clamp(static_cast<int>(std::floor(sy0)) - 1, 0, height);
    r.width = std::clamp(static_cast<int>(std::ceil(sx1)) + 1, 0, width) - r.x;
    r.height = std::clamp(static_cast<int>(std::ceil(sy1)) + 1, 0, height) - r.y;
    r.width = std::max(r.width, 0);
    r.height = std::max(r.height, 0);
    return r;
}

} // namespace lumis
