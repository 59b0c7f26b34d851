// LightTracker on detection sequences whose truth is known (static, noisy, moving, crossing,
// switched off, flickering, spurious, invalid), and on real detections of rendered noisy panoramas.
#include "core/error.hpp"
#include "core/lights/detect_incident_lights.hpp"
#include "core/pipeline/light_tracker.hpp"
#include "support/synthetic_panorama.hpp"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <set>
#include <vector>

namespace {

using lumis::Light;
using lumis::LightEstimate;
using lumis::LightTracker;
using lumis::LightTrackerOptions;
using lumis::LightTrackState;
using lumis::TrackedLight;
using lumis::test::angleBetweenDeg;
using lumis::test::directionFromDegrees;
using lumis::test::makeLight;

constexpr double kPi = std::numbers::pi;
double radians(double deg) { return deg * kPi / 180.0; }

LightEstimate frameOf(std::vector<Light> lights)
{
    LightEstimate e;
    e.lights = std::move(lights);
    return e;
}

Light lightAt(const glm::dvec3& direction, double irradiance = 1.0, double radius_deg = 1.0)
{
    Light l = makeLight(direction, irradiance);
    l.angular_radius_deg = radius_deg;
    return l;
}

// `d` moved by independent Gaussian tangent offsets of σ per axis (RMS angle σ√2).
glm::dvec3 jittered(const glm::dvec3& d, double sigma_deg, std::mt19937& gen)
{
    std::normal_distribution<double> n(0.0, radians(sigma_deg));
    const glm::dvec3 e1 = glm::normalize(glm::cross(d, std::abs(d.z) < 0.9 ? glm::dvec3(0, 0, 1) : glm::dvec3(1, 0, 0)));
    const glm::dvec3 t = n(gen) * e1 + n(gen) * glm::cross(d, e1);
    const double a = glm::length(t);
    return a > 0.0 ? std::cos(a) * d + (std::sin(a) / a) * t : d;
}

// Direction at `angle_deg` along the great circle through `from` with unit tangent `along`.
glm::dvec3 alongCircle(const glm::dvec3& from, const glm::dvec3& along, double angle_deg)
{
    return std::cos(radians(angle_deg)) * from + std::sin(radians(angle_deg)) * along;
}

const TrackedLight* findId(const LightTracker& tracker, int id)
{
    for (const TrackedLight& t : tracker.tracks())
        if (t.id == id)
            return &t;
    return nullptr;
}

// The id of the reported light nearest `direction`, or −1.
int reportedIdNear(const LightTracker& tracker, const glm::dvec3& direction)
{
    const auto& r = tracker.reportedLights();
    int best = -1;
    double best_angle = 180.0;
    for (std::size_t i = 0; i < r.lights.size(); ++i) {
        const double a = angleBetweenDeg(r.lights[i].direction, direction);
        if (a < best_angle) {
            best_angle = a;
            best = r.ids[i];
        }
    }
    return best;
}

// Checks that the light reported nearest each truth[k] has the id first seen there (kept in `ids`).
void expectSameIds(const LightTracker& tracker, const std::vector<glm::dvec3>& truth, std::vector<int>& ids)
{
    ids.resize(truth.size(), -1);
    for (std::size_t k = 0; k < truth.size(); ++k) {
        const int id = reportedIdNear(tracker, truth[k]);
        ids[k] = ids[k] < 0 ? id : ids[k];
        EXPECT_EQ(id, ids[k]) << "light " << k;
    }
}

double rms(const std::vector<double>& v)
{
    double s = 0.0;
    for (double a : v)
        s += a * a;
    return std::sqrt(s / static_cast<double>(v.size()));
}

double rmsAngleAbout(const std::vector<glm::dvec3>& ds, const glm::dvec3& about)
{
    std::vector<double> a;
    for (const glm::dvec3& d : ds)
        a.push_back(angleBetweenDeg(d, about));
    return rms(a);
}

double relativeSpread(std::vector<double> v)
{
    double mean = 0.0;
    for (double x : v)
        mean += x / static_cast<double>(v.size());
    for (double& x : v)
        x -= mean;
    return rms(v) / mean;
}

// --- identity --------------------------------------------------------------------------------

TEST(LightTracker, StaticLightsKeepTheirIdsWhateverTheInputOrder)
{
    const std::vector<glm::dvec3> truth = {directionFromDegrees(180.0, 0.0), directionFromDegrees(0.0, 90.0),
                                           directionFromDegrees(40.0, -30.0)};
    LightTracker tracker;
    std::vector<int> ids;
    for (long long f = 0; f < 60; ++f) {
        std::vector<Light> lights;
        for (std::size_t k = 0; k < truth.size(); ++k)
            lights.push_back(lightAt(truth[(k + static_cast<std::size_t>(f)) % truth.size()], 1.0 + 0.1 * static_cast<double>(k)));
        tracker.update(frameOf(lights), f);
        if (f < 2) {
            EXPECT_TRUE(tracker.reportedLights().lights.empty()) << f;
            continue;
        }
        ASSERT_EQ(tracker.reportedLights().lights.size(), truth.size()) << f;
        expectSameIds(tracker, truth, ids);
        for (std::size_t k = 0; k < truth.size(); ++k)
            EXPECT_LT(angleBetweenDeg(findId(tracker, ids[k])->light.direction, truth[k]), 1e-9);
        EXPECT_EQ(tracker.lastStats().created, 0);
    }
    EXPECT_EQ(std::set<int>(ids.begin(), ids.end()).size(), truth.size());
}

TEST(LightTracker, LightsCrossingKeepTheirIds)
{
    // Head on, 1° apart, 1.5°/frame each: without the motion prediction the nearest last position
    // is the other light's for a few frames around the crossing. And crossing at right angles.
    for (int layout = 0; layout < 2; ++layout) {
        const auto a = [&](double f) {
            return layout == 0 ? directionFromDegrees(-30.0 + 1.5 * f, 0.0) : directionFromDegrees(-30.0 + 1.5 * f, 10.0);
        };
        const auto b = [&](double f) {
            return layout == 0 ? directionFromDegrees(30.0 - 1.5 * f, 1.0) : directionFromDegrees(1.0, -20.0 + 1.5 * f);
        };
        LightTracker tracker;
        int id_a = -1, id_b = -1;
        for (long long f = 0; f <= 40; ++f) {
            const double t = static_cast<double>(f);
            tracker.update(frameOf({lightAt(b(t), 1.0), lightAt(a(t), 1.0)}), f);
            if (f == 2) {
                id_a = reportedIdNear(tracker, a(t));
                id_b = reportedIdNear(tracker, b(t));
            }
            if (f < 2)
                continue;
            ASSERT_NE(findId(tracker, id_a), nullptr) << layout << " " << f;
            ASSERT_NE(findId(tracker, id_b), nullptr) << layout << " " << f;
            EXPECT_LT(angleBetweenDeg(findId(tracker, id_a)->light.direction, a(t)), 2.0 + 1e-9) << layout << " " << f;
            EXPECT_LT(angleBetweenDeg(findId(tracker, id_b)->light.direction, b(t)), 2.0 + 1e-9) << layout << " " << f;
            EXPECT_EQ(tracker.tracks().size(), 2u) << layout << " " << f;
        }
        EXPECT_NE(id_a, id_b);
    }
}

TEST(LightTracker, CloseNoisyLightsKeepTheirIdsInShuffledInput)
{
    const glm::dvec3 a = directionFromDegrees(10.0, 5.0), b = directionFromDegrees(12.0, 5.0); // 2° apart
    std::mt19937 gen(7);
    LightTracker tracker;
    std::vector<int> ids;
    for (long long f = 0; f < 300; ++f) {
        std::vector<Light> lights = {lightAt(jittered(a, 0.25, gen)), lightAt(jittered(b, 0.25, gen))};
        if (gen() & 1u)
            std::swap(lights[0], lights[1]);
        tracker.update(frameOf(lights), f);
        if (f < 2)
            continue;
        ASSERT_EQ(tracker.tracks().size(), 2u) << f;
        expectSameIds(tracker, {a, b}, ids);
        EXPECT_LT(angleBetweenDeg(findId(tracker, ids[0])->light.direction, a), 0.8) << f;
        EXPECT_LT(angleBetweenDeg(findId(tracker, ids[1])->light.direction, b), 0.8) << f;
    }
    EXPECT_NE(ids[0], ids[1]);
}

TEST(LightTracker, SeamAndPoleCrossingsKeepTheId)
{
    // Across the seam (azimuth 160° → −160°), over the zenith and under the nadir, 1°/frame.
    const std::vector<std::pair<glm::dvec3, glm::dvec3>> circles = {
        {directionFromDegrees(160.0, 0.0), directionFromDegrees(250.0, 0.0)}, // along the horizon
        {directionFromDegrees(0.0, 60.0), directionFromDegrees(0.0, 150.0)},  // north over +Z
        {directionFromDegrees(90.0, -60.0), directionFromDegrees(90.0, -150.0)}, // south under −Z
    };
    for (std::size_t c = 0; c < circles.size(); ++c) {
        LightTracker tracker;
        int id = -1;
        double first_az = 0.0, last_az = 0.0;
        for (long long f = 0; f <= 60; ++f) {
            const glm::dvec3 d = alongCircle(circles[c].first, circles[c].second, static_cast<double>(f));
            tracker.update(frameOf({lightAt(d)}), f);
            if (f < 2)
                continue;
            ASSERT_EQ(tracker.reportedLights().ids.size(), 1u) << c << " " << f;
            if (id < 0) {
                id = tracker.reportedLights().ids[0];
                first_az = tracker.reportedLights().lights[0].azimuth_deg;
            }
            EXPECT_EQ(tracker.reportedLights().ids[0], id) << c << " " << f;
            EXPECT_LE(angleBetweenDeg(tracker.reportedLights().lights[0].direction, d), 2.0 + 1e-9) << c << " " << f;
            last_az = tracker.reportedLights().lights[0].azimuth_deg;
        }
        EXPECT_GT(std::abs(last_az - first_az), 90.0) << c << ": the azimuth wrapped or flipped"; // (seam, pole)
    }
}

TEST(LightTracker, ATentativeTrackCannotTakeAReportedLightsDetection)
{
    // A blob appears 1° from a reported light; next frame only the light is detected, 0.6° from
    // its track and 0.4° from the blob's: the reported light is matched first and keeps it.
    LightTracker tracker;
    const glm::dvec3 real = directionFromDegrees(0.0, 0.0);
    for (long long f = 0; f < 5; ++f)
        tracker.update(frameOf({lightAt(real)}), f);
    tracker.update(frameOf({lightAt(real), lightAt(directionFromDegrees(1.0, 0.0))}), 5);
    tracker.update(frameOf({lightAt(directionFromDegrees(0.6, 0.0))}), 6);
    const TrackedLight* t = findId(tracker, 1);
    ASSERT_NE(t, nullptr);
    EXPECT_EQ(t->state, LightTrackState::Confirmed);
    EXPECT_EQ(t->frames_missed, 0);
    EXPECT_EQ(findId(tracker, 2)->frames_missed, 1);
}

TEST(LightTracker, FrameIndexGapsScaleTheMotionNotTheHysteresis)
{
    // Detection runs every 3rd frame; the light moves 1.5°/frame (4.5° per update, near the gate).
    LightTrackerOptions options;
    options.drop_frames = 3;
    LightTracker tracker(options);
    for (long long u = 0; u < 30; ++u) {
        const long long f = 3 * u;
        tracker.update(frameOf({lightAt(directionFromDegrees(1.5 * static_cast<double>(f), 0.0))}), f);
        ASSERT_EQ(tracker.tracks().size(), 1u) << f;
        EXPECT_EQ(tracker.tracks()[0].id, 1);
    }
    const TrackedLight& t = tracker.tracks()[0];
    EXPECT_NEAR(glm::length(t.motion_per_frame), radians(1.5), radians(0.01)); // per frame, not per update
    for (long long u = 30; u < 33; ++u) {
        tracker.update(frameOf({}), 3 * u);
        EXPECT_EQ(tracker.reportedLights().ids.size(), u < 32 ? 1u : 0u) << "3 updates, not 3 frames";
    }
}

// --- smoothing --------------------------------------------------------------------------------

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
    for (long long f = 0; f < 400; ++f) {
        std::vector<Light> lights;
        for (const glm::dvec3& d : truth)
            lights.push_back(lightAt(jittered(d, sigma, gen)));
        tracker.update(frameOf(lights), f);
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
    EXPECT_GE(before / after, 2.0);
    EXPECT_EQ(tracker.tracks().size(), truth.size());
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

TEST(LightTracker, LagIsBoundedAtConstantSpeedAndVanishesAfterStopping)
{
    const LightTrackerOptions options;
    const double alpha = options.direction_smoothing;
    const glm::dvec3 from = directionFromDegrees(120.0, 30.0);
    const glm::dvec3 along = glm::normalize(glm::cross(from, glm::normalize(glm::dvec3(0.3, -0.5, 0.8))));
    for (const double speed : {0.2, 1.0, 4.0}) { // degrees per frame
        LightTracker tracker(options);
        int id = -1;
        double lag = 0.0;
        for (long long f = 0; f < 120; ++f) {
            const double travelled = speed * static_cast<double>(std::min(f, 60LL)); // stops at frame 60
            const glm::dvec3 d = alongCircle(from, along, travelled);
            tracker.update(frameOf({lightAt(d)}), f);
            ASSERT_EQ(tracker.tracks().size(), 1u) << speed << " " << f;
            if (id < 0)
                id = tracker.tracks()[0].id;
            ASSERT_EQ(tracker.tracks()[0].id, id) << speed << " " << f;
            const double now = angleBetweenDeg(tracker.tracks()[0].light.direction, d);
            EXPECT_LE(now, options.max_lag_deg + 1e-9) << speed << " " << f;
            if (f == 60) {
                EXPECT_NEAR(lag, std::min(speed * (1.0 - alpha) / alpha, options.max_lag_deg), 1e-6) << speed;
            }
            if (f > 60) {
                EXPECT_LE(now, lag + 1e-12) << "lag grows after stopping, " << speed << " " << f;
            }
            lag = now;
        }
        EXPECT_LT(lag, 1e-4) << speed; // converged on the stopped light
    }
}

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
        ASSERT_EQ(r.lights.size(), 2u);
        EXPECT_GE(r.lights[0].irradiance, r.lights[1].irradiance) << f;
        const TrackedLight* ta = findId(tracker, reportedIdNear(tracker, a));
        EXPECT_NEAR(ta->light.irradiance, la.irradiance, 0.2 * la.irradiance + 1e-12) << f;
        EXPECT_DOUBLE_EQ(std::max({r.lights[1].color.r, r.lights[1].color.g, r.lights[1].color.b}), 1.0);
        if (f == 19) {
            EXPECT_EQ(r.ids[0], reportedIdNear(tracker, b)) << "b (2) is stronger than a (1)";
        }
        if (f == 20) {
            EXPECT_DOUBLE_EQ(ta->light.irradiance, 2.4) << "the 20 % bound, not α, sets the step";
        }
        if (f == 39) {
            EXPECT_EQ(r.ids[0], ta->id) << "a (3) is stronger now";
        }
        EXPECT_EQ(ta->light.saturated, f >= 32) << f; // a vote: 3 clipped measurements to flip
    }
    // The alternating colour of b is averaged, not followed.
    const TrackedLight* tb = findId(tracker, reportedIdNear(tracker, b));
    EXPECT_GT(tb->light.color.r, 0.6);
    EXPECT_GT(tb->light.color.b, 0.6);
}

