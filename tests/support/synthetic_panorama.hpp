#pragma once
// Analytic equirectangular panoramas with known lights, for tests and benchmarks.
// Every pixel's value is the exact average over the pixel's footprint on the sphere
// (supersampled), so a disc light's radiance-weighted centroid is its true direction.
#include <lumis/core/capture/frame_source.hpp>
#include <lumis/core/image/panorama.hpp>
#include <lumis/core/lights/light_estimate.hpp>

#include <glm/vec3.hpp>

#include <cstdint>
#include <vector>

namespace lumis::test {

struct DiscLight {
    glm::dvec3 direction;       // unit vector towards the light's centre (lumis world frame)
    double angular_radius_deg;  // disc radius
    glm::dvec3 radiance;        // linear RGB radiance inside the disc
};

enum class Background {
    Uniform,     // constant `background` radiance
    Noisy,       // constant × (1 + noise_amplitude · uniform noise in [−1, 1]) per pixel
    Textured,    // smooth log-normal-like blobs and stripes (a "room"), contrast ~ texture_contrast
    SkyGradient, // bright broad sky above the horizon, darker ground below
};

struct SyntheticScene {
    int width = 2048;                      // height = width / 2
    std::vector<DiscLight> lights;
    Background background_kind = Background::Uniform;
    glm::dvec3 background{0.5, 0.5, 0.5};  // mean background radiance (linear RGB)
    double noise_amplitude = 0.1;
    double texture_contrast = 4.0;         // ratio brightest/darkest of the texture
    std::uint32_t seed = 1;
    int supersampling = 4;                 // samples per pixel edge inside pixels a disc touches
};

// Renders the scene as a CV_32FC3 panorama (HDR; clip_level = +inf).
Panorama renderSyntheticPanorama(const SyntheticScene& scene);

// A 360° camera frame for the pipeline: `lights` over a dim noisy room (radiance 0.05 ± 5 %),
// `width` × width/2, linear float (PixelFormat::RgbFloat); its sequence number is `seed`.
Frame noisyRoomFrame(const std::vector<DiscLight>& lights, std::uint32_t seed = 1, int width = 512);

// Clips and quantises to 8-bit sRGB and decodes back, like a PNG from an LDR camera
// (clip_level = 1).
Panorama toLowDynamicRange(const Panorama& hdr, double exposure = 1.0);

// Angle between two directions in degrees (robust near 0 and 180°).
double angleBetweenDeg(const glm::dvec3& a, const glm::dvec3& b);

// A white estimated light of the given irradiance (a light rig's input in scene tests).
Light makeLight(const glm::dvec3& direction, double irradiance);

// Unit direction from azimuth/elevation in degrees (lumis convention).
glm::dvec3 directionFromDegrees(double azimuth_deg, double elevation_deg);

} // namespace lumis::test
