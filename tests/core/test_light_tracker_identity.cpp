// LightTracker, identity and presence: ids of static, noisy, moving and crossing lights (across
// the seam and the poles), matching with frame gaps, confirmation, coasting, dropping, flicker,
// spurious and invalid input, the track limit, reset and the options. (Directions, photometry,
// jitter and lag: test_light_tracker_smoothing.cpp.)
#include <lumis/core/error.hpp>
#include <lumis/core/lights/light_tracker.hpp>
#include "support/light_sequences.hpp"
#include "support/synthetic_panorama.hpp"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <set>
#include <vector>

namespace {

using lumis::Light;
using lumis::LightTracker;
using lumis::LightTrackerOptions;
using lumis::LightTrackState;
using lumis::TrackedLight;
using lumis::test::alongCircle;
using lumis::test::angleBetweenDeg;
using lumis::test::directionFromDegrees;
using lumis::test::expectSameIds;
using lumis::test::findId;
using lumis::test::frameOf;
using lumis::test::jittered;
using lumis::test::lightAt;
using lumis::test::radiansOf;
using lumis::test::reportedIdNear;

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
            EXPECT_TRUE(tracker.reportedLights().empty()) << f;
            continue;
        }
        ASSERT_EQ(tracker.reportedLights().size(), truth.size()) << f;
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
            ASSERT_EQ(tracker.reportedLights().size(), 1u) << c << " " << f;
            if (id < 0) {
                id = tracker.reportedLights()[0].id;
                first_az = tracker.reportedLights()[0].azimuth_deg;
            }
            EXPECT_EQ(tracker.reportedLights()[0].id, id) << c << " " << f;
            EXPECT_LE(angleBetweenDeg(tracker.reportedLights()[0].direction, d), 2.0 + 1e-9) << c << " " << f;
            last_az = tracker.reportedLights()[0].azimuth_deg;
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
        const glm::dvec3 d = directionFromDegrees(1.5 * static_cast<double>(f), 0.0);
        tracker.update(frameOf({lightAt(d)}), f);
        ASSERT_EQ(tracker.tracks().size(), 1u) << f;
        EXPECT_EQ(tracker.tracks()[0].light.id, 1);
        if (u >= 5) { // the prediction covers the 3 frames: no lag
            EXPECT_LT(angleBetweenDeg(tracker.tracks()[0].light.direction, d), 0.05) << f;
        }
    }
    const TrackedLight& t = tracker.tracks()[0];
    EXPECT_NEAR(glm::length(t.motion_per_frame), radiansOf(1.5), radiansOf(0.01)); // per frame, not per update
    for (long long u = 30; u < 33; ++u) {
        tracker.update(frameOf({}), 3 * u);
        EXPECT_EQ(tracker.reportedLights().size(), u < 32 ? 1u : 0u) << "3 updates, not 3 frames";
    }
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
            EXPECT_EQ(tracker.reportedLights().size(), due ? 1u : 0u) << confirm << " " << f;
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
            ASSERT_EQ(tracker.reportedLights().size(), 1u) << f;
            EXPECT_LT(angleBetweenDeg(tracker.reportedLights()[0].direction, real), 1e-9) << f;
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
        EXPECT_NEAR(glm::length(last.motion_per_frame), radiansOf(0.3), radiansOf(0.01)) << "it was moving";
        int reported_after_off = 0;
        for (long long f = 20; f < 40; ++f) {
            tracker.update(frameOf({}), f);
            if (!tracker.reportedLights().empty()) {
                ++reported_after_off;
                const TrackedLight& t = tracker.tracks().at(0);
                EXPECT_EQ(t.light.id, last.light.id);
                EXPECT_EQ(t.state, LightTrackState::Coasting);
                EXPECT_EQ(t.frames_missed, f - 19);
                EXPECT_EQ(t.light.direction, last.light.direction) << "coasts with its last values, not extrapolated";
                EXPECT_EQ(t.light.azimuth_deg, last.light.azimuth_deg);
                EXPECT_EQ(t.light.irradiance, last.light.irradiance);
                EXPECT_EQ(t.motion_per_frame, last.motion_per_frame);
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
                ASSERT_EQ(tracker.reportedLights().size(), 1u) << gap << " " << f;
                EXPECT_EQ(tracker.reportedLights()[0].id, 1) << gap << " " << f;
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
        EXPECT_EQ(tracker.tracks()[0].light.id, 1) << f;
    }
}

TEST(LightTracker, TheGateGrowsWithTheAngularRadius)
{
    // The centroid of a large window jumps 8° (half of it occluded); a small light 8° away is another light.
    for (const double radius : {15.0, 1.0}) {
        LightTracker tracker;
        for (long long f = 0; f < 10; ++f)
            tracker.update(frameOf({lightAt(directionFromDegrees(f < 5 ? 0.0 : 8.0, 0.0), 1.0, radius)}), f);
        EXPECT_EQ(tracker.tracks().back().light.id, radius > 5.0 ? 1 : 2) << radius;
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
        const double z = 1.0 - (2.0 * i + 1.0) / 100.0, phi = i * std::numbers::pi * (3.0 - std::sqrt(5.0));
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
        ASSERT_EQ(tracker.reportedLights().size(), truth.size()) << f;
        expectSameIds(tracker, truth, ids);
    }
    EXPECT_EQ(std::set<int>(ids.begin(), ids.end()).size(), truth.size());
    EXPECT_GT(limited.reportedLights().back().irradiance, 36.0); // the strongest 64 were kept
}

TEST(LightTracker, ResetForgetsTracksButNeverReusesIds)
{
    LightTracker tracker;
    for (long long f = 0; f < 5; ++f)
        tracker.update(frameOf({lightAt(directionFromDegrees(0.0, 0.0))}), f);
    ASSERT_EQ(tracker.reportedLights().size(), 1u);
    ASSERT_EQ(tracker.reportedLights()[0].id, 1);
    tracker.reset();
    EXPECT_TRUE(tracker.tracks().empty());
    EXPECT_TRUE(tracker.reportedLights().empty());
    for (long long f = 0; f < 5; ++f) // the frame index may start again after reset()
        tracker.update(frameOf({lightAt(directionFromDegrees(0.0, 0.0))}), f);
    ASSERT_EQ(tracker.reportedLights().size(), 1u);
    EXPECT_EQ(tracker.reportedLights()[0].id, 2);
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
    rejects([](LightTrackerOptions& o) { o.velocity_smoothing = 1.5; });
    rejects([](LightTrackerOptions& o) { o.velocity_smoothing = std::numeric_limits<double>::quiet_NaN(); });
    rejects([](LightTrackerOptions& o) { o.max_lag_deg = std::numeric_limits<double>::quiet_NaN(); });
    rejects([](LightTrackerOptions& o) { o.max_photometry_lag = -1.0; });
    rejects([](LightTrackerOptions& o) { o.max_tracks = 0; });
    EXPECT_NO_THROW(LightTracker{LightTrackerOptions{}});
    LightTrackerOptions benedict_bordner;
    benedict_bordner.velocity_smoothing = 0.25 * 0.25 / (2.0 - 0.25);
    EXPECT_NO_THROW(LightTracker{benedict_bordner});
}

} // namespace