// --- hysteresis -------------------------------------------------------------------------------

TEST(LightTracker, ANewLightIsReportedAfterConfirmFrames)
{
    for (const int confirm : {1, 2, 3, 5}) {
        LightTrackerOptions options;
        options.confirm_frames = confirm;
        options.confirm_window = confirm + 2;
        LightTracker tracker(options);
        for (long long f = 0; f < 10; ++f)
            tracker.update(frameOf({}), f);
        for (long long f = 10; f < 20; ++f) {
            tracker.update(frameOf({lightAt(directionFromDegrees(50.0, 10.0))}), f);
            const bool due = f >= 10 + confirm - 1;
            EXPECT_EQ(tracker.reportedLights().lights.size(), due ? 1u : 0u) << confirm << " " << f;
            EXPECT_EQ(tracker.lastStats().confirmed, f == 10 + confirm - 1 ? 1 : 0) << confirm << " " << f;
            EXPECT_EQ(tracker.tracks()[0].state, due ? LightTrackState::Confirmed : LightTrackState::Tentative);
        }
    }
}

TEST(LightTracker, SpuriousDetectionsAreNeverReported)
{
    const glm::dvec3 real = directionFromDegrees(0.0, 30.0);
    std::mt19937 gen(3);
    std::uniform_real_distribution<double> az(-180.0, 180.0), el(-80.0, 0.0); // far from `real`
    LightTracker tracker;
    int discarded = 0;
    for (long long f = 0; f < 200; ++f) {
        std::vector<Light> lights = {lightAt(real, 1.0), lightAt(directionFromDegrees(az(gen), el(gen)), 5.0)};
        if (f == 100 || f == 102) // one blob seen twice within the window: still not enough (3)
            lights.push_back(lightAt(directionFromDegrees(90.0, 45.0), 5.0));
        tracker.update(frameOf(lights), f);
        discarded += tracker.lastStats().discarded;
        if (f >= 2) {
            ASSERT_EQ(tracker.reportedLights().ids.size(), 1u) << f;
            EXPECT_LT(angleBetweenDeg(tracker.reportedLights().lights[0].direction, real), 1e-9) << f;
        }
        EXPECT_LE(tracker.tracks().size(), 6u); // spurious tracks are given up within the window
    }
    EXPECT_GE(discarded, 190);
}

