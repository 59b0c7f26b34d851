// Pipeline bookkeeping: stage timers (mean, nearest-rank p95 over a window, skips), the sparse
// frame-change measure (identical, scaled, local change, black, NaN, size change), and demand
// merging.
#include <lumis/core/pipeline/frame_change.hpp>
#include <lumis/core/pipeline/pipeline_demand.hpp>
#include <lumis/core/pipeline/stage_stats.hpp>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace {

TEST(StageStats, MeanAndNearestRankPercentile)
{
    lumis::StageTimer timer;
    for (int i = 1; i <= 100; ++i)
        timer.recordRun(static_cast<double>(i));
    timer.recordSkipInterval();
    timer.recordSkipUnchanged();
    timer.recordSkipUnchanged();
    const lumis::StageStats s = timer.stats();
    EXPECT_EQ(s.runs, 100);
    EXPECT_EQ(s.skipped_interval, 1);
    EXPECT_EQ(s.skipped_unchanged, 2);
    EXPECT_DOUBLE_EQ(s.mean_ms, 50.5);
    EXPECT_DOUBLE_EQ(s.p95_ms, 95.0);
    EXPECT_DOUBLE_EQ(s.max_ms, 100.0);
    timer.reset();
    EXPECT_EQ(timer.stats().runs, 0);
    EXPECT_EQ(timer.stats().p95_ms, 0.0);
}

TEST(StageStats, PercentileFollowsTheMostRecentWindow)
{
    lumis::StageTimer timer;
    for (std::size_t i = 0; i < lumis::StageTimer::kWindow; ++i)
        timer.recordRun(100.0);
    for (std::size_t i = 0; i < lumis::StageTimer::kWindow; ++i)
        timer.recordRun(1.0);
    const lumis::StageStats s = timer.stats();
    EXPECT_DOUBLE_EQ(s.p95_ms, 1.0);      // the slow start has left the window
    EXPECT_DOUBLE_EQ(s.mean_ms, 50.5);    // the mean is over every run
    EXPECT_DOUBLE_EQ(s.max_ms, 100.0);
}

TEST(StageStats, EveryStageHasAName)
{
    for (std::size_t s = 0; s < lumis::kStageCount; ++s)
        EXPECT_STRNE(lumis::toString(static_cast<lumis::Stage>(s)), "?") << s;
}

cv::Mat gradient(int width, int height, float scale)
{
    cv::Mat m(height, width, CV_32FC3);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            m.at<cv::Vec3f>(y, x) = cv::Vec3f(1.0f, 1.0f, 1.0f) * (scale * (0.1f + static_cast<float>(x + y) / static_cast<float>(width + height)));
    return m;
}

TEST(FrameChange, ZeroForTheSameFrameAndTheRelativeChangeForAScaledOne)
{
    lumis::FrameChangeMeter meter;
    meter.measure(gradient(512, 256, 1.0f));
    EXPECT_TRUE(std::isinf(meter.compare({}).mean)); // no reference yet
    const std::vector<float> reference = meter.cells();
    meter.measure(gradient(512, 256, 1.0f));
    EXPECT_DOUBLE_EQ(meter.compare(reference).mean, 0.0);
    EXPECT_DOUBLE_EQ(meter.compare(reference).peak, 0.0);
    meter.measure(gradient(512, 256, 1.1f));
    // Σ|ΔY| / Σ level = 0.1 / 1.05 for a uniform 10 % gain; every cell changes alike.
    const lumis::FrameChange c = meter.compare(reference);
    EXPECT_NEAR(c.mean, 0.1 / 1.05, 1e-4);
    EXPECT_LT(c.peak, 0.1 / 1.05 + 1e-3);
    EXPECT_TRUE(c.exceeds(0.01, 0.25));
    EXPECT_FALSE(c.exceeds(0.2, 0.25));
}

