#include <editor/core/light_pin_edit.hpp>

#include <lumis/core/error.hpp>
#include <lumis/core/lights/detect_incident_lights.hpp>
#include <lumis/core/sphere/equirect.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <string>

namespace lumis::editor {
namespace {

// A pin's held direction is the light's to rounding (applyLightPins computes it from the pin).
constexpr double kHeldDirectionToleranceDeg = 1e-6;

double angleDeg(const glm::dvec3& a, const glm::dvec3& b)
{
    return equirect::degrees(std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)));
}

glm::dvec3 directionOfDegrees(double azimuth_deg, double elevation_deg)
{
    return equirect::directionFromAngles(equirect::radians(azimuth_deg), equirect::radians(elevation_deg));
}

glm::dvec3 unitOr(const glm::dvec3& d, const glm::dvec3& fallback)
{
    const double length = glm::length(d);
    return length > 0.0 && std::isfinite(length) ? d / length : fallback;
}

} // namespace

double effectiveDetectionRatio(const EstimateSettings& settings)
{
    return settings.detection_ratio.value_or(LightDetectionOptions{}.detection_ratio);
}

double effectiveMinPowerFraction(const EstimateSettings& settings)
{
    return settings.min_power_fraction.value_or(LightDetectionOptions{}.min_power_fraction);
}

int effectiveDetectionWidth(const EstimateSettings& settings)
{
    if (settings.detection_width > 0)
        return settings.detection_width;
    const int still = LightDetectionOptions{}.working_width; // FramePipelineOptions::stillFrame's
    return still > 0 ? still : kFullResolutionDetectionWidth;
}

std::optional<std::size_t> pinHolding(const std::vector<LightPin>& pins, const Light& light)
{
    const glm::dvec3 d = unitOr(light.direction, glm::dvec3(0.0));
    if (d == glm::dvec3(0.0))
        return std::nullopt;
    for (std::size_t k = 0; k < pins.size(); ++k)
        if (!pins[k].suppress && angleDeg(directionOfDegrees(pins[k].azimuth_deg, pins[k].elevation_deg), d) <= kHeldDirectionToleranceDeg)
            return k;
    return std::nullopt;
}

std::optional<std::size_t> pinSuppressing(const std::vector<LightPin>& pins, const RejectedLight& rejected)
{
    if (rejected.reason != RejectionReason::Suppressed)
        return std::nullopt;
    const glm::dvec3 d = unitOr(rejected.light.direction, glm::dvec3(0.0));
    std::optional<std::size_t> best;
    double best_angle = kLightPinMatchDeg;
    for (std::size_t k = 0; k < pins.size(); ++k) {
        if (!pins[k].suppress)
            continue;
        const double angle = angleDeg(directionOfDegrees(pins[k].match_azimuth_deg, pins[k].match_elevation_deg), d);
        if (angle <= best_angle) {
            best_angle = angle;
            best = k;
        }
    }
    return best;
}

std::optional<std::size_t> lightAtViewPoint(const LightEstimate& estimate, double x, double y, double width, double height,
                                            double reach_px)
{
    std::optional<std::size_t> best;
    double best_distance = 0.0;
    for (std::size_t k = 0; k < estimate.lights.size(); ++k) {
        const Light& light = estimate.lights[k];
        const glm::dvec2 uv = equirect::uvFromDirection(unitOr(light.direction, glm::dvec3(0.0, 0.0, 1.0)));
        double dx = std::abs(x - uv.x * width);
        dx = std::min(dx, width - dx); // the seam: u = 0 and u = 1 are one meridian
        const double dy = y - uv.y * height;
        const double distance = std::sqrt(dx * dx + dy * dy);
        const double disc_px = light.angular_radius_deg / 360.0 * width;
        if (distance <= std::max(reach_px, disc_px + reach_px * 0.5) && (!best || distance < best_distance)) {
            best = k;
            best_distance = distance;
        }
    }
    return best;
}

void LightPinEdit::run(SceneSettings settings) { stack_.execute(std::make_unique<SetSettings>(std::move(settings))); }

