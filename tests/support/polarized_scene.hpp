#pragma once
// A physically built polarized test room (docs/polarization.md): unpolarized lamps above a
// glossy dielectric floor that mirrors them — each reflection polarized as the Fresnel equations
// say for its angle of incidence (s, horizontal, stronger) — a bright diffuse white wall, and
// sensor noise, captured through a linear polarizer at any set of angles.
#include <lumis/core/polarization/polarizer.hpp>
#include <lumis/core/polarization/stokes.hpp>
#include "support/synthetic_panorama.hpp"

#include <cstdint>
#include <vector>

namespace lumis::test {

struct PolarizedRoom {
    int width = 1024;
    std::vector<DiscLight> lamps;          // unpolarized emitters, above the horizon
    double floor_ior = 1.5;                // the floor's refractive index (glass, polished stone, varnish)
    bool mirror_lamps = true;              // the floor's mirror images of the lamps
    bool white_wall = true;                // a large bright diffuse wall (unpolarized, 25° radius)
    double wall_brightness = 6.0;          // its radiance ÷ the room's (lit, not emitting)
    glm::dvec3 background{0.3, 0.3, 0.3};  // the rest of the room
    double read_sigma = 0.0;               // capture noise: σ² = read² + shot_gain × signal
    double shot_gain = 0.0;
    std::uint32_t seed = 1;
};

struct PolarizedRoomTruth {
    std::vector<glm::dvec3> lamps;          // directions
    std::vector<glm::dvec3> reflections;    // directions of the mirror images (z < 0)
    std::vector<double> reflection_dolp;    // their degree of polarization (Fresnel)
    std::vector<double> reflection_incidence_deg;
};

// The captures at `analyser_deg` (clip_level = +inf), and what they show.
std::vector<PolarizedCapture> renderPolarizedRoom(const PolarizedRoom& room, const std::vector<double>& analyser_deg,
                                                  PolarizedRoomTruth* truth = nullptr);

// The room as a camera without a polarizer sees it (S0).
Panorama renderUnpolarizedRoom(const PolarizedRoom& room);

// The room through a chain of polarizing films, as an 8-bit camera at `exposure` records it
// (clipped, quantised; clip_level 1): the thesis' set-up.
Panorama renderThroughFilterChain(const PolarizedRoom& room, const FilterChain& chain, double exposure);

} // namespace lumis::test
