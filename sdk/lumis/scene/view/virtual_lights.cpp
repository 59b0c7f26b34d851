#include <lumis/scene/view/virtual_lights.hpp>

#include <lumis/core/image/color.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace lumis {
namespace {

constexpr double kDegrees = 3.14159265358979323846 / 180.0;
// A spot's edge fades over the outer fifth of its half-angle (a hard cut would flicker on and
// off as an object crosses it).
constexpr double kSpotEdgeFraction = 0.2;

double luminance(const glm::dvec3& rgb)
{
    return color::kLumaR * rgb.x + color::kLumaG * rgb.y + color::kLumaB * rgb.z;
}

double smoothstep(double edge0, double edge1, double x)
{
    const double t = std::clamp((x - edge0) / (edge1 - edge0), 0.0, 1.0);
    return t * t * (3.0 - 2.0 * t);
}

// 1 at the light, falling smoothly to 0 at its range (the window of real-time engines'
// inverse-square lights: (1 − (d/r)⁴)², so a lamp has a finite reach).
double rangeWindow(double distance, double range)
{
    const double ratio = distance / range;
    const double w = std::max(0.0, 1.0 - ratio * ratio * ratio * ratio);
    return w * w;
}

} // namespace

std::optional<Light> rigLight(const VirtualLightComponent& light, const VirtualLightPose& pose, const glm::dvec3& lit_centre,
                              NodeId node)
{
    if (!light.enabled || light.intensity <= 0.0)
        return std::nullopt;
    glm::dvec3 towards_light;
    double scale = 1.0;
    double distance = 0.0; // from the lit centre, clamped as the shaders clamp it
    if (light.kind == VirtualLightKind::Directional) {
        towards_light = -pose.forward;
    } else {
        const glm::dvec3 offset = pose.position - lit_centre;
        const double length = glm::length(offset);
        towards_light = length > 0.0 ? offset / length : -pose.forward;
        distance = std::max(length, kMinVirtualLightDistance);
        scale = rangeWindow(length, light.range) / (distance * distance);
        if (light.kind == VirtualLightKind::Spot) {
            // The centre's angle from the spot's axis against the cone's half-angle.
            const double cos_angle = glm::dot(pose.forward, -towards_light);
            const double outer = light.spot_angle_deg * kDegrees;
            const double inner = outer * (1.0 - kSpotEdgeFraction);
            scale *= smoothstep(std::cos(outer), std::cos(inner), cos_angle);
        }
    }
    const glm::dvec3 irradiance = light.colour.rgb * (light.intensity * scale);
    const double peak = std::max({irradiance.x, irradiance.y, irradiance.z});
    if (!(peak > 0.0) || glm::length(towards_light) == 0.0)
        return std::nullopt;
    Light l;
    l.id = kVirtualLightIdBase + static_cast<int>(node % static_cast<NodeId>(kVirtualLightIdBase));
    l.direction = glm::normalize(towards_light);
    l.elevation_deg = std::asin(std::clamp(l.direction.z, -1.0, 1.0)) / kDegrees;
    l.azimuth_deg = std::atan2(l.direction.x, l.direction.y) / kDegrees;
    l.color = irradiance / peak;
    l.irradiance_rgb = irradiance;
    l.irradiance = luminance(irradiance);
    l.shadow_softness = 0.0; // a lamp of no size: hard shadows
    if (light.kind != VirtualLightKind::Directional) {
        l.placement = LightPlacement::Pinned;
        l.distance_m = distance;
        l.position = pose.position;
    }
    return l;
}

void mergeLights(const std::vector<Light>& real, const std::vector<Light>& virtual_lights, std::vector<Light>& merged)
{
    // std::merge is stable (ties: `real` first) and allocates nothing once `merged` is large enough.
    merged.resize(real.size() + virtual_lights.size());
    std::merge(real.begin(), real.end(), virtual_lights.begin(), virtual_lights.end(), merged.begin(),
               [](const Light& a, const Light& b) { return a.irradiance > b.irradiance; });
}

} // namespace lumis