void LightPinEdit::setDetectionRatio(std::optional<double> ratio)
{
    SceneSettings settings = document_.settings();
    if (ratio && !std::isfinite(*ratio))
        throw Error("the detection threshold must be a finite ratio, not " + std::to_string(*ratio));
    settings.estimate.detection_ratio =
        ratio ? std::optional<double>(std::clamp(*ratio, kDetectionRatioSliderMin, kDetectionRatioSliderMax)) : std::nullopt;
    run(std::move(settings));
}

void LightPinEdit::setMinPowerFraction(std::optional<double> fraction)
{
    SceneSettings settings = document_.settings();
    if (fraction && !std::isfinite(*fraction))
        throw Error("the minimum power must be a finite fraction, not " + std::to_string(*fraction));
    settings.estimate.min_power_fraction =
        fraction ? std::optional<double>(std::clamp(*fraction, 0.0, kMinPowerFractionSliderMax)) : std::nullopt;
    run(std::move(settings));
}

void LightPinEdit::setDetectionWidth(int width)
{
    SceneSettings settings = document_.settings();
    settings.estimate.detection_width = width <= 0                              ? 0
                                        : width >= kFullResolutionDetectionWidth ? kFullResolutionDetectionWidth
                                                                                 : std::clamp(width, kDetectionWidthSliderMin, kDetectionWidthSliderMax);
    run(std::move(settings));
}

std::size_t LightPinEdit::addPin(const LightPin& pin)
{
    validate(pin, "the new light pin");
    SceneSettings settings = document_.settings();
    settings.estimate.light_pins.push_back(pin);
    const std::size_t index = settings.estimate.light_pins.size() - 1;
    run(std::move(settings));
    return index;
}

std::size_t LightPinEdit::pin(const Light& light)
{
    if (const std::optional<std::size_t> held = pinHolding(document_.settings().estimate.light_pins, light))
        return *held;
    return addPin(pinOf(light));
}

std::size_t LightPinEdit::promote(const RejectedLight& candidate) { return addPin(pinOf(candidate.light)); }

std::size_t LightPinEdit::suppress(const Light& light)
{
    LightPin pin = pinOf(light);
    pin.suppress = true;
    return addPin(pin);
}

void LightPinEdit::unpin(std::size_t index)
{
    SceneSettings settings = document_.settings();
    std::vector<LightPin>& pins = settings.estimate.light_pins;
    if (index >= pins.size())
        throw Error("no light pin " + std::to_string(index) + " to remove (the scene has " + std::to_string(pins.size()) + ")");
    pins.erase(pins.begin() + static_cast<std::ptrdiff_t>(index));
    run(std::move(settings));
}

void LightPinEdit::setPinValues(std::size_t index, const LightPin& values)
{
    SceneSettings settings = document_.settings();
    std::vector<LightPin>& pins = settings.estimate.light_pins;
    if (index >= pins.size())
        throw Error("no light pin " + std::to_string(index) + " to edit (the scene has " + std::to_string(pins.size()) + ")");
    LightPin pin = values;
    pin.match_azimuth_deg = pins[index].match_azimuth_deg;
    pin.match_elevation_deg = pins[index].match_elevation_deg;
    pin.suppress = pins[index].suppress;
    validate(pin, "light pin " + std::to_string(index));
    pins[index] = pin;
    run(std::move(settings));
}

void LightPinEdit::setPinDistance(std::size_t index, std::optional<double> distance_m)
{
    SceneSettings settings = document_.settings();
    std::vector<LightPin>& pins = settings.estimate.light_pins;
    if (index >= pins.size())
        throw Error("no light pin " + std::to_string(index) + " to place (the scene has " + std::to_string(pins.size()) + ")");
    if (pins[index].suppress)
        throw Error("light pin " + std::to_string(index) + " suppresses a detection: it holds no light to place");
    LightPin pin = pins[index];
    pin.distance_m = distance_m && *distance_m == 0.0 ? std::nullopt : distance_m; // 0: the field's "none"
    validate(pin, "light pin " + std::to_string(index));
    if (pin == pins[index])
        return; // nothing to undo
    pins[index] = pin;
    run(std::move(settings));
}

} // namespace lumis::editor
