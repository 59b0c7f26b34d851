// The live frame pipeline per frame (docs/live.md): 2048×1024 8-bit 360° frames (as an MJPEG
// camera delivers them after decoding, and as MJPEG itself), for scenes that use only the
// lights, the lights and a glossy environment, and everything (plus a tracked 640×360 AR camera
// and one local sample); in a changing room (a lamp moving every frame) and a static one
// (change detection keeps the results). One thread. Each stage's mean is reported as a counter.
#include "bench_scenes.hpp"
#include <lumis/core/capture/frame_source.hpp>
#include <lumis/core/image/color.hpp>
#include <lumis/core/pipeline/frame_pipeline.hpp>
#include "support/synthetic_marker.hpp"

#include <benchmark/benchmark.h>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <vector>

namespace {

constexpr int kVariants = 8;

// The benchmark room with its lamp at kVariants azimuths, as 8-bit sRGB frames (and as JPEG).
struct Recording {
    std::vector<lumis::Frame> rgb8, mjpeg;
};

const Recording& recording()
{
    static const Recording r = [] {
        Recording out;
        for (int i = 0; i < kVariants; ++i) {
            lumis::test::SyntheticScene scene = lumis::bench::benchmarkScene(2048);
            scene.lights[2].direction = lumis::test::directionFromDegrees(140.0 + 2.0 * i, 10.0);
            scene.supersampling = 2;
            const lumis::Panorama ldr = lumis::test::toLowDynamicRange(lumis::test::renderSyntheticPanorama(scene), 0.05);
            lumis::Frame f;
            f.data.create(ldr.rgb.size(), CV_8UC3);
            ldr.rgb.forEach<cv::Vec3f>([&](const cv::Vec3f& p, const int* pos) {
                cv::Vec3b& q = f.data.at<cv::Vec3b>(pos[0], pos[1]);
                for (int c = 0; c < 3; ++c)
                    q[c] = cv::saturate_cast<unsigned char>(255.0f * lumis::color::linearToSrgb(std::min(p[c], 1.0f)) + 0.5f);
            });
            f.format = lumis::PixelFormat::Rgb8;
            f.width = f.data.cols;
            f.height = f.data.rows;
            out.rgb8.push_back(f);
            lumis::Frame j = f;
            std::vector<unsigned char> bytes;
            cv::Mat bgr;
            cv::cvtColor(f.data, bgr, cv::COLOR_RGB2BGR);
            cv::imencode(".jpg", bgr, bytes, {cv::IMWRITE_JPEG_QUALITY, 90});
            j.data = cv::Mat(1, static_cast<int>(bytes.size()), CV_8UC1, bytes.data()).clone();
            j.format = lumis::PixelFormat::Mjpeg;
            out.mjpeg.push_back(j);
        }
        return out;
    }();
    return r;
}

const lumis::Frame& arFrame()
{
    static const lumis::Frame f = [] {
        lumis::Frame frame;
        frame.data = lumis::test::renderMarkerView(lumis::test::smallArCamera(),
                                                   lumis::test::lookAt({0.3, -0.8, 0.6}, glm::dvec3(0.0)));
        frame.format = lumis::PixelFormat::Rgb8;
        frame.width = frame.data.cols;
        frame.height = frame.data.rows;
        return frame;
    }();
    return f;
}

enum Scene { LightsOnly = 0, Glossy = 1, Everything = 2 };

lumis::PipelineDemand demandOf(int scene)
{
    lumis::PipelineDemand d;
    d.lights = d.ambient_sh = true;
    if (scene >= Glossy)
        d.glossy_environment = true;
    if (scene == Everything) {
        d.camera_pose = d.ar_frame = true;
        d.local_samples.push_back({0, {{-0.1, -0.1, 0.0}, {0.1, 0.1, 0.2}}});
    }
    return d;
}

// range(0): scene; range(1): 1 = the lamp moves every frame, 0 = a static room;
// range(2): 1 = MJPEG input (decoded in the pipeline), 0 = decoded 8-bit frames.
void BM_PipelineFrame(benchmark::State& state)
{
    cv::setNumThreads(1);
    const int scene = static_cast<int>(state.range(0));
    const bool moving = state.range(1) != 0, mjpeg = state.range(2) != 0;
    const std::vector<lumis::Frame>& frames = mjpeg ? recording().mjpeg : recording().rgb8;
    lumis::FramePipelineOptions options;
    options.cube_map.size = 128;
    options.ar_intrinsics = lumis::test::smallArCamera();
    lumis::FramePipeline pipeline(options);
    const lumis::PipelineDemand demand = demandOf(scene);
    const lumis::Frame* ar = scene == Everything ? &arFrame() : nullptr;
    pipeline.process(&frames[0], ar, demand); // tables and buffers are built once
    pipeline.resetStats();
    long long i = 0;
    for (auto _ : state) {
        const lumis::Frame& pano = frames[static_cast<std::size_t>(moving ? ++i % kVariants : 0)];
        benchmark::DoNotOptimize(pipeline.process(&pano, ar, demand).frame_index);
    }
    for (std::size_t s = 0; s < lumis::kStageCount; ++s) {
        const lumis::StageStats st = pipeline.stats(static_cast<lumis::Stage>(s));
        if (st.runs > 0)
            state.counters[std::string(lumis::toString(static_cast<lumis::Stage>(s))) + "_ms"] = st.mean_ms;
    }
}
BENCHMARK(BM_PipelineFrame)
    ->ArgNames({"scene", "moving", "mjpeg"})
    ->ArgsProduct({{LightsOnly, Glossy, Everything}, {1, 0}, {0}})
    ->Args({LightsOnly, 1, 1})
    ->Args({Everything, 1, 1})
    ->Unit(benchmark::kMillisecond);

} // namespace

BENCHMARK_MAIN();
