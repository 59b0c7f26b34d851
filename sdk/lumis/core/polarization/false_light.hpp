#pragma once
// False-light rejection with polarization (docs/polarization.md). Light reflected specularly off
// a dielectric (a glossy floor, a window, a screen) is partially polarized as the Fresnel
// equations say; an emitter's light is not. Each light's Stokes vector is summed over its region
// — not judged per pixel — and a region whose degree of linear polarization is clearly above
// its noise floor is a reflection. The floor comes from the region's own noise (the fit residual
// of four or more captures, or a capture noise model), so it rises as the signal falls.
#include <lumis/core/lights/detect_incident_lights.hpp>
#include <lumis/core/polarization/polarizer.hpp>
#include <lumis/core/polarization/stokes.hpp>

namespace lumis {

// Noise of one capture pixel (linear radiance units): variance = read² + shot_gain × signal.
// Used when the captures carry no redundancy (3 angles) or to floor the empirical estimate.
struct CaptureNoise {
    double read_sigma = 0.0;
    double shot_gain = 0.0;
};

struct FalseLightOptions {
    double min_dolp = 0.05;      // below this a region is never called polarized: diffusers, lamp
                                 // glass and the sensor's own extinction leave a few per cent
    double noise_sigmas = 4.0;   // and it must exceed this many σ of its DoLP noise (a Rayleigh
                                 // tail: 4σ is a false call in e^-8 ≈ 3·10⁻⁴ of unpolarized lights)
    double region_scale = 1.25;  // the region is the light's disc grown by this factor (its blur)
    CaptureNoise noise;          // the model (the empirical residual is used when larger)
    bool reject_uncertain = false; // saturated regions: kept and flagged (false) or rejected
};

// Throws lumis::Error naming the option when one is out of range.
void validate(const FalseLightOptions& options);

// Measures every light's (and every rejected candidate's) polarization over its region and moves
// the clear reflections from `estimate.lights` to `estimate.rejected` (reason Reflection), their
// energy added back to `estimate.ambient_sh` (a reflection still lights the scene, from where it
// is). Throws lumis::Error when the Stokes image does not match the estimate's panorama size.
void rejectFalseLights(LightEstimate& estimate, const StokesImage& stokes, const FalseLightOptions& options = {});

// A panorama shot through a chain of polarizing films (the thesis' set-up, e.g. 0°, 45°, 90°).
struct FilterChainDetection {
    double transmission = 1.0;     // of unpolarized light: lights are scaled back by 1 / this
    double max_transmission = 1.0; // of fully polarized light at the most favourable angle
    double static_threshold = 0.0; // linear radiance in the filtered image, LDR only (0: HDR)
    LightDetectionOptions options; // the detection options adapted to the chain
};

// The static threshold is what a surface can at most reach through the chain: the camera's white
// (an LDR source's clip level) × max_transmission. Anything brighter must be an emitter; a white
// wall, glare and reflections of non-emitters stay below it. Throws lumis::Error for a chain that
// blocks unpolarized light (transmission 0, e.g. 0° then 90°).
FilterChainDetection adaptToFilterChain(const LightDetectionOptions& options, const FilterChain& chain, float clip_level);

// Detects the lights in a panorama shot through the chain: candidates above the static threshold
// and the detection's own, photometry scaled back by 1 / transmission.
LightEstimate detectThroughFilterChain(const Panorama& filtered, const FilterChain& chain,
                                       const LightDetectionOptions& options = {});

} // namespace lumis
