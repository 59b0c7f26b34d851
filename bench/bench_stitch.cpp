// Dual-fisheye stitching speed: a 1280×720 THETA S frame → 2048×1024 and 1024×512 panoramas,
// 8-bit and float, and the lookup table built once per calibration and output size. Threads as
// the name says (cv::setNumThreads); buffers reused as in a video stream.
#include "bench_scenes.hpp"
#include <lumis/core/capture/dual_fisheye.hpp>

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>

namespace {

// The simulated camera frame, float and 8-bit (linear × 255: content does not change the speed).
const cv::Mat& dualFrame(int type)
{
    static const cv::Mat dual_f = lumis::renderDualFisheye(
        lumis::test::renderSyntheticPanorama(lumis::bench::benchmarkScene(2048)).rgb, lumis::defaultThetaS(1280, 720));
    static const cv::Mat dual_8 = [] {
        cv::Mat m;
        dual_f.convertTo(m, CV_8UC3, 255.0);
        return m;
    }();
    return type == CV_8UC3 ? dual_8 : dual_f;
}

void BM_StitchLookupTable(benchmark::State& state)
{
    cv::setNumThreads(static_cast<int>(state.range(1)));
    const lumis::DualFisheyeCalibration calibration = lumis::defaultThetaS(1280, 720);
    for (auto _ : state) {
        lumis::DualFisheyeStitcher stitcher(calibration, static_cast<int>(state.range(0)));
        benchmark::DoNotOptimize(stitcher.blendPixels());
    }
}

void BM_Stitch(benchmark::State& state, int type)
{
    cv::setNumThreads(static_cast<int>(state.range(1)));
    const cv::Mat& dual = dualFrame(type);
    lumis::DualFisheyeStitcher stitcher(lumis::defaultThetaS(1280, 720), static_cast<int>(state.range(0)));
    cv::Mat panorama;
    stitcher.stitch(dual, panorama);
    for (auto _ : state) {
        stitcher.stitch(dual, panorama);
        benchmark::DoNotOptimize(panorama.data);
    }
    state.counters["blend_px"] = static_cast<double>(stitcher.blendPixels());
    state.SetItemsProcessed(state.iterations() * static_cast<long long>(panorama.total()));
}

void BM_Stitch8U(benchmark::State& state) { BM_Stitch(state, CV_8UC3); }
void BM_Stitch32F(benchmark::State& state) { BM_Stitch(state, CV_32FC3); }

} // namespace

BENCHMARK(BM_StitchLookupTable)->Args({2048, 1})->Args({1024, 1})->Args({2048, 2})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Stitch8U)->Args({2048, 1})->Args({1024, 1})->Args({2048, 2})->Args({1024, 2})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Stitch32F)->Args({2048, 1})->Args({1024, 1})->Args({2048, 2})->Args({1024, 2})->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
