// Light detection speed: both modes at 1024×512, 2048×1024 and 3840×1920, and the working
// resolutions in between. One thread (OpenCV's pool is switched off), buffers reused as in a
// video stream. Run: build/bench/bench_lights  (docs/lights.md lists the figures).
#include "bench_scenes.hpp"
#include <lumis/core/lights/detect_incident_lights.hpp>

#include <benchmark/benchmark.h>
#include <opencv2/core/utility.hpp>

#include <map>

namespace {

const lumis::Panorama& panorama(int width)
{
    static std::map<int, lumis::Panorama> cache;
    auto it = cache.find(width);
    if (it == cache.end())
        it = cache.emplace(width, lumis::test::renderSyntheticPanorama(lumis::bench::benchmarkScene(width))).first;
    return it->second;
}

void detect(benchmark::State& state, lumis::LightDetectionMode mode)
{
    cv::setNumThreads(1);
    const lumis::Panorama& pano = panorama(static_cast<int>(state.range(0)));
    lumis::LightDetectionOptions options;
    options.mode = mode;
    options.working_width = static_cast<int>(state.range(1));
    lumis::LightDetector detector;
    detector.detect(pano, options); // first frame: buffers are allocated (not what a stream pays)
    std::size_t lights = 0;
    for (auto _ : state) {
        const lumis::LightEstimate est = detector.detect(pano, options);
        lights = est.lights.size();
        benchmark::DoNotOptimize(lights);
    }
    state.counters["lights"] = static_cast<double>(lights);
    state.counters["Mpix/s"] = benchmark::Counter(static_cast<double>(pano.rgb.total()) * 1e-6,
                                                  benchmark::Counter::kIsIterationInvariantRate);
}

void BM_DetectSphere(benchmark::State& state) { detect(state, lumis::LightDetectionMode::Sphere); }
void BM_DetectThesis(benchmark::State& state) { detect(state, lumis::LightDetectionMode::Thesis); }

// {panorama width, working width (0 = full)}
void resolutions(benchmark::internal::Benchmark* b)
{
    for (const int w : {1024, 2048, 3840})
        for (const int working : {0, 1024, 512, 256})
            if (working < w)
                b->Args({w, working});
    b->Unit(benchmark::kMillisecond);
}

} // namespace

BENCHMARK(BM_DetectSphere)->Apply(resolutions);
BENCHMARK(BM_DetectThesis)->Apply(resolutions);
BENCHMARK_MAIN();
