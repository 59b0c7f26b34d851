#include <lumis/core/lights/light_pins.hpp>

#include <lumis/core/error.hpp>
#include <lumis/core/image/color.hpp>
#include <lumis/core/lights/detail/light_properties.hpp>
#include <lumis/core/sphere/equirect.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

namespace lumis {
namespace {

std::string number(double value)
{
    char text[32];
    std::snprintf(text, sizeof text, "%.9g", value);
    return text;
}

void requireIn(double value, double low, double high, bool low_open, const std::string& where, const char* field,
               const char* range)
{
    const bool inside = std::isfinite(value) && (low_open ? value > low : value >= low) && value <= high;
    if (!inside)
        throw Error(where + "." + field + ": expected " + range + ", not " + number(value));
}

glm::dvec3 directionOfDegrees(double azimuth_deg, double elevation_deg)
{
    return equirect::directionFromAngles(equirect::radians(azimuth_deg), equirect::radians(elevation_deg));
}

// Great-circle angle, accurate for small and for near-opposite angles alike (acos of the dot
// product loses precision near 0°).
double angleDeg(const glm::dvec3& a, const glm::dvec3& b)
{
    return equirect::degrees(std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)));
}

// The nearest entry not claimed by an earlier pin within kLightPinMatchDeg of `match`.
template <class Entry, class DirectionOf>
std::optional<std::size_t> nearestUnclaimed(const std::vector<Entry>& entries, const std::vector<bool>& claimed,
                                            const glm::dvec3& match, DirectionOf directionOf)
{
    std::optional<std::size_t> best;
    double best_angle = kLightPinMatchDeg;
    for (std::size_t k = 0; k < entries.size(); ++k) {
        if (claimed[k])
            continue;
        const glm::dvec3 d = directionOf(entries[k]);
        const double length = glm::length(d);
        if (!(length > 0.0) || !std::isfinite(length))
            continue;
        const double angle = angleDeg(d / length, match);
        if (angle <= best_angle) {
            best_angle = angle;
            best = k;
        }
    }
    return best;
}

// The light as the pin holds it. `base` supplies what a pin does not set (id, polarization).
Light pinnedLight(const LightPin& pin, Light base, double total_irradiance, const glm::dvec3& panorama_position)
{
    Light& light = base;
    light.direction = directionOfDegrees(pin.azimuth_deg, pin.elevation_deg);
    light.azimuth_deg = equirect::degrees(equirect::azimuthOf(light.direction));
    light.elevation_deg = equirect::degrees(equirect::elevationOf(light.direction));
    const double peak = std::max({pin.colour.r, pin.colour.g, pin.colour.b});
    light.color = pin.colour / peak;
    const double colour_luminance = color::kLumaR * light.color.r + color::kLumaG * light.color.g + color::kLumaB * light.color.b;
    light.irradiance = pin.irradiance;
    light.irradiance_rgb = light.color * (pin.irradiance / colour_luminance);
    light.angular_radius_deg = pin.angular_radius_deg;
    light.solid_angle_sr = 2.0 * equirect::kPi * (1.0 - std::cos(equirect::radians(pin.angular_radius_deg)));
    light.shadow_softness = shadowSoftnessFromAngularRadius(pin.angular_radius_deg);
    light.intensity = pin.irradiance / light.solid_angle_sr; // mean luminance over the disc
    const double mean_luminance = total_irradiance / (4.0 * equirect::kPi);
    light.relative_intensity = mean_luminance > 0.0 ? light.intensity / mean_luminance : 0.0;
    light.saturated = false; // the user's values are not a clipped measurement
    if (pin.distance_m) {
        light.placement = LightPlacement::Pinned;
        light.distance_m = *pin.distance_m;
        light.position = panorama_position + light.distance_m * light.direction;
    } else {
        light.placement = LightPlacement::None;
        light.distance_m = 0.0;
        light.position = glm::dvec3(0.0);
    }
    return light;
}

std::string suppressedDetail(const LightPin& pin)
{
    char text[96];
    std::snprintf(text, sizeof text, "suppressed by the user's pin at azimuth %.1f°, elevation %.1f°", pin.match_azimuth_deg,
                  pin.match_elevation_deg);
    return text;
}

} // namespace

