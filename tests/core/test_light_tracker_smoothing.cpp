// LightTracker, smoothing: the predictive direction filter (no lag at a constant angular velocity,
// across the seam and over the zenith; starts, stops, turns and outliers; the bound), the jitter
// of static noisy lights and of real detections of rendered noisy panoramas, and the photometry.
// (Ids, matching, hysteresis and input: test_light_tracker_identity.cpp.)
#include <lumis/core/lights/detect_incident_lights.hpp>
#include <lumis/core/lights/light_tracker.hpp>
#include "support/light_sequences.hpp"
#include "support/synthetic_panorama.hpp"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace {

using lumis::Light;
using lumis::LightEstimate;
using lumis::LightTracker;
using lumis::LightTrackerOptions;
using lumis::TrackedLight;
using lumis::test::alongCircle;
using lumis::test::angleBetweenDeg;
using lumis::test::degreesPast;
using lumis::test::directionFromDegrees;
using lumis::test::expectSameIds;
using lumis::test::findId;
using lumis::test::frameOf;
using lumis::test::jittered;
using lumis::test::lightAt;
using lumis::test::radiansOf;
using lumis::test::relativeSpread;
using lumis::test::reportedIdNear;
using lumis::test::rms;
using lumis::test::rmsAngleAbout;

// The unit tangent of alongCircle(from, along, ·) at angle_deg.
glm::dvec3 tangentOnCircle(const glm::dvec3& from, const glm::dvec3& along, double angle_deg)
{
    return -std::sin(radiansOf(angle_deg)) * from + std::cos(radiansOf(angle_deg)) * along;
}

// --- direction filter ----------------------------------------------------------------------------

TEST(LightTracker, AConstantAngularVelocityIsFollowedWithoutLag)
{
    // From the first detection at 0.2, 1 and 4°/frame, on a tilted great circle, along the horizon
    // across the seam (azimuth ±180°) and along a meridian over the zenith, crossing at frame 30.
    // The pure lag filter this replaced trailed by min(ω (1 − α) / α, max_lag): 0.6°, 2° and 2°.
    const LightTrackerOptions options;
    const glm::dvec3 tilted = directionFromDegrees(120.0, 30.0);
    const glm::dvec3 tilted_along = glm::normalize(glm::cross(tilted, glm::normalize(glm::dvec3(0.3, -0.5, 0.8))));
    for (const double speed : {0.2, 1.0, 4.0}) { // degrees per frame
        const double before = 30.0 * speed;      // travelled when it crosses
        const std::vector<std::pair<std::string, std::pair<glm::dvec3, glm::dvec3>>> circles = {
            {"tilted", {tilted, tilted_along}},
            {"seam", {directionFromDegrees(180.0 - before, 0.0), directionFromDegrees(270.0 - before, 0.0)}},
            {"zenith", {directionFromDegrees(40.0, 90.0 - before), directionFromDegrees(40.0, 180.0 - before)}},
        };
        for (const auto& [name, circle] : circles) {
            LightTracker tracker(options);
            double startup = 0.0, steady = 0.0;
            for (long long f = 0; f < 60; ++f) {
                const glm::dvec3 d = alongCircle(circle.first, circle.second, speed * static_cast<double>(f));
                tracker.update(frameOf({lightAt(d)}), f);
                ASSERT_EQ(tracker.tracks().size(), 1u) << name << " " << speed << " " << f;
                ASSERT_EQ(tracker.tracks()[0].light.id, 1) << name << " " << speed << " " << f;
                const double error = angleBetweenDeg(tracker.tracks()[0].light.direction, d);
                EXPECT_LE(error, options.max_lag_deg + 1e-9) << name << " " << speed << " " << f; // the bound
                (f < 15 ? startup : steady) = std::max(f < 15 ? startup : steady, error);
            }
            std::printf("[ lag     ] %-6s %.1f deg/frame: max error frames 0-14 %.2e deg, 15-59 %.2e deg "
                        "(pure lag filter: %.2f deg)\n",
                        name.c_str(), speed, startup, steady,
                        std::min(speed * (1.0 - options.direction_smoothing) / options.direction_smoothing,
                                 options.max_lag_deg));
            EXPECT_LT(steady, 0.05) << name << " " << speed;
            const TrackedLight& t = tracker.tracks()[0];
            EXPECT_NEAR(glm::length(t.motion_per_frame), radiansOf(speed), radiansOf(1e-6)) << name << " " << speed;
            EXPECT_EQ(tracker.lastStats().manoeuvres, 0);
        }
    }
}