cv::Mat noisyRoom(std::uint64_t seed, double lamp_level)
{
    cv::Mat m(1024, 2048, CV_32FC3);
    cv::RNG rng(seed);
    rng.fill(m, cv::RNG::NORMAL, cv::Scalar::all(0.05), cv::Scalar::all(0.05 * 0.05)); // 5 % sensor noise
    if (lamp_level > 0.0)
        cv::circle(m, cv::Point(700, 300), 6, cv::Scalar::all(lamp_level), cv::FILLED); // radius 6 px ≈ 1°
    return m;
}

TEST(FrameChange, SensorNoiseStaysBelowTheThresholdsWhileASmallLampSwitchingOffDoesNot)
{
    lumis::FrameChangeMeter meter;
    meter.measure(noisyRoom(1, 2.0));
    const std::vector<float> reference = meter.cells();
    EXPECT_LE(meter.coveredRadiusDeg(), 1.0); // a lamp of 1° radius always touches a sampled row
    meter.measure(noisyRoom(2, 2.0)); // same room, new noise
    const lumis::FrameChange noise = meter.compare(reference);
    EXPECT_FALSE(noise.exceeds(0.01, 0.25)) << "noise: mean " << noise.mean << " peak " << noise.peak;
    meter.measure(noisyRoom(3, 0.0)); // the lamp (0.01 % of the frame) switched off
    const lumis::FrameChange off = meter.compare(reference);
    EXPECT_LT(off.mean, 0.01);       // below the mean threshold …
    EXPECT_GT(off.peak, 1.0);        // … but its cells change by more than 100 %
    EXPECT_TRUE(off.exceeds(0.01, 0.25));
}

TEST(FrameChange, NaNPixelsAreLeftOut)
{
    lumis::FrameChangeMeter meter;
    cv::Mat a(512, 1024, CV_32FC3, cv::Scalar::all(0.5));
    meter.measure(a);
    const std::vector<float> reference = meter.cells();
    cv::Mat c = a.clone();
    c(cv::Rect(0, 0, 1024, 100)).setTo(cv::Scalar::all(std::numeric_limits<float>::quiet_NaN()));
    c(cv::Rect(0, 200, 1024, 4)).setTo(cv::Scalar::all(std::numeric_limits<float>::infinity()));
    meter.measure(c);
    const lumis::FrameChange change = meter.compare(reference);
    EXPECT_TRUE(std::isfinite(change.mean));
    EXPECT_LT(change.peak, 1e-6);
}

TEST(FrameChange, EightBitFramesBlackFramesAndSizeChanges)
{
    lumis::FrameChangeMeter meter;
    cv::Mat black(64, 128, CV_8UC3, cv::Scalar::all(0));
    meter.measure(black);
    const std::vector<float> reference = meter.cells();
    meter.measure(black);
    EXPECT_EQ(meter.compare(reference).mean, 0.0);
    EXPECT_EQ(meter.compare(reference).peak, 0.0);
    meter.measure(cv::Mat(64, 128, CV_8UC3, cv::Scalar::all(128)));
    EXPECT_DOUBLE_EQ(meter.compare(reference).mean, 2.0); // from black: the largest change there is
    const std::vector<float> grey = meter.cells();
    meter.measure(cv::Mat(32, 64, CV_8UC3, cv::Scalar::all(128)));
    EXPECT_TRUE(std::isinf(meter.compare(grey).mean)); // a new size has no reference
}

TEST(PipelineDemand, MergingIsAnOrAndLocalRequestsAreKeyedById)
{
    lumis::PipelineDemand a, b;
    EXPECT_FALSE(a.any());
    a.lights = true;
    a.local_samples.push_back({1, {{0, 0, 0}, {1, 1, 1}}});
    b.glossy_environment = true;
    b.local_samples.push_back({1, {{0, 0, 0}, {2, 2, 2}}});
    b.local_samples.push_back({2, {{0, 0, 0}, {1, 1, 1}}});
    a |= b;
    EXPECT_TRUE(a.lights);
    EXPECT_TRUE(a.glossy_environment);
    EXPECT_FALSE(a.environment);
    ASSERT_EQ(a.local_samples.size(), 2u);
    EXPECT_EQ(a.local_samples[0].bounds.max.x, 2.0);
    EXPECT_TRUE(a.any());
}

} // namespace
