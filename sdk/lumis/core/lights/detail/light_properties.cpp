#include <lumis/core/lights/detail/light_properties.hpp>

#include <lumis/core/image/color.hpp>
#include <lumis/core/sphere/equirect.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace lumis {

double angularRadiusDegFromSolidAngle(double solid_angle_sr)
{
    const double c = std::clamp(1.0 - solid_angle_sr / (2.0 * equirect::kPi), -1.0, 1.0);
    return equirect::degrees(std::acos(c));
}

double shadowSoftnessFromAngularRadius(double angular_radius_deg)
{
    const double r = std::clamp(angular_radius_deg, 0.0, 89.0);
    return std::clamp(std::tan(equirect::radians(r)) / std::tan(equirect::radians(15.0)), 0.0, 1.0);
}

void completeLight(Light& light)
{
    const double len = glm::length(light.direction);
    light.direction = len > 0.0 ? light.direction / len : glm::dvec3(0.0, 0.0, 1.0);
    light.azimuth_deg = equirect::degrees(equirect::azimuthOf(light.direction));
    light.elevation_deg = equirect::degrees(equirect::elevationOf(light.direction));
    light.irradiance_rgb = glm::max(light.irradiance_rgb, glm::dvec3(0.0));
    light.irradiance = color::kLumaR * light.irradiance_rgb.r + color::kLumaG * light.irradiance_rgb.g +
                       color::kLumaB * light.irradiance_rgb.b;
    const double peak = std::max({light.irradiance_rgb.r, light.irradiance_rgb.g, light.irradiance_rgb.b});
    if (peak > 0.0)
        light.color = light.irradiance_rgb / peak;
    light.angular_radius_deg = angularRadiusDegFromSolidAngle(light.solid_angle_sr);
    light.shadow_softness = shadowSoftnessFromAngularRadius(light.angular_radius_deg);
}

} // namespace lumis
