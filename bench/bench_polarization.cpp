// Polarization speed: the Stokes fit of 4 and 3 captures of 2048×1024 linear RGB (one pass, a
// fixed linear combination per pixel), and demosaicing a 4096×2048 polarization mosaic at half
// and full (bilinear) resolution. Threads as the name says (cv::setNumThreads); output buffers
// reused as in a video stream. Content does not change the speed (no data-dependent branches).
#include <lumis/core/polarization/mosaic.hpp>
#include <lumis/core/polarization/stokes.hpp>

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>

#include <vector>

namespace {

std::vector<lumis::PolarizedCapture> captures(int count, int width)
{
    const std::vector<double> angles = count == 3 ? std::vector<double>{0.0, 60.0, 120.0}
                                                  : std::vector<double>{0.0, 45.0, 90.0, 135.0};
    cv::setRNGSeed(1);
    std::vector<lumis::PolarizedCapture> out;
    for (double a : angles) {
        cv::Mat rgb(width / 2, width, CV_32FC3);
        cv::randu(rgb, cv::Scalar::all(0.0), cv::Scalar::all(2.0));
        out.push_back({a, lumis::makePanorama(rgb, "bench")});
    }
    return out;
}

void BM_ComputeStokes(benchmark::State& state)
{
    cv::setNumThreads(static_cast<int>(state.range(1)));
    const std::vector<lumis::PolarizedCapture> caps = captures(static_cast<int>(state.range(0)), 2048);
    lumis::StokesImage out;
    lumis::computeStokes(caps, out);
    for (auto _ : state) {
        lumis::computeStokes(caps, out);
        benchmark::DoNotOptimize(out.s0.data);
    }
    const long long pixels = static_cast<long long>(caps[0].image.rgb.total());
    state.SetItemsProcessed(state.iterations() * pixels);
    state.SetBytesProcessed(state.iterations() * pixels * static_cast<long long>(12 * caps.size()));
}

void BM_Demosaic(benchmark::State& state, lumis::DemosaicMode mode, int type)
{
    cv::setNumThreads(static_cast<int>(state.range(0)));
    cv::Mat mosaic(2048, 4096, type);
    cv::randu(mosaic, cv::Scalar::all(0.0), cv::Scalar::all(type == CV_8UC3 ? 255.0 : 1.0));
    lumis::MosaicImages out;
    lumis::demosaicPolarization(mosaic, mode, out);
    for (auto _ : state) {
        lumis::demosaicPolarization(mosaic, mode, out);
        benchmark::DoNotOptimize(out[0].data);
    }
    state.SetItemsProcessed(state.iterations() * static_cast<long long>(mosaic.total()));
}

void BM_DemosaicHalf32F(benchmark::State& s) { BM_Demosaic(s, lumis::DemosaicMode::HalfResolution, CV_32FC3); }
void BM_DemosaicBilinear32F(benchmark::State& s) { BM_Demosaic(s, lumis::DemosaicMode::Bilinear, CV_32FC3); }
void BM_DemosaicHalf8U(benchmark::State& s) { BM_Demosaic(s, lumis::DemosaicMode::HalfResolution, CV_8UC3); }
void BM_DemosaicBilinear8U(benchmark::State& s) { BM_Demosaic(s, lumis::DemosaicMode::Bilinear, CV_8UC3); }

} // namespace

// Args: {captures, threads}.
BENCHMARK(BM_ComputeStokes)->Args({4, 1})->Args({4, 2})->Args({3, 1})->Args({3, 2})->Unit(benchmark::kMillisecond);
// Args: {threads}.
BENCHMARK(BM_DemosaicHalf32F)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DemosaicBilinear32F)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DemosaicHalf8U)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DemosaicBilinear8U)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
