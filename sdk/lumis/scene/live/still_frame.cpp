#include <lumis/scene/live/still_frame.hpp>

#include <lumis/core/capture/file_sources.hpp>
#include <lumis/core/error.hpp>
#include <lumis/core/image/image_io.hpp>
#include <lumis/scene/ar/ar_scene_document.hpp>
#include <lumis/scene/live/live_ar_scene.hpp>

#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cmath>
#include <string>

namespace lumis {
namespace {

// An ArScene's limits are the document's: one check serves both.
static_assert(kMaxArCameraSide == kMaxSceneDocumentCameraSide && kMaxArCameraPixels == kMaxSceneDocumentCameraPixels);

// How the errors name the scene's parts: a scene file of either format says the same.
struct SceneNames {
    std::string camera;     // "$.camera"
    std::string size_limit; // the constants a render size is bounded by
};

void checkRenderSize(const std::string& file, int width, int height, const SceneNames& names)
{
    if (width < 0 || height < 0 || width > kMaxSceneDocumentCameraSide || height > kMaxSceneDocumentCameraSide ||
        static_cast<long long>(width) * height > kMaxSceneDocumentCameraPixels)
        throw Error(file + ": a render size of " + std::to_string(width) + " × " + std::to_string(height) + " is outside 1 to " +
                    std::to_string(kMaxSceneDocumentCameraSide) + " per side and " + std::to_string(kMaxSceneDocumentCameraPixels) +
                    " pixels (" + names.size_limit + ")");
}

// The intrinsics refer to the camera's size: a frame of another size is scaled to it, which only
// keeps the geometry when the aspect ratios agree.
void checkFrameFitsCamera(const SceneDocument& document, const std::string& frame_file, cv::Size frame, const SceneNames& names)
{
    const PinholeCamera& camera = document.settings().camera;
    const double camera_aspect = static_cast<double>(camera.width) / camera.height;
    const double frame_aspect = static_cast<double>(frame.width) / frame.height;
    if (std::abs(frame_aspect / camera_aspect - 1.0) > kMaxFrameAspectMismatch)
        throw Error(document.file() + ": the frame '" + frame_file + "' is " + std::to_string(frame.width) + " × " +
                    std::to_string(frame.height) + " but " + names.camera + " is " + std::to_string(camera.width) + " × " +
                    std::to_string(camera.height) +
                    ": their aspect ratios differ, so the frame would be drawn squeezed (give the camera the frame's size)");
}

double stageMs(const FrameOutputs& out, Stage stage)
{
    const double ms = out.stage_ms[static_cast<std::size_t>(stage)];
    return ms > 0.0 ? ms : 0.0; // −1: did not run
}

ArRenderResult render(const SceneDocument& document, int width, int height, const SceneNames& names)
{
    checkRenderSize(document.file(), width, height, names);
    const SceneSettings& settings = document.settings();
    for (const auto& [asset, key] : {std::pair{&settings.frame, "frame"}, std::pair{&settings.panorama, "panorama"}})
        if (asset->empty())
            throw Error((document.file().empty() ? std::string("the scene document") : document.file()) + ": no " + key +
                        " to render from (settings." + key + " is empty)");
    // The frame first: a frame that does not fit the camera is refused before any work.
    const std::string frame_file = document.resolvePath(settings.frame);
    const cv::Mat camera_frame = readLinearImage(frame_file).rgb;
    checkFrameFitsCamera(document, frame_file, camera_frame.size(), names);

    const std::unique_ptr<LiveArScene> live = LiveArScene::still(document, width, height);
    // The panorama as the still-image source of `lumis live` reads it (EXR/HDR linear, others sRGB).
    const Frame panorama = readImageFrame(document.resolvePath(settings.panorama));
    // Local samples are cut at the camera's own resolution, which the intrinsics refer to.
    Frame ar;
    ar.format = PixelFormat::RgbFloat;
    if (camera_frame.cols != settings.camera.width || camera_frame.rows != settings.camera.height)
        cv::resize(camera_frame, ar.data, cv::Size(settings.camera.width, settings.camera.height), 0, 0, cv::INTER_AREA);
    else
        ar.data = camera_frame;
    ar.width = ar.data.cols;
    ar.height = ar.data.rows;

    PipelineDemand demand = live->demand(false);
    demand.lights = true; // the result reports the estimate, whatever the materials read
    FramePipelineOptions options = FramePipelineOptions::stillFrame(settings.camera);
    applyEstimateSettings(settings.estimate, options);
    options.panorama_position = panoramaPositionOf(settings); // where pinned distances start
    options.filter_lights = false; // one frame: nothing to filter
    FramePipeline pipeline(options);
    const FrameOutputs& out = pipeline.process(&panorama, &ar, demand);

    ArRenderResult result;
    result.estimate = out.estimate;
    result.timing.estimate_ms = stageMs(out, Stage::DecodePanorama) + stageMs(out, Stage::Lights);
    result.timing.environment_ms = stageMs(out, Stage::CubeMap) + stageMs(out, Stage::Prefilter);
    const auto t = std::chrono::steady_clock::now();
    live->apply(out);
    result.timing.upload_ms = stageMs(out, Stage::LocalSamples) +
                              std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();

    live->render(camera_frame); // first frame: programs compile, the shadow map settles
    const ArFrame frame = live->render(camera_frame);
    result.timing.draw_ms = frame.render_ms;
    result.timing.readback_ms = live->lastRenderTiming().readback_ms; // one pass
    result.timing.composite_ms = frame.composite_ms;
    result.composite = frame.composite;
    result.mask = frame.mask;
    return result;
}

} // namespace

void applyEstimateSettings(const EstimateSettings& settings, FramePipelineOptions& options)
{
    if (settings.detection_width > 0)
        options.detection.working_width = settings.detection_width;
    if (settings.cube_face_size > 0)
        options.cube_map.size = settings.cube_face_size;
    if (!settings.filter_lights)
        options.filter_lights = false;
    // Unset thresholds keep the options' own (the pipeline's defaults).
    if (settings.detection_ratio)
        options.detection.detection_ratio = *settings.detection_ratio;
    if (settings.min_power_fraction)
        options.detection.min_power_fraction = *settings.min_power_fraction;
    options.light_pins = settings.light_pins;
}

ArRenderResult renderArScene(const SceneDocument& document, int width, int height)
{
    return render(document, width, height, {"the scene's camera", "kMaxSceneDocumentCameraSide, kMaxSceneDocumentCameraPixels"});
}

ArRenderResult renderArScene(const ArScene& scene, int width, int height)
{
    const SceneNames names{"$.camera", "kMaxArCameraSide, kMaxArCameraPixels"};
    checkRenderSize(scene.file, width, height, names); // before the library is read
    return render(sceneDocumentOf(scene), width, height, names);
}

} // namespace lumis
