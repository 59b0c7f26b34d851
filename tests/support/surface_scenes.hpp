#pragma once
// Analytic scenes for the surface tests and benchmarks: points sampled on a sphere, a box, a room
// (seen from inside) and a thin plate, with Gaussian noise and uniform outliers, plus the true
// normals and a signed distance per scene.
#include <lumis/core/geometry/mesh.hpp>
#include <lumis/core/geometry/point_cloud.hpp>
#include "support/random_vec3.hpp"

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <vector>

namespace lumis::test {

struct SurfaceScene {
    PointCloud cloud;
    std::vector<glm::dvec3> true_normals; // zero for outliers
    std::function<double(const glm::dvec3&)> sdf; // exact signed distance, positive outside
};

struct SampleSpec {
    std::size_t points = 20000;
    double noise = 0.005;            // Gaussian σ along the normal, metres
    double outlier_fraction = 0.01;  // uniform in the scene's box grown by 20 %
    unsigned seed = 7;
    std::function<bool(const glm::dvec3&)> keep; // drop surface points where false (holes)
};

namespace detail {

inline void addOutliers(SurfaceScene& s, const SampleSpec& spec, glm::dvec3 lo, glm::dvec3 hi, std::mt19937& rng)
{
    const glm::dvec3 pad = 0.2 * (hi - lo);
    lo -= pad;
    hi += pad;
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const auto n = static_cast<std::size_t>(spec.outlier_fraction * static_cast<double>(spec.points));
    for (std::size_t i = 0; i < n; ++i) {
        s.cloud.points.push_back(lo + drawVec3([&] { return u(rng); }) * (hi - lo));
        s.true_normals.emplace_back(0.0);
    }
}

} // namespace detail

inline SurfaceScene sphereScene(double radius, const SampleSpec& spec = {}, glm::dvec3 centre = glm::dvec3(0.0))
{
    SurfaceScene s;
    std::mt19937 rng(spec.seed);
    std::normal_distribution<double> g(0.0, 1.0);
    while (s.cloud.points.size() < spec.points) {
        const glm::dvec3 n = glm::normalize(drawVec3([&] { return g(rng); }));
        const glm::dvec3 p = centre + n * (radius + spec.noise * g(rng));
        if (spec.keep && !spec.keep(p))
            continue;
        s.cloud.points.push_back(p);
        s.true_normals.push_back(n);
    }
    detail::addOutliers(s, spec, centre - radius, centre + radius, rng);
    s.cloud.sensor = centre + glm::dvec3(0.0, -3.0, 1.0);
    s.sdf = [=](const glm::dvec3& x) { return glm::length(x - centre) - radius; };
    return s;
}

// An axis-aligned box surface with half extents `half`; inward = true makes it a room seen from
// its centre (normals point into the room, the sensor is at the centre).
inline SurfaceScene boxScene(glm::dvec3 half, const SampleSpec& spec = {}, bool inward = false)
{
    SurfaceScene s;
    std::mt19937 rng(spec.seed);
    std::normal_distribution<double> g(0.0, 1.0);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const double area[3] = {half.y * half.z, half.x * half.z, half.x * half.y}; // faces ⟂ x, y, z
    std::discrete_distribution<int> face({area[0], area[0], area[1], area[1], area[2], area[2]});
    while (s.cloud.points.size() < spec.points) {
        const int f = face(rng), axis = f / 2;
        glm::dvec3 n(0.0);
        n[axis] = f % 2 == 0 ? 1.0 : -1.0;
        glm::dvec3 p = drawVec3([&] { return u(rng); }) * half;
        p[axis] = n[axis] * half[axis];
        if (spec.keep && !spec.keep(p))
            continue;
        s.cloud.points.push_back(p + n * (spec.noise * g(rng)));
        s.true_normals.push_back(inward ? -n : n);
    }
    detail::addOutliers(s, spec, -half, half, rng);
    s.cloud.sensor = inward ? glm::dvec3(0.0) : glm::dvec3(0.0, -3.0, 1.0);
    s.sdf = [=](const glm::dvec3& x) {
        const glm::dvec3 q = glm::abs(x) - half;
        const double outside = glm::length(glm::max(q, glm::dvec3(0.0)));
        const double d = outside + std::min(std::max({q.x, q.y, q.z}), 0.0);
        return inward ? -d : d;
    };
    return s;
}

// Signed distance of mesh samples (vertices and triangle centroids) to the analytic surface.
inline double surfaceRmse(const Mesh& mesh, const std::function<double(const glm::dvec3&)>& sdf, double* max_abs = nullptr)
{
    double sum = 0.0, worst = 0.0;
    std::size_t n = 0;
    auto add = [&](const glm::dvec3& p) {
        const double d = sdf(p);
        sum += d * d;
        worst = std::max(worst, std::abs(d));
        ++n;
    };
    for (const auto& v : mesh.vertices)
        add(v);
    for (const auto& t : mesh.triangles)
        add((mesh.vertices[static_cast<std::size_t>(t[0])] + mesh.vertices[static_cast<std::size_t>(t[1])] +
             mesh.vertices[static_cast<std::size_t>(t[2])]) / 3.0);
    if (max_abs)
        *max_abs = worst;
    return n ? std::sqrt(sum / static_cast<double>(n)) : 0.0;
}

} // namespace lumis::test