TEST(LightTracker, AMovingNoisyLampIsNeitherLateNorJittery)
{
    // The case found end to end: a lamp at 1.4°/frame detected within ~0.03° (σ 0.015° per axis)
    // was reported 2° (max_lag) behind.
    const glm::dvec3 from = directionFromDegrees(-60.0, 25.0);
    const glm::dvec3 along = glm::normalize(glm::cross(from, glm::dvec3(0.0, 0.0, 1.0)));
    std::mt19937 gen(21);
    LightTracker tracker;
    std::vector<double> raw, filtered, behind;
    int manoeuvres = 0;
    for (long long f = 0; f < 300; ++f) {
        const double travelled = 1.4 * static_cast<double>(f);
        const glm::dvec3 truth = alongCircle(from, along, travelled);
        const glm::dvec3 measured = jittered(truth, 0.015, gen);
        tracker.update(frameOf({lightAt(measured)}), f);
        manoeuvres += tracker.lastStats().manoeuvres;
        ASSERT_EQ(tracker.tracks().size(), 1u) << f;
        if (f < 20)
            continue;
        const glm::dvec3 d = tracker.tracks()[0].light.direction;
        raw.push_back(angleBetweenDeg(measured, truth));
        filtered.push_back(angleBetweenDeg(d, truth));
        behind.push_back(-degreesPast(d, truth, tangentOnCircle(from, along, travelled)));
    }
    double mean_behind = 0.0;
    for (const double b : behind)
        mean_behind += b / static_cast<double>(behind.size());
    std::printf("[ lag     ] noisy lamp at 1.4 deg/frame: mean lag %.4f deg (was 2.0), RMS error %.4f deg raw -> "
                "%.4f deg filtered (%.2fx)\n",
                mean_behind, rms(raw), rms(filtered), rms(raw) / rms(filtered));
    EXPECT_LT(std::abs(mean_behind), 0.005);
    EXPECT_GE(rms(raw) / rms(filtered), 2.0);
    EXPECT_EQ(manoeuvres, 0) << "noise is not a manoeuvre";
}

