// `lumis live`: the live pipeline on cameras or recordings (docs/live.md). One JSON line per
// frame on stdout (lights with stable ids, pose, the time of every stage that ran); --stats
// prints the stage table to stderr at the end, so stdout stays parseable.
#include "command.hpp"
#include "elapsed.hpp"
#include "json_output.hpp"
#include "light_json.hpp"
#include "outputs.hpp"
#include "sh_json.hpp"
#include <lumis/core/capture/frame_source.hpp>
#include <lumis/core/capture/v4l2_source.hpp>
#include <lumis/core/error.hpp>
#include <lumis/core/image/image_io.hpp>
#include <lumis/core/io/file_io.hpp>
#include <lumis/core/pipeline/frame_pipeline.hpp>
#ifdef LUMIS_HAVE_SCENE
#include <lumis/scene/document/document_file.hpp>
#include <lumis/scene/live/live_ar_scene.hpp>
#include <lumis/scene/live/still_frame.hpp>
#endif

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>

namespace lumis::cli {
namespace {

struct LiveArguments {
    std::string pano_device, pano_video, ar_device, ar_video, calibration, intrinsics, scene_path, render_out;
    bool stats = false, quiet = false, no_filter = false, uses_given = false;
    int frames = 0; // 0: until the streams end
    int render_width = 0, render_height = 0;
    SourceOptions device_options;
    FramePipelineOptions options;
    PipelineDemand uses;
};

// The folder an image-sequence location reads from (a folder, or a pattern's folder), else "".
std::string sequenceFolder(const std::string& location)
{
    std::error_code ec;
    if (location.empty())
        return {};
    if (std::filesystem::is_directory(location, ec))
        return location;
    if (location.find('%') != std::string::npos) {
        const std::string parent = std::filesystem::path(location).parent_path().string();
        return parent.empty() ? "." : parent;
    }
    return {};
}

bool stageFromName(const std::string& name, Stage& stage)
{
    for (std::size_t s = 0; s < kStageCount; ++s)
        if (name == toString(static_cast<Stage>(s))) {
            stage = static_cast<Stage>(s);
            return true;
        }
    return false;
}

bool parseUses(const std::string& list, PipelineDemand& demand)
{
    std::stringstream in(list);
    std::string item;
    while (std::getline(in, item, ',')) {
        if (item == "lights")
            demand.lights = true;
        else if (item == "ambient_sh")
            demand.ambient_sh = true;
        else if (item == "environment")
            demand.environment = true;
        else if (item == "glossy_environment")
            demand.glossy_environment = true;
        else if (item == "pose")
            demand.camera_pose = demand.ar_frame = true;
        else if (item == "all")
            demand.lights = demand.ambient_sh = demand.environment = demand.glossy_environment = demand.camera_pose =
                demand.ar_frame = true;
        else
            return false;
    }
    return true;
}

const char* stateName(TrackingState s)
{
    switch (s) {
    case TrackingState::NeverSeen: return "never_seen";
    case TrackingState::Tracking: return "tracking";
    case TrackingState::Lost: return "lost";
    }
    return "?";
}

nlohmann::json frameJson(const FrameOutputs& out)
{
    nlohmann::json lights = nlohmann::json::array();
    for (const Light& l : out.estimate.lights)
        lights.push_back(lightJson(l));
    nlohmann::json timings = nlohmann::json::object();
    for (std::size_t s = 0; s < kStageCount; ++s)
        if (out.stage_ms[s] >= 0.0)
            timings[toString(static_cast<Stage>(s))] = out.stage_ms[s];
    nlohmann::json j = {{"frame", out.frame_index},
                        {"timestamp_s", out.timestamp_s},
                        {"estimate_state", toString(out.estimate.state)},
                        {"estimate_timestamp_s", out.estimate.timestamp_s},
                        {"lights_updated", out.lights_updated},
                        {"lights", lights},
                        {"cube_faces_rebuilt", out.cube_faces_rebuilt},
                        {"timings_ms", timings}};
    if (out.sh_updated)
        j["ambient_sh"] = shToJson(out.estimate.ambient_sh);
    if (out.tracking) {
        const TrackingResult& t = *out.tracking;
        const glm::dvec3 c = t.cameraCentre();
        j["pose"] = {{"state", stateName(t.state)},
                     {"marker_id", t.marker_id},
                     {"camera_centre", {c.x, c.y, c.z}},
                     {"reprojection_error_px", t.reprojection_error_px},
                     {"frames_since_seen", t.frames_since_seen}};
    }
    return j;
}

void printStageTable(const FramePipeline& pipeline, double wall_ms)
{
    std::fprintf(stderr, "%-16s %8s %10s %10s %10s %10s\n", "stage", "runs", "skip:every", "skip:same", "mean ms", "p95 ms");
    double per_frame = 0.0;
    for (std::size_t s = 0; s < kStageCount; ++s) {
        const StageStats st = pipeline.stats(static_cast<Stage>(s));
        std::fprintf(stderr, "%-16s %8lld %10lld %10lld %10.3f %10.3f\n", toString(static_cast<Stage>(s)), st.runs, st.skipped_interval,
                     st.skipped_unchanged, st.mean_ms, st.p95_ms);
        per_frame += st.total_ms;
    }
    const double frames = static_cast<double>(std::max<long long>(1, pipeline.framesProcessed()));
    std::fprintf(stderr, "%lld frames; pipeline %.3f ms per frame (sum of stages); wall %.3f ms per frame (with reading)\n",
                 pipeline.framesProcessed(), per_frame / frames, wall_ms / frames);
}

struct Stream {
    std::unique_ptr<FrameSource> source;
    Frame frame;
    bool ended = false;
    // Reads the next frame; false when there is none this time (end, timeout, reconnecting).
    bool next(const char* what)
    {
        if (!source || ended)
            return false;
        const ReadStatus status = source->read(frame, 2000);
        if (status == ReadStatus::Ok)
            return true;
        if (status == ReadStatus::EndOfStream)
            ended = true;
        else
            std::fprintf(stderr, "lumis live: %s: %s (%s)\n", what, toString(status), source->describe().c_str());
        return false;
    }
};

int runLive(const LiveArguments& a)
{
    if (!a.pano_device.empty() && !a.pano_video.empty())
        throw UsageError("give --pano-device or --pano-video, not both");
    if (!a.ar_device.empty() && !a.ar_video.empty())
        throw UsageError("give --ar-device or --ar-video, not both");
    const bool pano_is_device = !a.pano_device.empty(), ar_is_device = !a.ar_device.empty();
    const std::string pano_location = pano_is_device ? a.pano_device : a.pano_video;
    const std::string ar_location = ar_is_device ? a.ar_device : a.ar_video;
    const std::string& calibration = a.calibration;
    const std::string& intrinsics = a.intrinsics;
    const std::string& scene_path = a.scene_path;
    const std::string& render_out = a.render_out;
    FramePipelineOptions options = a.options;
    options.filter_lights = !a.no_filter;
    if (pano_location.empty() && ar_location.empty())
        throw UsageError("give a 360° stream (--pano-device or --pano-video)");
    if (!scene_path.empty() && a.uses_given)
        throw UsageError("--scene and --uses both say what to compute: give one");
    if (!render_out.empty() && scene_path.empty())
        throw UsageError("--render-out needs --scene");

    if (!calibration.empty())
        options.dual_fisheye = readDualFisheyeCalibration(calibration);
    if (!intrinsics.empty())
        options.ar_intrinsics = readCameraIntrinsics(intrinsics);
    const bool tracked = !ar_location.empty() && options.ar_intrinsics.has_value();

    PipelineDemand demand;
    std::string scene_frame, scene_panorama; // inputs the scene names
#ifdef LUMIS_HAVE_SCENE
    // The scene as a document (either file format); the live scene draws it and follows its
    // commands, so its demand is asked again every frame.
    std::unique_ptr<SceneDocument> document;
    std::unique_ptr<LiveArScene> scene;
    cv::Mat still_ar_frame;
#endif
    if (!scene_path.empty()) {
#ifdef LUMIS_HAVE_SCENE
        const char* materials = std::getenv("LUMIS_MATERIALS");
        document = std::make_unique<SceneDocument>(loadSceneDocument(scene_path, materials ? materials : LUMIS_MATERIALS_DIR));
        const SceneSettings& settings = document->settings();
        scene_frame = settings.frame.empty() ? std::string() : document->resolvePath(settings.frame);
        scene_panorama = settings.panorama.empty() ? std::string() : document->resolvePath(settings.panorama);
        applyEstimateSettings(settings.estimate, options);
        options.panorama_position = panoramaPositionOf(settings); // where pinned distances start
        scene = std::make_unique<LiveArScene>(*document, a.render_width, a.render_height);
        demand = scene->demand(tracked);
        if (ar_location.empty() && !scene_frame.empty())
            still_ar_frame = readLinearImage(scene_frame).rgb;
#else
        throw Error("--scene needs lumis built with its scene layer (LUMIS_BUILD_SCENE=ON)");
#endif
    } else if (a.uses_given) {
        demand = a.uses;
    } else {
        demand.lights = demand.ambient_sh = true;
    }
    if (demand.camera_pose && ar_location.empty())
        throw UsageError("computing the camera pose needs --ar-device or --ar-video");
    if (demand.camera_pose && !options.ar_intrinsics)
        throw UsageError("computing the camera pose needs --intrinsics");
    // What --render-out writes is checked before the first frame: a folder that can hold the
    // frames, and one that is not where an input image sequence is read from.
    OutputPlan inputs;
    if (!render_out.empty()) {
        std::error_code ec;
        std::filesystem::create_directories(render_out, ec);
        if (ec)
            throw Error("cannot create the --render-out folder '" + render_out + "': " + ec.message());
        checkWritableOutput((std::filesystem::path(render_out) / "frame_00000.png").string(), {}, "--render-out frame");
        for (const std::string& location : {pano_location, ar_location}) {
            const std::string folder = sequenceFolder(location);
            if (!folder.empty() && sameFile(folder, render_out))
                throw UsageError("--render-out '" + render_out + "' is the folder of the input image sequence '" + location +
                                 "': its frames could replace the input's; choose another folder");
        }
        for (const std::string& input : {pano_location, ar_location, calibration, intrinsics, scene_path})
            inputs.addInput(input, "the input");
        inputs.addInput(scene_frame, "the scene's camera frame");
        inputs.addInput(scene_panorama, "the scene's panorama");
    }

    FramePipeline pipeline(options);
    Stream pano, ar;
    // --*-device always means V4L2 (any path); --*-video is whatever the location names.
    const auto open = [&](const std::string& location, bool device) -> std::unique_ptr<FrameSource> {
        if (location.empty())
            return nullptr;
        if (device)
            return std::make_unique<V4l2Source>(location, a.device_options);
        return openFrameSource(location, a.device_options);
    };
    pano.source = open(pano_location, pano_is_device);
    ar.source = open(ar_location, ar_is_device);
    if (pano.source)
        std::fprintf(stderr, "lumis live: 360° %s\n", pano.source->describe().c_str());
    if (ar.source)
        std::fprintf(stderr, "lumis live: AR %s\n", ar.source->describe().c_str());

    const auto start = std::chrono::steady_clock::now();
    long long frames = 0;
    while (a.frames == 0 || frames < a.frames) {
        const bool have_pano = pano.next("360° camera");
        const bool have_ar = ar.next("AR camera");
        if (!have_pano && !have_ar) {
            if ((!pano.source || pano.ended) && (!ar.source || ar.ended))
                break;
            continue; // a live device timed out or is reconnecting: try again
        }
#ifdef LUMIS_HAVE_SCENE
        if (scene)
            demand = scene->demand(tracked); // it follows the document's materials
#endif
        const FrameOutputs& out = pipeline.process(have_pano ? &pano.frame : nullptr, have_ar ? &ar.frame : nullptr, demand);
        if (!a.quiet)
            std::printf("%s\n", dumpFiniteJson(frameJson(out), -1, "lumis live frame " + std::to_string(out.frame_index)).c_str());
#ifdef LUMIS_HAVE_SCENE
        if (scene) {
            scene->apply(out);
            if (!render_out.empty()) {
                const cv::Mat& camera = out.ar_frame ? *out.ar_frame : still_ar_frame;
                if (!camera.empty()) {
                    const ArFrame composite = scene->render(camera);
                    char name[32];
                    std::snprintf(name, sizeof name, "frame_%05lld.png", out.frame_index);
                    const std::string file = (std::filesystem::path(render_out) / name).string();
                    OutputPlan frame_plan = inputs;
                    frame_plan.addOutput(file, "the frame");
                    frame_plan.checkCollisions();
                    writeLinearImage(file, composite.composite);
                }
            }
        }
#endif
        ++frames;
    }
    const double wall_ms = msSince(start);
    std::fflush(stdout);
    if (a.stats)
        printStageTable(pipeline, wall_ms);
    return 0;
}

} // namespace

RunCommand declareLive(CommandOptions& o)
{
    auto a = std::make_shared<LiveArguments>();
    FramePipelineOptions& options = a->options;
    o.group("streams (a 360° one is needed)");
    o.text("--pano-device", a->pano_device, "DEV", "360° camera (V4L2, e.g. /dev/video0)");
    o.text("--pano-video", a->pano_video, "FILE",
           "360° recording: a video, an image sequence (dir or pattern with %d)\nor an image");
    o.text("--dual-fisheye", a->calibration, "CALIB", "the 360° stream is two fisheye images: stitch with this calibration (YAML/JSON)");
    o.text("--ar-device", a->ar_device, "DEV", "the AR camera (V4L2)");
    o.text("--ar-video", a->ar_video, "FILE", "the AR camera's recording");
    o.text("--intrinsics", a->intrinsics, "FILE", "the AR camera's OpenCV calibration (needed for its pose)");
    o.value("--marker-length", "M", "printed ArUco marker side in metres (default 0.15)",
            readPositive(options.marker.marker_length_m, "length in metres"));
    o.value("--marker-id", "N", "the marker to track (default any)", readWhole(options.marker.marker_id, 0, 1000000000, "needs a marker number"));
    o.value("--size", "WxH", "device capture size; " + frameSizeLimit(), readFrameSize(a->device_options.width, a->device_options.height));
    o.value("--rate", "HZ", "device frame rate", readPositive(a->device_options.rate_hz, "frame rate"));
    o.group("what is computed");
    o.text("--scene", a->scene_path, "SCENE.json", "the scene (a lumis_scene document or an AR scene file): its materials\ndecide what is computed (scene layer)");
    o.value("--uses", "LIST",
            "without a scene: what to compute, from lights,ambient_sh,environment,\nglossy_environment,pose or 'all' "
            "(default lights,ambient_sh)",
            [&args = *a](const std::string& text) -> std::string {
                args.uses = {};
                if (!parseUses(text, args.uses))
                    return "needs a list of lights, ambient_sh, environment, glossy_environment, pose or all";
                args.uses_given = true;
                return {};
            });
    o.value("--every", "STAGE=N", "run a stage every N frames (e.g. --every cube_map=4; repeatable)",
            [&options](const std::string& text) -> std::string {
                Stage stage{};
                int n = 0;
                const auto eq = text.find('=');
                if (eq == std::string::npos || !stageFromName(text.substr(0, eq), stage) || !parseWholeNumber(text.substr(eq + 1), n) || n < 1)
                    return "needs STAGE=N with a stage name from the table and N ≥ 1";
                options.interval[static_cast<std::size_t>(stage)] = n;
                return {};
            },
            Given::Repeatable);
    o.value("--change-threshold", "MEAN,PEAK",
            "keep lights/SH/cube while the 360° frame changed by less\n(default 0.01,0.25; 0,0 = always recompute)",
            [&options](const std::string& text) -> std::string {
                const auto comma = text.find(',');
                double mean = 0.0, peak = 0.0;
                if (comma == std::string::npos || !parseNumber(text.substr(0, comma), mean) || !parseNumber(text.substr(comma + 1), peak) ||
                    !(mean >= 0.0) || !(peak >= 0.0))
                    return "needs MEAN,PEAK (numbers ≥ 0)";
                options.change_mean_threshold = mean;
                options.change_peak_threshold = peak;
                return {};
            });
    o.flag("--no-filter", a->no_filter, "report raw detections (no ids, smoothing or hysteresis)");
    o.value("--frames", "N", "stop after N frames (default: until the stream ends)", readWhole(a->frames, 1, 1000000000, "needs a count ≥ 1"));
    o.group("output");
    o.text("--render-out", a->render_out, "DIR",
           "with --scene: write each frame's composite as DIR/frame_NNNNN.png\n(each replaced atomically; never over an input)");
    o.value("--render-size", "WxH",
            "composite size (default: the scene camera's); " + frameSizeLimit(),
            readFrameSize(a->render_width, a->render_height));
    o.flag("--stats", a->stats, "print the stage table (runs, skips, mean, p95) to stderr at the end");
    o.flag("--quiet", a->quiet, "no per-frame JSON lines");
    o.notes("one JSON line per frame on stdout (docs/live.md); the lights in the schema of docs/lights.md");
    return [a] { return runLive(*a); };
}

} // namespace lumis::cli