TEST(LightTracker, ASwitchedOffLightIsReportedForDropFramesMinusOneThenGone)
{
    for (const int drop : {1, 2, 5, 10}) {
        LightTrackerOptions options;
        options.drop_frames = drop;
        LightTracker tracker(options);
        for (long long f = 0; f < 20; ++f)
            tracker.update(frameOf({lightAt(directionFromDegrees(0.3 * static_cast<double>(f), 0.0), 1.0 + 0.01 * static_cast<double>(f))}), f);
        const TrackedLight last = tracker.tracks().at(0);
        int reported_after_off = 0;
        for (long long f = 20; f < 40; ++f) {
            tracker.update(frameOf({}), f);
            if (!tracker.reportedLights().ids.empty()) {
                ++reported_after_off;
                const TrackedLight& t = tracker.tracks().at(0);
                EXPECT_EQ(t.id, last.id);
                EXPECT_EQ(t.state, LightTrackState::Coasting);
                EXPECT_EQ(t.frames_missed, f - 19);
                EXPECT_EQ(t.light.direction, last.light.direction) << "coasts with its last values";
                EXPECT_EQ(t.light.irradiance, last.light.irradiance);
            }
            EXPECT_EQ(tracker.lastStats().dropped, f == 20 + drop - 1 ? 1 : 0) << drop << " " << f;
        }
        EXPECT_EQ(reported_after_off, drop - 1) << drop;
        EXPECT_TRUE(tracker.tracks().empty());
    }
}

