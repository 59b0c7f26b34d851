#pragma once
// Internal: the two detection modes and the buffers they keep between frames.
#include <lumis/core/lights/detail/background_statistics.hpp>
#include <lumis/core/lights/detect_incident_lights.hpp>
#include <lumis/core/image/detail/working_image.hpp>
#include <lumis/core/sphere/detail/equirect_grid.hpp>
#include <lumis/core/sphere/detail/spherical_cap.hpp>

#include <glm/vec3.hpp>

#include <cstdint>
#include <vector>

namespace lumis::detail {

// A region found at the working resolution, before it is measured at full resolution.
struct LightCandidate {
    glm::dvec3 centre;    // unit vector
    double aperture = 0;  // radians: the cap that holds the light and its blur
    int owner = 0;        // its id in the ownership map
    bool skirt = false;   // its peak borders a brighter light: part of that light's glare
};

struct DetectionBuffers {
    WorkingImage work;
    EquirectGrid work_grid, full_grid;
    std::vector<double> histogram;
    cv::Mat owner;                         // CV_32S, working resolution: 0 = free, else candidate id
    std::vector<int> bright, seeds, stack, region;
    std::vector<double> region_power;
    std::vector<std::uint64_t> sort_keys;
    std::vector<RowSpan> spans;
    std::vector<float> ring_r, ring_g, ring_b;
    std::vector<int> aperture_index;
    std::vector<float> aperture_luminance;
    std::vector<LightCandidate> candidates;
    cv::Mat thesis_gray, thesis_blur, thesis_mask, thesis_region;
};

// Both modes start here: the working image, its grid and statistics, and the estimate's
// bookkeeping fields (size, working width, NaN count, background, total irradiance).
LuminanceStatistics beginEstimate(const Panorama& panorama, const LightDetectionOptions& options,
                                  DetectionBuffers& buffers, LightEstimate& estimate);

// Sphere mode, step 1: the prominent peaks above `threshold` whose region carries at least
// `min_power` (or reaches `clip`), brightest first, each grown over the pixels above half its
// peak (the light's core), then claiming its aperture; fills buffers.candidates.
void findCandidateRegions(double threshold, double background, double min_power, float clip,
                          int max_candidates, DetectionBuffers& buffers);

// What tells an emitter from a lit surface (docs/lights.md): emitters stand well above their
// surroundings and have sharp edges (a flat top), lit walls and reflections of broad lobes
// fall off smoothly.
struct CandidateShape {
    double contrast = 0;  // mean core radiance ÷ background
    double flatness = 0;  // (mean core − background) ÷ (peak − background): ≈ 0.9–1 for a disc,
                          // ≈ 0.7 for a smooth (Gaussian or inverse-square) blob
    int core_pixels = 0;  // full-resolution pixels above half the peak
    glm::dvec3 background{0.0}; // the ring's median radiance, which replaces the aperture in the ambient
};

// Sphere mode, step 2: measures a candidate on the full-resolution pixels of its aperture, with
// the background taken from a ring around it. `excess_sh` receives the SH projection of the
// aperture's excess over that background (what removing the light takes out of the map).
Light measureCandidate(const Panorama& panorama, const LightCandidate& candidate,
                       DetectionBuffers& buffers, CandidateShape& shape, SphericalHarmonics& excess_sh);

LightEstimate detectOnSphere(const Panorama& panorama, const LightDetectionOptions& options,
                             DetectionBuffers& buffers);
LightEstimate detectAsThesis(const Panorama& panorama, const LightDetectionOptions& options,
                             DetectionBuffers& buffers);

} // namespace lumis::detail