TEST(LightTracker, ALightThatStartsOrStopsIsFollowedWithBoundedOvershoot)
{
    // At rest for 20 frames, moving for 40, at rest again; clean, then with σ = 0.05° per axis.
    const LightTrackerOptions options;
    const double alpha = options.direction_smoothing;
    const glm::dvec3 from = directionFromDegrees(120.0, 30.0);
    const glm::dvec3 along = glm::normalize(glm::cross(from, glm::normalize(glm::dvec3(0.3, -0.5, 0.8))));
    for (const double sigma : {0.0, 0.05}) {
        for (const double speed : {0.2, 1.0, 4.0}) {
            const glm::dvec3 stop = alongCircle(from, along, 40.0 * speed);
            const glm::dvec3 stop_along = tangentOnCircle(from, along, 40.0 * speed);
            std::mt19937 gen(13);
            LightTracker tracker(options);
            double start_error = 0.0, moving_error = 0.0, overshoot = 0.0;
            std::vector<double> raw, settled;
            int manoeuvres = 0;
            for (long long f = 0; f < 130; ++f) {
                const double travelled = speed * static_cast<double>(std::clamp(f - 20LL, 0LL, 40LL));
                const glm::dvec3 truth = alongCircle(from, along, travelled);
                const glm::dvec3 measured = sigma > 0.0 ? jittered(truth, sigma, gen) : truth;
                tracker.update(frameOf({lightAt(measured)}), f);
                manoeuvres += tracker.lastStats().manoeuvres;
                ASSERT_EQ(tracker.tracks().size(), 1u) << sigma << " " << speed << " " << f;
                const glm::dvec3 d = tracker.tracks()[0].light.direction;
                EXPECT_LE(angleBetweenDeg(d, measured), options.max_lag_deg + 1e-9) << sigma << " " << speed << " " << f;
                const double error = angleBetweenDeg(d, truth);
                if (f >= 20 && f < 30)
                    start_error = std::max(start_error, error);
                if (f >= 30 && f <= 60)
                    moving_error = std::max(moving_error, error);
                if (f > 60)
                    overshoot = std::max(overshoot, degreesPast(d, stop, stop_along));
                if (f >= 100) {
                    settled.push_back(error);
                    raw.push_back(angleBetweenDeg(measured, truth));
                }
            }
            std::printf("[ stop    ] sigma %.2f, %.1f deg/frame: max error starting %.3f deg, moving %.4f deg; "
                        "overshoot past the stop %.4f deg; settled RMS %.4f deg (raw %.4f); %d restarts\n",
                        sigma, speed, start_error, moving_error, overshoot, rms(settled), rms(raw), manoeuvres);
            if (sigma == 0.0) {
                // One update corrected from where it was (1 − α of the first step behind), then restarted.
                EXPECT_NEAR(start_error, std::min((1.0 - alpha) * speed, options.max_lag_deg), 1e-9) << speed;
                EXPECT_LT(moving_error, 1e-9) << speed;
                EXPECT_LT(overshoot, 1e-9) << speed; // held where it stopped, then restarted
                EXPECT_LT(rms(settled), 1e-9) << speed;
                EXPECT_EQ(manoeuvres, 2) << "the start and the stop, " << speed;
            } else {
                // 1 and 4°/frame are manoeuvres well above the noise: the overshoot is the noise's.
                // 0.2°/frame (1.5× the noise's RMS angle) may pass as noise: the g-h response
                // overshoots by ~2.2 ω (critically damped), then settles.
                EXPECT_LT(moving_error, 0.2) << speed;
                EXPECT_LT(overshoot, speed >= 1.0 ? 0.2 : 2.5 * speed) << speed;
                EXPECT_LT(rms(settled), 0.75 * rms(raw)) << speed;
            }
        }
    }
}

TEST(LightTracker, AnOutlierIsSmoothedAndATurnRestartsTheMotion)
{
    const LightTrackerOptions options;
    // A static light detected once 1.5° off: the filter moves α of the way, then comes back.
    {
        LightTracker tracker(options);
        const glm::dvec3 d = directionFromDegrees(10.0, 10.0), outlier = directionFromDegrees(11.5, 10.0);
        for (long long f = 0; f < 40; ++f) {
            tracker.update(frameOf({lightAt(f == 30 ? outlier : d)}), f);
            const double off = angleBetweenDeg(tracker.tracks()[0].light.direction, d);
            if (f == 30) {
                EXPECT_NEAR(off, options.direction_smoothing * angleBetweenDeg(d, outlier), 1e-9) << "not followed";
            } else if (f >= 33 || f < 30) {
                EXPECT_LT(off, 1e-9) << f;
            }
        }
    }
    // Moving at 1°/frame, then turning by 90°: restarted within two updates, then no lag.
    {
        LightTracker tracker(options);
        const glm::dvec3 from = directionFromDegrees(0.0, 0.0), east = directionFromDegrees(90.0, 0.0);
        const glm::dvec3 turn = alongCircle(from, east, 30.0), north = glm::dvec3(0.0, 0.0, 1.0);
        int manoeuvres = 0;
        double turning = 0.0;
        for (long long f = 0; f < 60; ++f) {
            const double t = static_cast<double>(f);
            const glm::dvec3 d = f <= 30 ? alongCircle(from, east, t) : alongCircle(turn, north, t - 30.0);
            tracker.update(frameOf({lightAt(d)}), f);
            manoeuvres += tracker.lastStats().manoeuvres;
            ASSERT_EQ(tracker.tracks().size(), 1u);
            const double error = angleBetweenDeg(tracker.tracks()[0].light.direction, d);
            if (f > 30 && f <= 33)
                turning = std::max(turning, error);
            if (f > 33) {
                EXPECT_LT(error, 1e-9) << f;
            }
            if (f == 32) {
                EXPECT_EQ(manoeuvres, 1);
            }
        }
        std::printf("[ turn    ] 90 deg turn at 1 deg/frame: max error %.3f deg for 2 updates, then 0\n", turning);
        EXPECT_EQ(manoeuvres, 1);
    }
}