TEST(LightTracker, AFlickerKeepsTheIdAndCreatesNoLight)
{
    const LightTrackerOptions options;
    for (int gap = 1; gap < options.drop_frames; ++gap) {
        LightTracker tracker(options);
        int created = 0;
        for (long long f = 0; f < 40 + gap; ++f) {
            // Moving 0.5°/frame: after 9 missed frames it is 4.5° + lag from where it was last seen.
            const glm::dvec3 d = directionFromDegrees(0.5 * static_cast<double>(f), 10.0);
            const bool off = f >= 20 && f < 20 + gap;
            tracker.update(frameOf(off ? std::vector<Light>{} : std::vector<Light>{lightAt(d)}), f);
            created += tracker.lastStats().created;
            if (f >= 2) {
                ASSERT_EQ(tracker.reportedLights().ids.size(), 1u) << gap << " " << f;
                EXPECT_EQ(tracker.reportedLights().ids[0], 1) << gap << " " << f;
                EXPECT_EQ(tracker.tracks()[0].state, off ? LightTrackState::Coasting : LightTrackState::Confirmed);
            }
        }
        EXPECT_EQ(created, 1) << gap;
        EXPECT_LE(angleBetweenDeg(tracker.tracks()[0].light.direction, directionFromDegrees(0.5 * (39.0 + gap), 10.0)),
                  2.0 + 1e-9);
    }
}

