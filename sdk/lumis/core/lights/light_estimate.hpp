#pragma once
// What light detection returns: the real light sources seen in a radiance map.
#include <lumis/core/environment/spherical_harmonics.hpp>

#include <glm/vec3.hpp>

#include <vector>

namespace lumis {

enum class LightDetectionMode {
    Sphere, // default: regions and centroids on the sphere, background-relative threshold
    Thesis, // Alhakamy (2020): 8-bit luminance, blur, median threshold, morphology, contours
};

// A light's polarization, summed over its region (docs/polarization.md); measured only when
// polarized captures were given.
struct LightPolarization {
    bool measured = false;
    double dolp = 0.0;           // degree of linear polarization of the region's summed Stokes vector
    double aolp_deg = 0.0;       // its angle, [0, 180): 0 = local vertical, 90 = local horizontal
    double dolp_threshold = 0.0; // above this the region counts as polarized (grows as S0 falls)
    bool uncertain = false;      // saturated pixels in a capture: DoLP unreliable, not judged
};

// How a light got a position (docs/lights.md, "Positions"). Without one it is a distant direction.
enum class LightPlacement {
    None,   // directional: no depth known along its direction
    Pinned, // the user's distance (LightPin::distance_m)
    Mesh,   // its ray from the panorama's position met the real-scene mesh
    Plane,  // its ray met a detected plane (a ceiling lamp)
};

const char* toString(LightPlacement placement);

// Longest distance a light may be placed at, metres: beyond it a room's light is as good as
// directional, and the range keeps positions far from float overflow in the renderer.
inline constexpr double kMaxLightDistance = 1000.0;

struct Light {
    int id = 0;                          // identity across frames: the LightTracker's stable id (> 0,
                                         // never reused); 0 = not tracked (a one-shot detection)
    glm::dvec3 direction{0.0, 0.0, 1.0}; // unit vector from the scene towards the light (world)
    double azimuth_deg = 0.0;            // from +Y towards +X, (−180, 180]
    double elevation_deg = 0.0;          // +90 is the zenith (+Z)
    glm::dvec3 color{1.0, 1.0, 1.0};     // linear RGB, largest component 1
    double intensity = 0.0;              // mean luminance of the light's radiance over its disc
    double relative_intensity = 0.0;     // intensity ÷ the map's mean luminance (the thesis' measure)
    glm::dvec3 irradiance_rgb{0.0};      // ∫ L dω over the light, background removed (linear RGB)
    double irradiance = 0.0;             // luminance of irradiance_rgb
    double solid_angle_sr = 0.0;         // area of the light's disc on the sphere
    double angular_radius_deg = 0.0;     // radius of a disc of that solid angle
    double shadow_softness = 0.0;        // 0 = hard (point-like) … 1 = fully soft (broad), see docs/lights.md
    bool saturated = false;              // the source clipped inside the light: intensity and
                                         // irradiance are lower bounds
    LightPolarization polarization;
    // Where the light is, when the scene knows its depth; placement None leaves it directional.
    LightPlacement placement = LightPlacement::None;
    double distance_m = 0.0;  // from the panorama's position along `direction`; 0 when None
    glm::dvec3 position{0.0}; // panorama position + distance_m · direction (world); unused when None
};

// Why a measured candidate is not among the lights. Nothing is dropped silently: the estimate
// keeps these so a user can see, and override, each decision.
enum class RejectionReason {
    Reflection, // clearly polarized: a specular reflection off a dielectric (glass, floor, screen)
    Glare,      // bright, but without an emitter's contrast or sharp edges: a lit wall, a hot spot,
                // a halo around a light
    Uncertain,  // polarization unreliable (saturated) and the options reject such candidates
    Weak,       // delivers less than min_power_fraction of the map's irradiance
    TooMany,    // beyond max_lights
    Suppressed, // the user says it is not a light (a suppressing LightPin, light_pins.hpp)
};

const char* toString(RejectionReason reason);

struct RejectedLight {
    Light light;            // measured like a light
    RejectionReason reason;
    std::string detail;     // the numbers behind the decision, e.g. "DoLP 0.41 > 0.03"
};

// Whether an estimate can be trusted yet (as ARCore's LightEstimate.State). A one-shot detection
// is Ok; the live pipeline reports NotReady until its light filter could confirm a light
// (docs/live.md): the lights are then the raw detections of the frame.
enum class EstimateState {
    Ok,       // the estimate of this frame (filtered, when the filter is on)
    NotReady, // no 360° frame yet, or the filter has not confirmed a light yet: raw detections
};

inline const char* toString(EstimateState state) { return state == EstimateState::Ok ? "ok" : "not_ready"; }

struct LightEstimate {
    std::vector<Light> lights;       // strongest first (by irradiance)
    std::vector<RejectedLight> rejected; // candidates that are not lights, and why (sphere mode)
    int width = 0, height = 0;       // of the panorama
    int working_width = 0;           // resolution the regions were found at
    double background_luminance = 0; // robust (solid-angle-weighted median) luminance of the map
    double threshold = 0;            // luminance a candidate pixel had to exceed
    double total_irradiance = 0;     // ∫ Y dω over the whole sphere
    long long nonfinite_pixels = 0;  // NaN/Inf pixels, ignored
    long long negative_pixels = 0;   // pixels with a negative channel: averaged in, blocks clamped at 0
    long long saturated_values = 0;  // values past FLT_MAX (finite input near it): stored as FLT_MAX
    int candidates = 0;              // regions measured before the contrast/shape/power/merge rules
    double time_ms = 0;              // wall time of the whole detection
    EstimateState state = EstimateState::Ok;
    double timestamp_s = 0;          // capture time of the frame it was estimated from (0: a still)

    // Order-2 radiance SH of the whole map, and of the map with the reported lights removed
    // (their pixels replaced by the background around them): a renderer that adds the lights
    // as direct lights uses ambient_sh for the rest, so their energy is not counted twice.
    SphericalHarmonics sh;
    SphericalHarmonics ambient_sh;
};

} // namespace lumis
