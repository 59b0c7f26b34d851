// The AR frame on the CPU renderer (Mesa llvmpipe through EGL): samples/ar_room at 1280×720,
// rendered by LiveArScene in one pass (docs/rendering.md, "Speed"). Static: nothing moves, the
// shadow maps are reused; moving light: the lamp turns 1° a frame, so its map is drawn every
// frame; interactive: the editor's 512² tiles. Counters: the pass split into upload + draw and
// readback, and the maps drawn per frame. BM_EmptyFrame (nothing drawn) is the floor of any
// frame. The figures of docs/rendering.md: one benchmark per process,
// `bench_ar_frame --benchmark_filter=Static --benchmark_min_time=2` (a second renderer in the same
// process, as BM_EmptyFrame makes, slowed the next ones down).
#include <lumis/core/image/image_io.hpp>
#include <lumis/core/pipeline/frame_pipeline.hpp>
#include <lumis/scene/ar/ar_scene.hpp>
#include <lumis/scene/live/live_ar_scene.hpp>
#include <lumis/scene/live/still_frame.hpp>
#include <lumis/scene/nodes/shadow_maps.hpp>
#include <lumis/scene/render/offscreen_renderer.hpp>

#include <benchmark/benchmark.h>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <opencv2/imgproc.hpp>
#include <osg/Group>

#include <cmath>
#include <memory>

namespace {

constexpr int kWidth = 1280, kHeight = 720;

struct Room {
    lumis::ArScene scene = lumis::loadArScene(std::string(LUMIS_SOURCE_DIR) + "/samples/ar_room/scene.json",
                                              std::string(LUMIS_SOURCE_DIR) + "/materials");
    std::unique_ptr<lumis::LiveArScene> live;
    lumis::LightEstimate estimate;
    cv::Mat camera;

    Room()
    {
        live = std::make_unique<lumis::LiveArScene>(scene, kWidth, kHeight);
        const lumis::ArRenderResult still = lumis::renderArScene(scene, 64, 36); // the estimate, pins applied
        estimate = still.estimate;
        live->setLights(estimate);
        cv::resize(lumis::readLinearImage(scene.frame).rgb, camera, cv::Size(kWidth, kHeight), 0, 0, cv::INTER_AREA);
        live->render(camera); // programs compiled, maps drawn
    }
};

Room& room()
{
    static Room r;
    return r;
}

void report(benchmark::State& state, double draw_ms, double readback_ms, unsigned long long maps_drawn)
{
    const auto frames = static_cast<double>(state.iterations());
    state.counters["draw_ms"] = draw_ms / frames;
    state.counters["readback_ms"] = readback_ms / frames;
    state.counters["maps_drawn_per_frame"] = static_cast<double>(maps_drawn) / frames;
}

void run(benchmark::State& state, lumis::LiveArScene::RenderQuality quality, bool move_light)
{
    Room& r = room();
    lumis::LightEstimate estimate = r.estimate;
    const glm::dvec3 direction = estimate.lights.empty() ? glm::dvec3(0, 0, 1) : estimate.lights[0].direction;
    const glm::dvec3 origin = estimate.lights.empty() ? glm::dvec3(0.0) : estimate.lights[0].position - estimate.lights[0].distance_m * direction;
    r.live->render(r.camera, quality); // the quality's maps settle
    const unsigned long long drawn_before = r.live->shadows().totalStats().rendered;
    double draw = 0, readback = 0;
    int frame = 0;
    for (auto _ : state) {
        if (move_light && !estimate.lights.empty()) {
            lumis::Light& lamp = estimate.lights[0];
            const double a = glm::radians(1.0 * (++frame % 20));
            lamp.direction = glm::normalize(glm::dvec3(direction.x * std::cos(a) - direction.y * std::sin(a),
                                                       direction.x * std::sin(a) + direction.y * std::cos(a), direction.z));
            lamp.position = origin + lamp.distance_m * lamp.direction;
            r.live->setLights(estimate);
        }
        const lumis::ArFrame f = r.live->render(r.camera, quality);
        benchmark::DoNotOptimize(f.composite.data);
        draw += r.live->lastRenderTiming().draw_ms;
        readback += r.live->lastRenderTiming().readback_ms;
    }
    report(state, draw, readback, r.live->shadows().totalStats().rendered - drawn_before);
    r.live->setLights(r.estimate);
}

void BM_ArFrameStatic(benchmark::State& state) { run(state, lumis::LiveArScene::RenderQuality::Full, false); }
void BM_ArFrameMovingLight(benchmark::State& state) { run(state, lumis::LiveArScene::RenderQuality::Full, true); }
void BM_ArFrameInteractive(benchmark::State& state) { run(state, lumis::LiveArScene::RenderQuality::Interactive, false); }
void BM_ArFrameModel(benchmark::State& state) // the free camera: the modelled floor, no frame
{
    Room& r = room();
    for (auto _ : state)
        benchmark::DoNotOptimize(r.live->renderModel().data);
}

// Nothing drawn: the clear, the float target's readback and OSG's frame, the floor of any frame.
void BM_EmptyFrame(benchmark::State& state)
{
    lumis::OffscreenRenderer renderer(kWidth, kHeight);
    osg::ref_ptr<osg::Group> empty = new osg::Group;
    renderer.setScene(empty.get());
    renderer.renderRgbaFloat();
    for (auto _ : state)
        benchmark::DoNotOptimize(renderer.renderRgbaFloat().data);
}

BENCHMARK(BM_EmptyFrame)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ArFrameStatic)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ArFrameMovingLight)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ArFrameInteractive)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ArFrameModel)->Unit(benchmark::kMillisecond)->UseRealTime();

} // namespace

BENCHMARK_MAIN();