TEST(LightTracker, ALightThatStopsWhileHiddenIsFoundWhereItWas)
{
    // 4°/frame, then hidden for 9 frames and back where it was last seen: the prediction moves
    // at most half the gate (2.5°), not 36°.
    LightTracker tracker;
    for (long long f = 0; f < 40; ++f) {
        const bool hidden = f >= 20 && f < 29;
        const glm::dvec3 d = directionFromDegrees(4.0 * static_cast<double>(std::min(f, 19LL)), 0.0);
        tracker.update(frameOf(hidden ? std::vector<Light>{} : std::vector<Light>{lightAt(d)}), f);
        ASSERT_EQ(tracker.tracks().size(), 1u) << f;
        EXPECT_EQ(tracker.tracks()[0].id, 1) << f;
    }
}

TEST(LightTracker, TheGateGrowsWithTheAngularRadius)
{
    // The centroid of a large window jumps 8° (half of it occluded); a small light 8° away is another light.
    for (const double radius : {15.0, 1.0}) {
        LightTracker tracker;
        for (long long f = 0; f < 10; ++f)
            tracker.update(frameOf({lightAt(directionFromDegrees(f < 5 ? 0.0 : 8.0, 0.0), 1.0, radius)}), f);
        EXPECT_EQ(tracker.tracks().back().id, radius > 5.0 ? 1 : 2) << radius;
    }
}

