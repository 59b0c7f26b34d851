// Environment speed: panorama → cube map (ours, and a plain cv::remap of the same mapping),
// spherical-harmonic projection at several resolutions, and the GGX prefilter chain. One thread
// unless the name says otherwise; buffers reused as in a video stream. Figures: docs/environment.md.
#include "bench_scenes.hpp"
#include <lumis/core/environment/cube_map_builder.hpp>
#include <lumis/core/environment/specular_prefilter.hpp>
#include <lumis/core/environment/spherical_harmonics.hpp>
#include <lumis/core/image/detail/working_image.hpp>
#include <lumis/core/sphere/equirect.hpp>

#include <benchmark/benchmark.h>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include <array>
#include <cmath>

namespace {

const lumis::Panorama& panorama2048()
{
    static const lumis::Panorama pano = lumis::test::renderSyntheticPanorama(lumis::bench::benchmarkScene(2048));
    return pano;
}

void BM_CubeMap(benchmark::State& state)
{
    cv::setNumThreads(static_cast<int>(state.range(1)));
    const int size = static_cast<int>(state.range(0));
    lumis::CubeMapBuilder builder;
    lumis::CubeMap cube;
    builder.build(panorama2048(), size, lumis::CubeMapFormat::Float, cube); // tables: once per size
    for (auto _ : state) {
        builder.build(panorama2048(), size, lumis::CubeMapFormat::Float, cube);
        benchmark::DoNotOptimize(cube.faces[0].data);
    }
}

// The straightforward implementation: bilinear lookups of every texel with cv::remap (maps
// precomputed, fixed-point), no area filtering (so coarse faces alias small lights).
void BM_CubeMapRemap(benchmark::State& state)
{
    cv::setNumThreads(static_cast<int>(state.range(1)));
    const int n = static_cast<int>(state.range(0));
    const lumis::Panorama& pano = panorama2048();
    std::array<cv::Mat, 6> map1, map2, faces;
    for (int f = 0; f < 6; ++f) {
        cv::Mat mx(n, n, CV_32F), my(n, n, CV_32F);
        for (int r = 0; r < n; ++r)
            for (int c = 0; c < n; ++c) {
                const glm::dvec3 d = lumis::cubeToWorld(
                    lumis::cubeFaceDirection(static_cast<lumis::CubeFace>(f), (c + 0.5) / n, (r + 0.5) / n));
                const glm::dvec2 uv = lumis::equirect::uvFromDirection(d / std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z));
                mx.at<float>(r, c) = static_cast<float>(uv.x * pano.width() - 0.5);
                my.at<float>(r, c) = static_cast<float>(std::clamp(uv.y * pano.height() - 0.5, 0.0, pano.height() - 1.0));
            }
        cv::convertMaps(mx, my, map1[static_cast<std::size_t>(f)], map2[static_cast<std::size_t>(f)], CV_16SC2);
    }
    for (auto _ : state) {
        for (std::size_t f = 0; f < 6; ++f)
            cv::remap(pano.rgb, faces[f], map1[f], map2[f], cv::INTER_LINEAR, cv::BORDER_WRAP);
        benchmark::DoNotOptimize(faces[0].data);
    }
}

void BM_ShProjection(benchmark::State& state)
{
    cv::setNumThreads(1);
    lumis::ShProjectionOptions options;
    options.max_width = static_cast<int>(state.range(0));
    for (auto _ : state) {
        const lumis::SphericalHarmonics sh = lumis::projectToSh(panorama2048().rgb, options);
        benchmark::DoNotOptimize(sh.coefficients[0].x);
    }
}

// What SH costs inside light detection: the detector's working image (1024×512 for a
// 2048×1024 frame, already computed) projected from a 256-wide copy.
void BM_ShFromWorkingImage(benchmark::State& state)
{
    cv::setNumThreads(1);
    lumis::WorkingImage work;
    lumis::buildWorkingImage(panorama2048().rgb, 2, work);
    for (auto _ : state) {
        const lumis::SphericalHarmonics sh = lumis::projectToSh(work.mean_rgb, lumis::ShProjectionOptions{256});
        benchmark::DoNotOptimize(sh.coefficients[0].x);
    }
}

void BM_SpecularPrefilter(benchmark::State& state)
{
    cv::setNumThreads(static_cast<int>(state.range(1)));
    lumis::CubeMapBuilder builder;
    lumis::CubeMap cube;
    builder.build(panorama2048(), 256, lumis::CubeMapFormat::Float, cube);
    lumis::SpecularPrefilterOptions options;
    options.samples = static_cast<int>(state.range(0));
    lumis::SpecularPrefilter prefilter;
    lumis::PrefilteredCubeMap chain;
    prefilter.build(cube, options, chain);
    for (auto _ : state) {
        prefilter.build(cube, options, chain);
        benchmark::DoNotOptimize(chain.levels.back().faces[0].data);
    }
}

} // namespace

// {face size, threads}
BENCHMARK(BM_CubeMap)->Args({256, 1})->Args({512, 1})->Args({256, 2})->Args({512, 2})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CubeMapRemap)->Args({256, 1})->Args({512, 1})->Unit(benchmark::kMillisecond);
// {max width (0 = full 2048)}
BENCHMARK(BM_ShProjection)->Arg(0)->Arg(1024)->Arg(512)->Arg(256)->Arg(128)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ShFromWorkingImage)->Unit(benchmark::kMillisecond);
// {samples, threads}: base 256, 5 levels
BENCHMARK(BM_SpecularPrefilter)->Args({16, 1})->Args({16, 2})->Args({32, 1})->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
