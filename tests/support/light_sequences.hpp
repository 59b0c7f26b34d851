#pragma once
// Detection sequences with known truth for the LightTracker tests (header-only): lights on the
// sphere, Gaussian jitter, great-circle motion, id look-ups and the statistics the tests report.
#include <lumis/core/lights/light_estimate.hpp>
#include <lumis/core/lights/light_tracker.hpp>
#include "support/synthetic_panorama.hpp"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <cmath>
#include <cstddef>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

namespace lumis::test {

inline double radiansOf(double deg) { return deg * std::numbers::pi / 180.0; }

inline LightEstimate frameOf(std::vector<Light> lights)
{
    LightEstimate e;
    e.lights = std::move(lights);
    return e;
}

inline Light lightAt(const glm::dvec3& direction, double irradiance = 1.0, double radius_deg = 1.0)
{
    Light l = makeLight(direction, irradiance);
    l.angular_radius_deg = radius_deg;
    return l;
}

// `d` moved by independent Gaussian tangent offsets of σ per axis (RMS angle σ√2).
inline glm::dvec3 jittered(const glm::dvec3& d, double sigma_deg, std::mt19937& gen)
{
    std::normal_distribution<double> n(0.0, radiansOf(sigma_deg));
    const glm::dvec3 e1 = glm::normalize(glm::cross(d, std::abs(d.z) < 0.9 ? glm::dvec3(0, 0, 1) : glm::dvec3(1, 0, 0)));
    const glm::dvec3 t = n(gen) * e1 + n(gen) * glm::cross(d, e1);
    const double a = glm::length(t);
    return a > 0.0 ? std::cos(a) * d + (std::sin(a) / a) * t : d;
}

// Direction at `angle_deg` along the great circle through `from` with unit tangent `along`.
inline glm::dvec3 alongCircle(const glm::dvec3& from, const glm::dvec3& along, double angle_deg)
{
    return std::cos(radiansOf(angle_deg)) * from + std::sin(radiansOf(angle_deg)) * along;
}

// How far `d` is past `stop` along the unit tangent `along` at `stop`, in degrees (negative: short
// of it): the overshoot of a filtered direction for a light that stopped while moving along `along`.
inline double degreesPast(const glm::dvec3& d, const glm::dvec3& stop, const glm::dvec3& along)
{
    return std::atan2(glm::dot(d, along), glm::dot(d, stop)) * 180.0 / std::numbers::pi;
}

inline const TrackedLight* findId(const LightTracker& tracker, int id)
{
    for (const TrackedLight& t : tracker.tracks())
        if (t.light.id == id)
            return &t;
    return nullptr;
}

// The id of the reported light nearest `direction`, or −1.
inline int reportedIdNear(const LightTracker& tracker, const glm::dvec3& direction)
{
    const auto& r = tracker.reportedLights();
    int best = -1;
    double best_angle = 180.0;
    for (std::size_t i = 0; i < r.size(); ++i) {
        const double a = angleBetweenDeg(r[i].direction, direction);
        if (a < best_angle) {
            best_angle = a;
            best = r[i].id;
        }
    }
    return best;
}

// Checks that the light reported nearest each truth[k] has the id first seen there (kept in `ids`).
inline void expectSameIds(const LightTracker& tracker, const std::vector<glm::dvec3>& truth, std::vector<int>& ids)
{
    ids.resize(truth.size(), -1);
    for (std::size_t k = 0; k < truth.size(); ++k) {
        const int id = reportedIdNear(tracker, truth[k]);
        ids[k] = ids[k] < 0 ? id : ids[k];
        EXPECT_EQ(id, ids[k]) << "light " << k;
    }
}

inline double rms(const std::vector<double>& v)
{
    double s = 0.0;
    for (double a : v)
        s += a * a;
    return std::sqrt(s / static_cast<double>(v.size()));
}

inline double rmsAngleAbout(const std::vector<glm::dvec3>& ds, const glm::dvec3& about)
{
    std::vector<double> a;
    for (const glm::dvec3& d : ds)
        a.push_back(angleBetweenDeg(d, about));
    return rms(a);
}

inline double relativeSpread(std::vector<double> v)
{
    double mean = 0.0;
    for (double x : v)
        mean += x / static_cast<double>(v.size());
    for (double& x : v)
        x -= mean;
    return rms(v) / mean;
}

} // namespace lumis::test
