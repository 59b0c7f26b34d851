#pragma once
// The user's word over the detector (the editor's light panel, a scene's settings.estimate
// .light_pins): a pin holds a light where the user put it, with the values the user gave, whatever
// the detector finds this frame; a suppressing pin removes a detection the user says is not a
// light. Pins are applied after detection and the temporal filter, so a live stream and a still
// frame obey them alike.
#include <lumis/core/lights/light_estimate.hpp>

#include <glm/vec3.hpp>

#include <optional>
#include <string>
#include <vector>

namespace lumis {

// A pin matches the detected light (or, failing that, the rejected candidate) nearest to its match
// direction within this angle.
inline constexpr double kLightPinMatchDeg = 10.0;

struct LightPin {
    // The detection it stands for: where that light was when the user pinned it.
    double match_azimuth_deg = 0.0;  // (−180, 180], from +Y towards +X
    double match_elevation_deg = 0.0; // [−90, 90]
    // true: the matched light is moved to the rejected candidates (reason Suppressed); the values
    // below are not used.
    bool suppress = false;
    // The light as the user holds it (replacing the matched one's, which keeps its id; added as a
    // new light when nothing matches, or promoted when a rejected candidate matches).
    double azimuth_deg = 0.0;
    double elevation_deg = 0.0;
    glm::dvec3 colour{1.0};         // linear RGB, each >= 0, not all 0 (normalised to max 1)
    double irradiance = 0.0;        // luminance of ∫ L dω over the light, >= 0
    double angular_radius_deg = 0.5; // (0, 90]: the disc's size, which sets its shadow softness
    // Metres from the panorama's position, (0, kMaxLightDistance]: the light becomes a positioned
    // one (placement Pinned), whatever a ray from the panorama meets. None: a direction only.
    // Last, so that aggregate initialisers written before it stay valid.
    std::optional<double> distance_m{}; // an explicit initialiser: older aggregate initialisers stay warning-free
    bool operator==(const LightPin&) const = default;
};

// Throws lumis::Error naming `where` and the field when a value is out of range or not finite.
void validate(const LightPin& pin, const std::string& where = "light pin");

// A pin holding `light` as it is now (match direction = its direction).
LightPin pinOf(const Light& light);

// Applies the pins in order. Each detected light or candidate is matched by at most one pin.
// The lights stay sorted strongest first. A pinned light with a distance is placed at
// panorama_position + distance · direction; one without loses any position it had (its
// direction may have moved), so a later placement (light_placement.hpp) may find one.
void applyLightPins(LightEstimate& estimate, const std::vector<LightPin>& pins,
                    const glm::dvec3& panorama_position = glm::dvec3(0.0));

} // namespace lumis
