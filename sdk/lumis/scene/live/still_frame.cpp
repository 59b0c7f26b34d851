#include <lumis/scene/live/still_frame.hpp>

#include <lumis/core/capture/file_sources.hpp>
#include <lumis/core/error.hpp>
#include <lumis/core/image/image_io.hpp>
#include <lumis/core/pipeline/frame_pipeline.hpp>
#include <lumis/scene/live/live_ar_scene.hpp>

#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cmath>
#include <string>

namespace lumis {
namespace {

// The intrinsics refer to the camera's size: a frame of another size is scaled to it, which only
// keeps the geometry when the aspect ratios agree.
void checkFrameFitsCamera(const ArScene& scene, cv::Size frame)
{
    const double camera_aspect = static_cast<double>(scene.camera.width) / scene.camera.height;
    const double frame_aspect = static_cast<double>(frame.width) / frame.height;
    if (std::abs(frame_aspect / camera_aspect - 1.0) > kMaxFrameAspectMismatch)
        throw Error(scene.file + ": the frame '" + scene.frame + "' is " + std::to_string(frame.width) + " × " +
                    std::to_string(frame.height) + " but $.camera is " + std::to_string(scene.camera.width) + " × " +
                    std::to_string(scene.camera.height) +
                    ": their aspect ratios differ, so the frame would be drawn squeezed (give the camera the frame's size)");
}

double stageMs(const FrameOutputs& out, Stage stage)
{
    const double ms = out.stage_ms[static_cast<std::size_t>(stage)];
    return ms > 0.0 ? ms : 0.0; // −1: did not run
}

} // namespace

ArRenderResult renderArScene(const ArScene& scene, int width, int height)
{
    if (width < 0 || height < 0 || width > kMaxArCameraSide || height > kMaxArCameraSide ||
        static_cast<long long>(width) * height > kMaxArCameraPixels)
        throw Error(scene.file + ": a render size of " + std::to_string(width) + " × " + std::to_string(height) +
                    " is outside 1 to " + std::to_string(kMaxArCameraSide) + " per side and " + std::to_string(kMaxArCameraPixels) +
                    " pixels (kMaxArCameraSide, kMaxArCameraPixels)");
    // The frame first: a frame that does not fit the camera is refused before any work.
    const cv::Mat camera_frame = readLinearImage(scene.frame).rgb;
    checkFrameFitsCamera(scene, camera_frame.size());

    LiveArScene live(scene, width, height);
    // The panorama as the still-image source of `lumis live` reads it (EXR/HDR linear, others sRGB).
    const Frame panorama = readImageFrame(scene.panorama);
    // Local samples are cut at the camera's own resolution, which the intrinsics refer to.
    Frame ar;
    ar.format = PixelFormat::RgbFloat;
    if (camera_frame.cols != scene.camera.width || camera_frame.rows != scene.camera.height)
        cv::resize(camera_frame, ar.data, cv::Size(scene.camera.width, scene.camera.height), 0, 0, cv::INTER_AREA);
    else
        ar.data = camera_frame;
    ar.width = ar.data.cols;
    ar.height = ar.data.rows;

    PipelineDemand demand = live.demand(false);
    demand.lights = true; // the result reports the estimate, whatever the materials read
    FramePipeline pipeline(FramePipelineOptions::stillFrame(scene.camera));
    const FrameOutputs& out = pipeline.process(&panorama, &ar, demand);

    ArRenderResult result;
    result.estimate = out.estimate;
    result.timing.estimate_ms = stageMs(out, Stage::DecodePanorama) + stageMs(out, Stage::Lights);
    result.timing.environment_ms = stageMs(out, Stage::CubeMap) + stageMs(out, Stage::Prefilter);
    const auto t = std::chrono::steady_clock::now();
    live.apply(out);
    result.timing.upload_ms = stageMs(out, Stage::LocalSamples) +
                              std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();

    live.render(camera_frame); // first frame: programs compile, the shadow map settles
    const ArFrame frame = live.render(camera_frame);
    result.timing.draw_ms = frame.render_ms;
    result.timing.readback_ms = live.lastRenderTiming().readback_ms * 3.0; // three passes
    result.timing.composite_ms = frame.composite_ms;
    result.composite = frame.composite;
    result.with_virtual = frame.with_virtual;
    result.real_only = frame.real_only;
    result.mask = frame.mask;
    return result;
}

} // namespace lumis
