// Surface reconstruction speed: normals (k = 16 PCA), the sparse SDF and marching tetrahedra on
// 100k points (a 0.3 m sphere, a 4 × 3 × 2.5 m room seen from inside) at 4 cm and 2 cm voxels,
// each stage alone and the whole chain.
#include <lumis/core/geometry/marching_cubes.hpp>
#include <lumis/core/geometry/normals.hpp>
#include <lumis/core/geometry/signed_distance.hpp>
#include "support/surface_scenes.hpp"

#include <benchmark/benchmark.h>

namespace {

using namespace lumis;

const test::SurfaceScene& scene(int which)
{
    static const test::SurfaceScene scenes[2] = {
        [] {
            test::SampleSpec s;
            s.points = 100000;
            return test::sphereScene(0.3, s);
        }(),
        [] {
            test::SampleSpec s;
            s.points = 100000;
            return test::boxScene({2.0, 1.5, 1.25}, s, true);
        }()};
    return scenes[which];
}

NormalOrientation orientationOf(int which) { return which == 0 ? NormalOrientation::Propagate : NormalOrientation::TowardsSensor; }

PointCloud withNormals(int which)
{
    PointCloud cloud = scene(which).cloud;
    NormalOptions o;
    o.orientation = orientationOf(which);
    computeNormals(cloud, o);
    return cloud;
}

void BM_Normals(benchmark::State& state)
{
    const int which = static_cast<int>(state.range(0));
    NormalOptions o;
    o.orientation = orientationOf(which);
    for (auto _ : state)
        benchmark::DoNotOptimize(estimateNormals(scene(which).cloud, o));
    state.SetLabel(which == 0 ? "sphere" : "room");
}

void BM_SignedDistance(benchmark::State& state)
{
    const int which = static_cast<int>(state.range(0));
    const PointCloud cloud = withNormals(which);
    SdfOptions so;
    so.voxel_size = static_cast<double>(state.range(1)) / 1000.0;
    std::size_t samples = 0;
    for (auto _ : state)
        samples = buildSignedDistance(cloud, so).sampleCount();
    state.counters["samples"] = static_cast<double>(samples);
    state.SetLabel(which == 0 ? "sphere" : "room");
}

void BM_MarchingCubes(benchmark::State& state)
{
    const int which = static_cast<int>(state.range(0));
    SdfOptions so;
    so.voxel_size = static_cast<double>(state.range(1)) / 1000.0;
    const SparseSdf sdf = buildSignedDistance(withNormals(which), so);
    std::size_t triangles = 0;
    for (auto _ : state)
        triangles = extractSurface(sdf).triangles.size();
    state.counters["triangles"] = static_cast<double>(triangles);
    state.SetLabel(which == 0 ? "sphere" : "room");
}

void BM_PointsToMesh(benchmark::State& state)
{
    const int which = static_cast<int>(state.range(0));
    SdfOptions so;
    so.voxel_size = static_cast<double>(state.range(1)) / 1000.0;
    NormalOptions o;
    o.orientation = orientationOf(which);
    for (auto _ : state) {
        PointCloud cloud = scene(which).cloud;
        computeNormals(cloud, o);
        benchmark::DoNotOptimize(extractSurface(buildSignedDistance(cloud, so)));
    }
    state.SetLabel(which == 0 ? "sphere" : "room");
}

// Args: scene (0 sphere, 1 room), voxel in millimetres.
BENCHMARK(BM_Normals)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SignedDistance)->ArgsProduct({{0, 1}, {40, 20}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MarchingCubes)->ArgsProduct({{0, 1}, {40, 20}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PointsToMesh)->ArgsProduct({{0, 1}, {40, 20}})->Unit(benchmark::kMillisecond);

} // namespace

BENCHMARK_MAIN();
