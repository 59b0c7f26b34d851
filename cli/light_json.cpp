#include "light_json.hpp"

#include <lumis/core/lights/light_estimate.hpp>

#include <nlohmann/json.hpp>

namespace lumis::cli {

nlohmann::json lightJson(const Light& l)
{
    nlohmann::json j = {
        {"id", l.id},
        {"direction", {l.direction.x, l.direction.y, l.direction.z}},
        {"azimuth_deg", l.azimuth_deg},
        {"elevation_deg", l.elevation_deg},
        {"color", {l.color.r, l.color.g, l.color.b}},
        {"intensity", l.intensity},
        {"relative_intensity", l.relative_intensity},
        {"irradiance", l.irradiance},
        {"irradiance_rgb", {l.irradiance_rgb.r, l.irradiance_rgb.g, l.irradiance_rgb.b}},
        {"solid_angle_sr", l.solid_angle_sr},
        {"angular_radius_deg", l.angular_radius_deg},
        {"shadow_softness", l.shadow_softness},
        {"saturated", l.saturated},
        // Where the light is (docs/lights.md, "Positions"): null position for a direction only.
        {"placement", toString(l.placement)},
        {"distance_m", l.distance_m},
        {"position", l.placement == LightPlacement::None ? nlohmann::json(nullptr)
                                                         : nlohmann::json{l.position.x, l.position.y, l.position.z}},
    };
    if (l.polarization.measured)
        j["polarization"] = {{"dolp", l.polarization.dolp},
                             {"aolp_deg", l.polarization.aolp_deg},
                             {"dolp_threshold", l.polarization.dolp_threshold},
                             {"uncertain", l.polarization.uncertain}};
    return j;
}

nlohmann::json rejectedLightJson(const RejectedLight& rejected)
{
    nlohmann::json j = lightJson(rejected.light);
    j["reason"] = toString(rejected.reason);
    j["detail"] = rejected.detail;
    return j;
}

} // namespace lumis::cli
