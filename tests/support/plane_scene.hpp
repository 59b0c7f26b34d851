#pragma once
// Analytic scenes for plane detection tests and benchmarks: rectangular patches sampled
// uniformly with Gaussian noise along their normal, plus uniform outliers in a box.
// The room: 4 × 4 m floor (z = 0), walls x = −2 and y = +2 (2.5 m high), a 1.2 × 0.8 m table top
// at z = 0.75, sensor at (0.5, 0.5, 1.6).
#include <lumis/core/geometry/point_cloud.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

namespace lumis::test {

struct Patch {
    glm::dvec3 centre;
    glm::dvec3 half_u, half_v; // half edge vectors; normal = normalize(half_u × half_v)
    int count;
    glm::dvec3 normal() const { return glm::normalize(glm::cross(half_u, half_v)); }
    double offset() const { return glm::dot(normal(), centre); }
};

struct PlaneScene {
    PointCloud cloud;
    std::vector<Patch> patches;
};

inline PlaneScene samplePatches(const std::vector<Patch>& patches, double noise, int outliers, glm::dvec3 box_min,
                                glm::dvec3 box_max, std::uint64_t seed, glm::dvec3 sensor = {0.5, 0.5, 1.6})
{
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> uni(-1.0, 1.0);
    std::normal_distribution<double> gauss(0.0, noise > 0.0 ? noise : 1.0);
    PlaneScene s;
    s.patches = patches;
    s.cloud.sensor = sensor;
    for (const Patch& p : patches) {
        const glm::dvec3 n = p.normal();
        for (int i = 0; i < p.count; ++i)
            s.cloud.points.push_back(p.centre + uni(rng) * p.half_u + uni(rng) * p.half_v +
                                     (noise > 0.0 ? gauss(rng) : 0.0) * n);
    }
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int i = 0; i < outliers; ++i)
        s.cloud.points.push_back(box_min + glm::dvec3(unit(rng), unit(rng), unit(rng)) * (box_max - box_min));
    std::shuffle(s.cloud.points.begin(), s.cloud.points.end(), rng);
    return s;
}

inline Patch floorPatch(int n) { return {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, n}; }
inline Patch wallX(int n) { return {{-2, 0, 1.25}, {0, 2, 0}, {0, 0, 1.25}, n}; }   // normal +X (inwards)
inline Patch wallY(int n) { return {{0, 2, 1.25}, {2, 0, 0}, {0, 0, 1.25}, n}; }    // normal −Y (inwards)
inline Patch tablePatch(int n) { return {{0.8, -0.8, 0.75}, {0.6, 0, 0}, {0, 0.4, 0}, n}; }

// The room with `total` points, 10 % of them outliers; surfaces sampled by area (the table
// gets at least 4 % so it is a plane at any size).
inline PlaneScene roomScene(int total, double noise = 0.005, std::uint64_t seed = 7)
{
    const int outliers = total / 10;
    const int surface = total - outliers;
    const int table = std::max(surface / 25, 1);
    const int rest = surface - table; // floor 16 m², each wall 10 m²
    const int floor = rest * 16 / 36, wall = (rest - floor) / 2;
    return samplePatches({floorPatch(floor), wallX(wall), wallY(rest - floor - wall), tablePatch(table)}, noise,
                         outliers, {-2, -2, 0}, {2, 2, 2.5}, seed);
}

} // namespace lumis::test
