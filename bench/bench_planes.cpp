// Plane detection speed on the analytic room (floor, two walls, table top; 5 mm noise, 10 %
// outliers) at 10k and 100k points, and one PlaneMap update of the result. Single thread.
// Run: build/bench/bench_planes
#include <lumis/core/geometry/plane_detection.hpp>
#include <lumis/core/geometry/plane_tracker.hpp>
#include "support/plane_scene.hpp"

#include <benchmark/benchmark.h>

#include <map>

namespace {

const lumis::PointCloud& room(int points)
{
    static std::map<int, lumis::test::PlaneScene> cache;
    auto it = cache.find(points);
    if (it == cache.end()) it = cache.emplace(points, lumis::test::roomScene(points)).first;
    return it->second.cloud;
}

void BM_DetectPlanes(benchmark::State& state)
{
    const lumis::PointCloud& cloud = room(static_cast<int>(state.range(0)));
    lumis::PlaneDetectionOptions options;
    options.min_inliers = 100;
    std::size_t planes = 0;
    for (auto _ : state) {
        const std::vector<lumis::Plane> found = lumis::detectPlanes(cloud, options);
        planes = found.size();
        benchmark::DoNotOptimize(planes);
    }
    state.counters["planes"] = static_cast<double>(planes);
    state.counters["Mpts"] = benchmark::Counter(static_cast<double>(cloud.size()) * 1e-6,
                                                  benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_DetectPlanes)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);

void BM_PlaneMapUpdate(benchmark::State& state)
{
    lumis::PlaneDetectionOptions options;
    options.min_inliers = 100;
    const std::vector<lumis::Plane> frame = lumis::detectPlanes(room(10000), options);
    lumis::PlaneMap map;
    map.update(frame);
    for (auto _ : state) benchmark::DoNotOptimize(map.update(frame).size());
}
BENCHMARK(BM_PlaneMapUpdate)->Unit(benchmark::kMicrosecond);

} // namespace

BENCHMARK_MAIN();