void validate(const LightPin& pin, const std::string& where)
{
    requireIn(pin.match_azimuth_deg, -180.0, 180.0, false, where, "match_azimuth_deg", "degrees in [-180, 180]");
    requireIn(pin.match_elevation_deg, -90.0, 90.0, false, where, "match_elevation_deg", "degrees in [-90, 90]");
    requireIn(pin.azimuth_deg, -180.0, 180.0, false, where, "azimuth_deg", "degrees in [-180, 180]");
    requireIn(pin.elevation_deg, -90.0, 90.0, false, where, "elevation_deg", "degrees in [-90, 90]");
    const char* channels[] = {"colour.r", "colour.g", "colour.b"};
    for (int c = 0; c < 3; ++c)
        if (!std::isfinite(pin.colour[c]) || pin.colour[c] < 0.0)
            throw Error(where + "." + channels[c] + ": expected a finite linear value >= 0, not " + number(pin.colour[c]));
    if (std::max({pin.colour.r, pin.colour.g, pin.colour.b}) <= 0.0)
        throw Error(where + ".colour: all three channels are 0 (a light needs a colour; give its brightness in irradiance)");
    if (!std::isfinite(pin.irradiance) || pin.irradiance < 0.0)
        throw Error(where + ".irradiance: expected a finite value >= 0, not " + number(pin.irradiance));
    requireIn(pin.angular_radius_deg, 0.0, 90.0, true, where, "angular_radius_deg", "degrees in (0, 90]");
    if (pin.distance_m)
        requireIn(*pin.distance_m, 0.0, kMaxLightDistance, true, where, "distance_m", "metres in (0, 1000]");
}

LightPin pinOf(const Light& light)
{
    LightPin pin;
    pin.match_azimuth_deg = pin.azimuth_deg = light.azimuth_deg;
    pin.match_elevation_deg = pin.elevation_deg = light.elevation_deg;
    const double peak = std::max({light.color.r, light.color.g, light.color.b});
    pin.colour = std::isfinite(peak) && peak > 0.0 ? glm::max(light.color / peak, glm::dvec3(0.0)) : glm::dvec3(1.0);
    pin.irradiance = std::isfinite(light.irradiance) ? std::max(light.irradiance, 0.0) : 0.0;
    // A detection's size is > 0; the thesis mode and hand-made lights may give none.
    const double radius = std::isfinite(light.angular_radius_deg) ? light.angular_radius_deg : 0.0;
    pin.angular_radius_deg = std::clamp(radius, 0.01, 90.0);
    if (light.placement != LightPlacement::None && std::isfinite(light.distance_m) && light.distance_m > 0.0)
        pin.distance_m = std::min(light.distance_m, kMaxLightDistance);
    return pin;
}

void applyLightPins(LightEstimate& estimate, const std::vector<LightPin>& pins, const glm::dvec3& panorama_position)
{
    if (pins.empty())
        return;
    // Pins match the estimate as detected, not the lights earlier pins made.
    std::vector<Light> lights = std::move(estimate.lights);
    std::vector<RejectedLight> rejected = std::move(estimate.rejected);
    std::vector<bool> light_claimed(lights.size(), false), rejected_claimed(rejected.size(), false);
    std::vector<bool> rejected_promoted(rejected.size(), false);
    std::vector<const LightPin*> suppressed_by(lights.size(), nullptr);
    std::vector<Light> added;
    const auto lightDirection = [](const Light& l) { return l.direction; };
    const auto rejectedDirection = [](const RejectedLight& r) { return r.light.direction; };

    for (const LightPin& pin : pins) {
        const glm::dvec3 match = directionOfDegrees(pin.match_azimuth_deg, pin.match_elevation_deg);
        if (const std::optional<std::size_t> k = nearestUnclaimed(lights, light_claimed, match, lightDirection)) {
            light_claimed[*k] = true;
            if (pin.suppress)
                suppressed_by[*k] = &pin;
            else
                lights[*k] = pinnedLight(pin, lights[*k], estimate.total_irradiance, panorama_position); // keeps its id
            continue;
        }
        if (pin.suppress)
            continue; // nothing to suppress: the detector does not report it this frame
        if (const std::optional<std::size_t> k = nearestUnclaimed(rejected, rejected_claimed, match, rejectedDirection)) {
            rejected_claimed[*k] = true;
            rejected_promoted[*k] = true;
            added.push_back(pinnedLight(pin, rejected[*k].light, estimate.total_irradiance, panorama_position));
            continue;
        }
        added.push_back(pinnedLight(pin, Light{}, estimate.total_irradiance, panorama_position)); // id 0: no track
    }

    estimate.lights.clear();
    estimate.rejected.clear();
    for (std::size_t k = 0; k < rejected.size(); ++k)
        if (!rejected_promoted[k])
            estimate.rejected.push_back(std::move(rejected[k]));
    for (std::size_t k = 0; k < lights.size(); ++k) {
        if (suppressed_by[k])
            estimate.rejected.push_back({std::move(lights[k]), RejectionReason::Suppressed, suppressedDetail(*suppressed_by[k])});
        else
            estimate.lights.push_back(std::move(lights[k]));
    }
    for (Light& light : added)
        estimate.lights.push_back(std::move(light));
    std::stable_sort(estimate.lights.begin(), estimate.lights.end(),
                     [](const Light& a, const Light& b) { return a.irradiance > b.irradiance; });
}

} // namespace lumis
