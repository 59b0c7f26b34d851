#pragma once
// Detection of the real light sources in an equirectangular radiance map (docs/lights.md).
#include <lumis/core/image/panorama.hpp>
#include <lumis/core/lights/light_estimate.hpp>

#include <memory>

namespace lumis {

struct LightDetectionOptions {
    LightDetectionMode mode = LightDetectionMode::Sphere;
    // Regions are found on a block-averaged copy at most this wide (0 = full resolution);
    // sphere mode then measures each light on the full-resolution pixels around it.
    int working_width = 1024;
    double min_power_fraction = 0.005; // drop lights delivering less of the map's total irradiance
    double merge_angle_deg = 1.0;      // lights whose discs are closer than this become one
    int max_lights = 16;

    // Sphere mode.
    double detection_ratio = 8.0;     // candidate pixels exceed this × the background luminance
    double min_radiance = 0.0;        // and this luminance (a static threshold, e.g. behind
                                      // polarizing films: polarization/false_light.hpp); 0 = none
    double min_contrast = 4.0;        // a light's mean radiance ÷ its surroundings; lit walls,
                                      // hot spots and sky gradients stay below it
    double min_contrast_saturated = 1.5; // same for clipped LDR lights (clipping hides contrast)
    double min_flatness = 0.8;        // emitters have sharp edges: mean/peak of the core above the
                                      // background; lit walls and hot spots are ≈ 0.6–0.7
    double strong_contrast = 30.0;    // above this contrast no sharp edge is needed (glare)
    int max_candidates = 64;          // bounds the work on pathological (very textured) maps

    // Thesis mode.
    double thesis_static_threshold = -1.0; // 8-bit level; < 0 = automatic (histogram median)
    double thesis_median_sigma = 0.33;     // automatic threshold = (1 + sigma) × median
    int thesis_erode_size = 3;             // dilation uses three times this size
    double thesis_blur_sigma = 1.5;        // Gaussian blur, in working-resolution pixels
};

// Throws lumis::Error when the options are out of range (names the option).
void validate(const LightDetectionOptions& options);

// Finds the lights. Never throws for pixel content: NaN/Inf pixels are ignored and counted.
LightEstimate detectIncidentLights(const Panorama& panorama, const LightDetectionOptions& options = {});

// The same, keeping its buffers between frames (use one per video stream).
class LightDetector {
public:
    LightDetector();
    ~LightDetector();
    LightDetector(LightDetector&&) noexcept;
    LightDetector& operator=(LightDetector&&) noexcept;

    LightEstimate detect(const Panorama& panorama, const LightDetectionOptions& options = {});

private:
    struct Buffers;
    std::unique_ptr<Buffers> buffers_;
};

} // namespace lumis
