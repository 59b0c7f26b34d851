// The pose filter: jitter on a static pose, bounded lag on a moving one, restarts on jumps and on
// time going backwards, determinism and independence of the frame rate, bad input.
#include <lumis/core/error.hpp>
#include <lumis/core/tracking/pose_filter.hpp>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>
#include <limits>
#include <random>
#include <vector>

namespace {

constexpr double kPi = 3.14159265358979323846;
double rad(double deg) { return deg * kPi / 180.0; }

glm::dquat smallRotation(const glm::dvec3& axis_angle_rad)
{
    const double a = glm::length(axis_angle_rad);
    return a < 1e-15 ? glm::dquat(1, 0, 0, 0) : glm::angleAxis(a, axis_angle_rad / a);
}

const lumis::RigidPose kStatic{glm::normalize(glm::dquat(0.9, 0.3, -0.2, 0.25)), glm::dvec3(0.05, -0.1, 0.9)};

TEST(PoseFilter, ReducesTheJitterOfANoisyStaticPose)
{
    lumis::PoseFilter filter; // the defaults the tracker uses
    std::mt19937 rng(42);
    std::normal_distribution<double> t_noise(0.0, 0.001), r_noise(0.0, rad(0.3)); // 1 mm, 0.3° per axis
    double raw_t = 0, raw_r = 0, out_t = 0, out_r = 0;
    int n = 0;
    for (int i = 0; i < 900; ++i) {
        lumis::RigidPose m = kStatic;
        m.translation += glm::dvec3(t_noise(rng), t_noise(rng), t_noise(rng));
        m.rotation = smallRotation({r_noise(rng), r_noise(rng), r_noise(rng)}) * m.rotation;
        const lumis::RigidPose f = filter.update(m, i / 30.0);
        if (i < 30)
            continue; // settled after a second
        const double mt = glm::distance(m.translation, kStatic.translation), ft = glm::distance(f.translation, kStatic.translation);
        const double mr = lumis::rotationAngleDeg(m.rotation, kStatic.rotation), fr = lumis::rotationAngleDeg(f.rotation, kStatic.rotation);
        raw_t += mt * mt, out_t += ft * ft, raw_r += mr * mr, out_r += fr * fr;
        ++n;
    }
    raw_t = std::sqrt(raw_t / n), out_t = std::sqrt(out_t / n), raw_r = std::sqrt(raw_r / n), out_r = std::sqrt(out_r / n);
    std::cout << "[ jitter   ] 30 fps, defaults: translation RMS " << 1000 * raw_t << " mm -> " << 1000 * out_t
              << " mm, rotation RMS " << raw_r << " deg -> " << out_r << " deg\n";
    EXPECT_LT(out_t, 0.6 * raw_t);
    EXPECT_LT(out_r, 0.6 * raw_r);
}

TEST(PoseFilter, LagStaysBoundedOnAMovingPose)
{
    lumis::PoseFilterOptions options;
    options.time_constant_s = 0.2; // heavy smoothing: the bound, not the smoothing, limits the lag
    lumis::PoseFilter filter(options);
    double worst_m = 0, worst_deg = 0;
    for (int i = 0; i < 120; ++i) {
        const double time = i / 30.0;
        lumis::RigidPose m;
        m.translation = glm::dvec3(0.4 * time, 0.1 * std::sin(3 * time), 1.0); // 0.4 m/s and more
        m.rotation = glm::angleAxis(rad(90.0 * time), glm::normalize(glm::dvec3(0.2, 1, 0.1)));
        const lumis::RigidPose f = filter.update(m, time);
        EXPECT_FALSE(i > 0 && filter.lastUpdateRestarted()) << i;
        worst_m = std::max(worst_m, glm::distance(f.translation, m.translation));
        worst_deg = std::max(worst_deg, lumis::rotationAngleDeg(f.rotation, m.rotation));
    }
    EXPECT_LE(worst_m, options.max_lag_m + 1e-12);
    EXPECT_LE(worst_deg, options.max_lag_deg + 1e-9);
    EXPECT_GT(worst_m, 0.9 * options.max_lag_m); // the bound was reached, so it was what held the lag
    EXPECT_GT(worst_deg, 0.9 * options.max_lag_deg);
}

TEST(PoseFilter, AJumpRestartsTheFilterAtTheMeasurement)
{
    lumis::PoseFilter filter;
    for (int i = 0; i < 30; ++i)
        filter.update(kStatic, i / 30.0);
    lumis::RigidPose step = kStatic; // 3 mm: smoothed, within the lag bound
    step.translation.x += 0.003;
    lumis::RigidPose f = filter.update(step, 1.0);
    EXPECT_FALSE(filter.lastUpdateRestarted());
    EXPECT_GT(glm::distance(f.translation, step.translation), 0.001);

    lumis::RigidPose jump = kStatic;
    jump.translation.z += 0.3;
    f = filter.update(jump, 1.0 + 1 / 30.0);
    EXPECT_TRUE(filter.lastUpdateRestarted());
    EXPECT_EQ(f.translation, jump.translation);

    lumis::RigidPose turn = jump;
    turn.rotation = glm::angleAxis(rad(30.0), glm::dvec3(0, 0, 1)) * jump.rotation;
    f = filter.update(turn, 1.0 + 2 / 30.0);
    EXPECT_TRUE(filter.lastUpdateRestarted());
    EXPECT_LT(lumis::rotationAngleDeg(f.rotation, turn.rotation), 1e-9);

    f = filter.update(kStatic, 0.5); // time went backwards: a new stream
    EXPECT_TRUE(filter.lastUpdateRestarted());
    EXPECT_EQ(f.translation, kStatic.translation);
}

TEST(PoseFilter, IsDeterministicAndIndependentOfTheFrameRate)
{
    // A 4 mm step (inside the lag bound) decays as exp(−t / τ) at 30 and at 60 fps alike.
    const lumis::PoseFilterOptions options;
    lumis::RigidPose step = kStatic;
    step.translation.y += 0.004;
    std::vector<double> remaining;
    for (int fps : {30, 60, 30}) {
        lumis::PoseFilter filter(options);
        filter.update(kStatic, 0.0);
        lumis::RigidPose f;
        for (int i = 1; i <= fps / 2; ++i)
            f = filter.update(step, static_cast<double>(i) / fps);
        remaining.push_back(glm::distance(f.translation, step.translation));
    }
    EXPECT_NEAR(remaining[0], 0.004 * std::exp(-0.5 / options.time_constant_s), 1e-12);
    EXPECT_NEAR(remaining[1], remaining[0], 1e-12);
    EXPECT_EQ(remaining[2], remaining[0]); // bit for bit

    lumis::PoseFilter filter(options);
    filter.update(kStatic, 0.0);
    const lumis::RigidPose same_time = filter.update(step, 0.0); // dt = 0: nothing moves
    EXPECT_EQ(same_time.translation, kStatic.translation);
}

TEST(PoseFilter, DisabledPassesTheMeasurementAndBadInputThrows)
{
    lumis::PoseFilterOptions off;
    off.enabled = false;
    lumis::PoseFilter filter(off);
    filter.update(kStatic, 0.0);
    lumis::RigidPose m = kStatic;
    m.translation.x += 0.002;
    EXPECT_EQ(filter.update(m, 1 / 30.0).translation, m.translation);

    lumis::PoseFilter on;
    EXPECT_THROW(on.update(kStatic, std::numeric_limits<double>::infinity()), lumis::Error);
    lumis::RigidPose nan_pose = kStatic;
    nan_pose.translation.x = std::nan("");
    EXPECT_THROW(on.update(nan_pose, 0.0), lumis::Error);
    for (const std::function<void(lumis::PoseFilterOptions&)>& spoil :
         std::vector<std::function<void(lumis::PoseFilterOptions&)>>{
             [](lumis::PoseFilterOptions& o) { o.time_constant_s = -1; },
             [](lumis::PoseFilterOptions& o) { o.time_constant_s = std::nan(""); },
             [](lumis::PoseFilterOptions& o) { o.max_lag_deg = 0; },
             [](lumis::PoseFilterOptions& o) { o.reset_distance_m = o.max_lag_m / 2; }}) {
        lumis::PoseFilterOptions o;
        spoil(o);
        EXPECT_THROW(lumis::PoseFilter{o}, lumis::Error);
    }
}

} // namespace