// --- input --------------------------------------------------------------------------------------

TEST(LightTracker, InvalidDetectionsAreSkippedAndCounted)
{
    const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
    Light bad_irradiance = lightAt(directionFromDegrees(90.0, 0.0));
    bad_irradiance.irradiance = nan;
    const std::vector<Light> invalid = {lightAt({nan, 0.0, 1.0}), lightAt({0.0, inf, 0.0}), lightAt({0.0, 0.0, 0.0}),
                                        bad_irradiance};
    LightTracker tracker;
    for (long long f = 0; f < 10; ++f) {
        std::vector<Light> lights = invalid;
        if (f < 5)
            lights.push_back(lightAt(glm::dvec3(0.0, 1e300, 1e300))); // huge but valid: az 0, el 45
        tracker.update(frameOf(lights), f);
        EXPECT_EQ(tracker.lastStats().invalid_detections, 4);
        EXPECT_EQ(tracker.lastStats().total_invalid, 4 * (f + 1));
        ASSERT_EQ(tracker.tracks().size(), 1u) << f;
        const Light& l = tracker.tracks()[0].light;
        EXPECT_NEAR(l.elevation_deg, 45.0, 1e-9);
        EXPECT_TRUE(std::isfinite(l.irradiance) && std::isfinite(l.azimuth_deg));
        if (f >= 2) {
            EXPECT_EQ(tracker.tracks()[0].state, f < 5 ? LightTrackState::Confirmed : LightTrackState::Coasting);
        }
    }
}

