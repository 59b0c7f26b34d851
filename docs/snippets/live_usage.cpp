// The usage example of docs/live.md, compiled and run by the tests so that it cannot rot.
// Usage: live_usage LOCATION FRAMES  (a /dev/videoN camera, a video, an image sequence or an image)
#include <lumis/core/capture/frame_source.hpp>
#include <lumis/core/error.hpp>
#include <lumis/core/pipeline/frame_pipeline.hpp>

#include <cstdio>
#include <string>

int main(int argc, char** argv)
{
    if (argc != 3) {
        std::fprintf(stderr, "usage: live_usage LOCATION FRAMES\n");
        return 2;
    }
    try {
        // [usage]
        std::unique_ptr<lumis::FrameSource> camera = lumis::openFrameSource(argv[1]);
        lumis::FramePipeline pipeline;          // defaults: working width 256, light filter on
        lumis::PipelineDemand demand;           // what the scene reads; the rest never runs
        demand.lights = demand.ambient_sh = true;
        lumis::Frame frame;
        for (int i = 0; i < std::stoi(argv[2]) && camera->read(frame) == lumis::ReadStatus::Ok; ++i) {
            const lumis::FrameOutputs& out = pipeline.process(&frame, nullptr, demand);
            for (const lumis::Light& light : out.estimate.lights) // each with its stable tracker id
                std::printf("frame %lld: light %d towards (%.3f, %.3f, %.3f)\n", out.frame_index, light.id,
                            light.direction.x, light.direction.y, light.direction.z);
        }
        const lumis::StageStats lights = pipeline.stats(lumis::Stage::Lights);
        std::printf("lights: %lld runs, %lld kept (frame unchanged), mean %.2f ms, p95 %.2f ms\n", lights.runs,
                    lights.skipped_unchanged, lights.mean_ms, lights.p95_ms);
        // [usage]
        return lights.runs > 0 ? 0 : 1;
    } catch (const lumis::Error& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 1;
    }
}