// --- jitter ------------------------------------------------------------------------------------

class LightTrackerJitter : public ::testing::TestWithParam<double> {};

TEST_P(LightTrackerJitter, StaticJitterIsCutAtLeastTwice)
{
    const double sigma = GetParam(); // per axis
    const std::vector<glm::dvec3> truth = {directionFromDegrees(30.0, 20.0), directionFromDegrees(180.0, 0.0),
                                           directionFromDegrees(0.0, 90.0), directionFromDegrees(-100.0, -45.0)};
    std::mt19937 gen(11);
    LightTracker tracker;
    std::vector<double> raw, filtered;
    std::vector<int> ids;
    int manoeuvres = 0;
    for (long long f = 0; f < 400; ++f) {
        std::vector<Light> lights;
        for (const glm::dvec3& d : truth)
            lights.push_back(lightAt(jittered(d, sigma, gen)));
        tracker.update(frameOf(lights), f);
        manoeuvres += tracker.lastStats().manoeuvres;
        if (f < 20)
            continue;
        expectSameIds(tracker, truth, ids);
        for (std::size_t k = 0; k < truth.size(); ++k) {
            raw.push_back(angleBetweenDeg(lights[k].direction, truth[k]));
            filtered.push_back(angleBetweenDeg(findId(tracker, ids[k])->light.direction, truth[k]));
        }
    }
    const double before = rms(raw), after = rms(filtered);
    std::printf("[ jitter  ] sigma %.2f deg/axis: RMS about truth %.4f deg raw -> %.4f deg filtered (%.2fx)\n", sigma,
                before, after, before / after);
    EXPECT_NEAR(before, sigma * std::sqrt(2.0), 0.1 * sigma * std::sqrt(2.0)); // the input is what it claims
    EXPECT_GE(before / after, 2.0); // 2.4× expected (the header's formula)
    EXPECT_EQ(tracker.tracks().size(), truth.size());
    EXPECT_EQ(manoeuvres, 0) << "noise is not a manoeuvre";
}

INSTANTIATE_TEST_SUITE_P(Sigmas, LightTrackerJitter, ::testing::Values(0.05, 0.5));