TEST(LightTracker, EmptyInputManyLightsAndTheTrackLimit)
{
    LightTracker empty;
    for (long long f = 0; f < 5; ++f)
        EXPECT_TRUE(empty.update(frameOf({}), f).empty());

    // 100 lights ~20° apart (Fibonacci sphere), jittered, shuffled every frame.
    std::vector<glm::dvec3> truth;
    for (int i = 0; i < 100; ++i) {
        const double z = 1.0 - (2.0 * i + 1.0) / 100.0, phi = i * kPi * (3.0 - std::sqrt(5.0));
        truth.push_back({std::sqrt(1.0 - z * z) * std::cos(phi), std::sqrt(1.0 - z * z) * std::sin(phi), z});
    }
    LightTrackerOptions options;
    options.max_tracks = 128;
    LightTracker tracker(options), limited; // limited: the default 64 tracks
    std::mt19937 gen(5);
    std::vector<int> ids;
    for (long long f = 0; f < 30; ++f) {
        std::vector<Light> lights;
        for (std::size_t k = 0; k < truth.size(); ++k)
            lights.push_back(lightAt(jittered(truth[k], 0.3, gen), 1.0 + static_cast<double>(k)));
        std::shuffle(lights.begin(), lights.end(), gen);
        tracker.update(frameOf(lights), f);
        limited.update(frameOf(lights), f);
        EXPECT_EQ(limited.tracks().size(), 64u);
        EXPECT_EQ(limited.lastStats().unassigned, 36);
        if (f < 2)
            continue;
        ASSERT_EQ(tracker.reportedLights().ids.size(), truth.size()) << f;
        expectSameIds(tracker, truth, ids);
    }
    EXPECT_EQ(std::set<int>(ids.begin(), ids.end()).size(), truth.size());
    EXPECT_GT(limited.reportedLights().lights.back().irradiance, 36.0); // the strongest 64 were kept
}

TEST(LightTracker, ResetForgetsTracksButNeverReusesIds)
{
    LightTracker tracker;
    for (long long f = 0; f < 5; ++f)
        tracker.update(frameOf({lightAt(directionFromDegrees(0.0, 0.0))}), f);
    ASSERT_EQ(tracker.reportedLights().ids, std::vector<int>{1});
    tracker.reset();
    EXPECT_TRUE(tracker.tracks().empty());
    EXPECT_TRUE(tracker.reportedLights().ids.empty());
    for (long long f = 0; f < 5; ++f) // the frame index may start again after reset()
        tracker.update(frameOf({lightAt(directionFromDegrees(0.0, 0.0))}), f);
    EXPECT_EQ(tracker.reportedLights().ids, std::vector<int>{2});
    EXPECT_THROW(tracker.update(frameOf({}), 4), lumis::Error);
}

TEST(LightTracker, RejectsInvalidOptions)
{
    const auto rejects = [](auto change) {
        LightTrackerOptions o;
        change(o);
        EXPECT_THROW(LightTracker{o}, lumis::Error);
    };
    rejects([](LightTrackerOptions& o) { o.match_angle_deg = 0.0; });
    rejects([](LightTrackerOptions& o) { o.confirm_frames = 0; });
    rejects([](LightTrackerOptions& o) { o.confirm_window = 2; });
    rejects([](LightTrackerOptions& o) { o.drop_frames = 0; });
    rejects([](LightTrackerOptions& o) { o.direction_smoothing = 0.0; });
    rejects([](LightTrackerOptions& o) { o.max_lag_deg = std::numeric_limits<double>::quiet_NaN(); });
    rejects([](LightTrackerOptions& o) { o.max_photometry_lag = -1.0; });
    rejects([](LightTrackerOptions& o) { o.max_tracks = 0; });
    EXPECT_NO_THROW(LightTracker{LightTrackerOptions{}});
}

} // namespace