TEST(LightTracker, RealDetectionsOfNoisyPanoramasAreSteadier)
{
    // A dim light in heavy noise, rendered with a new noise seed every frame and detected.
    const std::vector<glm::dvec3> truth = {directionFromDegrees(30.0, 20.0), directionFromDegrees(-150.0, -10.0)};
    lumis::test::SyntheticScene scene;
    scene.width = 512;
    scene.background_kind = lumis::test::Background::Noisy;
    scene.noise_amplitude = 0.9;
    scene.lights = {{truth[0], 5.0, glm::dvec3(6.0)}, {truth[1], 4.0, glm::dvec3(8.0)}};
    LightTracker tracker;
    lumis::LightDetector detector;
    std::vector<std::vector<glm::dvec3>> raw(truth.size()), filtered(truth.size());
    std::vector<std::vector<double>> raw_e(truth.size()), filtered_e(truth.size());
    std::vector<int> ids;
    for (long long f = 0; f < 80; ++f) {
        scene.seed = static_cast<std::uint32_t>(1000 + f);
        const LightEstimate est = detector.detect(lumis::test::renderSyntheticPanorama(scene));
        ASSERT_EQ(est.lights.size(), truth.size()) << "frame " << f;
        tracker.update(est, f);
        if (f < 10)
            continue;
        expectSameIds(tracker, truth, ids);
        for (std::size_t k = 0; k < truth.size(); ++k) {
            const bool first_is_k = angleBetweenDeg(est.lights[0].direction, truth[k]) < 1.0;
            const Light& m = est.lights[first_is_k ? 0 : 1];
            raw[k].push_back(m.direction);
            raw_e[k].push_back(m.irradiance);
            filtered[k].push_back(findId(tracker, ids[k])->light.direction);
            filtered_e[k].push_back(findId(tracker, ids[k])->light.irradiance);
        }
    }
    for (std::size_t k = 0; k < truth.size(); ++k) {
        glm::dvec3 mean(0.0);
        for (const glm::dvec3& d : raw[k])
            mean += d;
        mean = glm::normalize(mean);
        const double truth_before = rmsAngleAbout(raw[k], truth[k]), truth_after = rmsAngleAbout(filtered[k], truth[k]);
        const double jitter_before = rmsAngleAbout(raw[k], mean), jitter_after = rmsAngleAbout(filtered[k], mean);
        const double e_before = relativeSpread(raw_e[k]), e_after = relativeSpread(filtered_e[k]);
        std::printf("[ jitter  ] detected light %zu: RMS about truth %.4f -> %.4f deg; about the detections' mean "
                    "%.4f -> %.4f deg (%.2fx; the detector's bias %.4f deg stays); irradiance %.3f%% -> %.3f%%\n",
                    k, truth_before, truth_after, jitter_before, jitter_after, jitter_before / jitter_after,
                    angleBetweenDeg(mean, truth[k]), 100.0 * e_before, 100.0 * e_after);
        EXPECT_GE(jitter_before / jitter_after, 2.0) << k;
        EXPECT_LT(truth_after, truth_before) << k;
        EXPECT_GE(e_before / e_after, 2.0) << k;
    }
}

// --- photometry --------------------------------------------------------------------------------

TEST(LightTracker, PhotometryIsSmoothedWithBoundedLagAndReportedStrongestFirst)
{
    LightTracker tracker;
    const glm::dvec3 a = directionFromDegrees(0.0, 0.0), b = directionFromDegrees(90.0, 0.0);
    for (long long f = 0; f < 40; ++f) {
        Light la = lightAt(a, f < 20 ? 1.0 : 3.0), lb = lightAt(b, 2.0);
        la.color = {1.0, 0.5, 0.25};
        lb.color = f % 2 ? glm::dvec3(1.0, 1.0, 0.5) : glm::dvec3(0.5, 1.0, 1.0);
        la.saturated = f >= 30;
        tracker.update(frameOf({la, lb}), f);
        const auto& r = tracker.reportedLights();
        if (f < 2)
            continue;
        ASSERT_EQ(r.size(), 2u);
        EXPECT_GE(r[0].irradiance, r[1].irradiance) << f;
        const TrackedLight* ta = findId(tracker, reportedIdNear(tracker, a));
        EXPECT_NEAR(ta->light.irradiance, la.irradiance, 0.2 * la.irradiance + 1e-12) << f;
        EXPECT_DOUBLE_EQ(std::max({r[1].color.r, r[1].color.g, r[1].color.b}), 1.0);
        if (f == 19) {
            EXPECT_EQ(r[0].id, reportedIdNear(tracker, b)) << "b (2) is stronger than a (1)";
        }
        if (f == 20) {
            EXPECT_DOUBLE_EQ(ta->light.irradiance, 2.4) << "the 20 % bound, not α, sets the step";
        }
        if (f == 39) {
            EXPECT_EQ(r[0].id, ta->light.id) << "a (3) is stronger now";
        }
        EXPECT_EQ(ta->light.saturated, f >= 32) << f; // a vote: 3 clipped measurements to flip
    }
    // The alternating colour of b is averaged, not followed.
    const TrackedLight* tb = findId(tracker, reportedIdNear(tracker, b));
    EXPECT_GT(tb->light.color.r, 0.6);
    EXPECT_GT(tb->light.color.b, 0.6);
}

} // namespace
