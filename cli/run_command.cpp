// `lumis run SCENE [--frames N] [--dt S] [--pano-video PATH] [--render-out DIR]`: runs a scene's
// behaviours headless, frame by frame (docs/scripting.md). The light estimate comes from the live
// pipeline on --pano-video, or is one still estimate of the scene's panorama; the planes are the
// scene's floor (its catcher) and those of its real-scene mesh. The script log goes to stdout
// (print, log.info) and stderr (warnings, errors with their traceback); with --render-out every
// frame is rendered over the scene's camera frame and written as frame_NNNNN.png. Exit code 1
// when a script failed (the run still goes to its end: a failing behaviour is paused).
#include "command.hpp"
#include "elapsed.hpp"
#include "outputs.hpp"

#include <lumis/core/capture/file_sources.hpp>
#include <lumis/core/capture/frame_source.hpp>
#include <lumis/core/error.hpp>
#include <lumis/core/image/image_io.hpp>
#include <lumis/core/io/file_io.hpp>
#include <lumis/core/pipeline/frame_pipeline.hpp>
#include <lumis/lua/behaviour_host.hpp>
#include <lumis/lua/behaviour_scene.hpp>
#include <lumis/scene/document/document_file.hpp>
#include <lumis/scene/live/live_ar_scene.hpp>
#include <lumis/scene/live/still_frame.hpp>

#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>

namespace lumis::cli {
namespace {

struct RunArguments {
    std::string scene_path, pano_video, render_out;
    int frames = 0; // 0: the video's length with --pano-video, else kStillFrames
    double dt = 1.0 / 30.0;
    int render_width = 0, render_height = 0;
    bool quiet = false;
};

constexpr int kStillFrames = 30;

void printEntry(const BehaviourLogEntry& e, bool quiet)
{
    if (e.level == BehaviourLogLevel::Info) {
        if (!quiet)
            std::printf("%s\n", e.describe().c_str());
        return;
    }
    std::fprintf(stderr, "%s\n", e.describe().c_str());
    if (!e.traceback.empty())
        std::fprintf(stderr, "%s\n", e.traceback.c_str());
}

// The AR camera frame as the still pipeline takes it: linear float at the camera's size.
Frame arFrameOf(const cv::Mat& linear, const PinholeCamera& camera)
{
    Frame ar;
    ar.format = PixelFormat::RgbFloat;
    if (linear.cols != camera.width || linear.rows != camera.height)
        cv::resize(linear, ar.data, cv::Size(camera.width, camera.height), 0, 0, cv::INTER_AREA);
    else
        ar.data = linear;
    ar.width = ar.data.cols;
    ar.height = ar.data.rows;
    return ar;
}

int runRun(const RunArguments& a)
{
    if ((a.render_width > 0 || a.render_height > 0) && a.render_out.empty())
        throw UsageError("--render-size needs --render-out");
    const char* materials = std::getenv("LUMIS_MATERIALS");
    SceneDocument document = loadSceneDocument(a.scene_path, materials ? materials : LUMIS_MATERIALS_DIR);
    const SceneSettings& settings = document.settings();
    const std::string scene_frame = settings.frame.empty() ? std::string() : document.resolvePath(settings.frame);
    const std::string scene_panorama = settings.panorama.empty() ? std::string() : document.resolvePath(settings.panorama);
    if (a.pano_video.empty() && scene_panorama.empty())
        std::fprintf(stderr,
                     "lumis run: %s names no panorama and no --pano-video was given: the scripts see no light estimate\n",
                     a.scene_path.c_str());

    // The frames written are checked before the first one: a folder that can hold them, and no
    // frame that would replace an input.
    OutputPlan inputs;
    std::unique_ptr<LiveArScene> scene;
    cv::Mat camera_frame;
    if (!a.render_out.empty()) {
        if (scene_frame.empty())
            throw Error(a.scene_path +
                        ": --render-out draws over the scene's camera frame, and the scene names none (settings.frame)");
        std::error_code ec;
        std::filesystem::create_directories(a.render_out, ec);
        if (ec)
            throw Error("cannot create the --render-out folder '" + a.render_out + "': " + ec.message());
        checkWritableOutput((std::filesystem::path(a.render_out) / "frame_00000.png").string(), {}, "--render-out frame");
        inputs.addInput(a.scene_path, "the input scene");
        inputs.addInput(scene_frame, "the scene's camera frame");
        inputs.addInput(scene_panorama, "the scene's panorama");
        inputs.addInput(a.pano_video, "the --pano-video");
        camera_frame = readLinearImage(scene_frame).rgb;
        scene = std::make_unique<LiveArScene>(document, a.render_width, a.render_height);
    }

    BehaviourHost host(document);
    host.setLogSink([quiet = a.quiet](const BehaviourLogEntry& e) { printEntry(e, quiet); });
    const std::optional<Mesh> mesh = readSceneMesh(document);
    host.setPlanes(scenePlanes(document, mesh ? &*mesh : nullptr));
    if (mesh)
        host.setRealMesh(*mesh);

    // The estimate: the live pipeline on the video, or one still run on the scene's panorama.
    const bool live = !a.pano_video.empty();
    FramePipelineOptions options = live ? FramePipelineOptions{} : FramePipelineOptions::stillFrame(settings.camera);
    if (live && settings.camera.fx > 0.0)
        options.registered_camera = settings.camera; // local samples of a rendered frame are cut with it
    applyEstimateSettings(settings.estimate, options);
    // Lights get positions: a pinned distance from where the 360° camera stood, the others where
    // their rays meet the real geometry the scripts see (the catcher floor is not a ceiling).
    options.panorama_position = panoramaPositionOf(settings);
    for (const TrackedPlane& plane : scenePlanes(document, mesh ? &*mesh : nullptr))
        options.real_planes.push_back(plane.plane);
    if (mesh)
        options.real_mesh = std::make_shared<const Mesh>(*mesh);
    FramePipeline pipeline(options);
    std::unique_ptr<FrameSource> video = live ? openFrameSource(a.pano_video) : nullptr;
    if (video)
        std::fprintf(stderr, "lumis run: 360° %s\n", video->describe().c_str());
    Frame panorama;
    const Frame ar = scene ? arFrameOf(camera_frame, settings.camera) : Frame{};
    const auto demand = [&] {
        PipelineDemand d = scene ? scene->demand(false) : PipelineDemand{};
        d.lights = d.ambient_sh = true; // what the scripts read
        return d;
    };
    if (!live && !scene_panorama.empty()) {
        panorama = readImageFrame(scene_panorama);
        const FrameOutputs& out = pipeline.process(&panorama, scene ? &ar : nullptr, demand());
        host.setEstimate(out.estimate);
        if (scene)
            scene->apply(out);
    }

    // A still image as --pano-video repeats for ever: it runs as many frames as a still estimate.
    const bool endless = live && isImageFile(a.pano_video);
    const int frames = a.frames > 0 ? a.frames : live && !endless ? std::numeric_limits<int>::max() : kStillFrames;
    const auto start = std::chrono::steady_clock::now();
    long long callbacks = 0;
    double lua_ms = 0.0;
    int ran = 0;
    bool video_ended = false;
    for (; ran < frames; ++ran) {
        if (video && !video_ended) {
            const ReadStatus status = video->read(panorama, 2000);
            if (status == ReadStatus::EndOfStream) {
                video_ended = true;
                if (a.frames == 0)
                    break; // no --frames: the video's length
            } else if (status == ReadStatus::Ok) {
                const FrameOutputs& out = pipeline.process(&panorama, scene ? &ar : nullptr, demand());
                host.setEstimate(out.estimate);
                if (scene)
                    scene->apply(out);
            }
        }
        const BehaviourFrameStats stats = host.update(a.dt);
        callbacks += stats.callbacks;
        lua_ms += stats.lua_ms;
        if (scene) {
            const ArFrame composite = scene->render(camera_frame);
            char name[32];
            std::snprintf(name, sizeof name, "frame_%05d.png", ran);
            const std::string file = (std::filesystem::path(a.render_out) / name).string();
            OutputPlan frame_plan = inputs;
            frame_plan.addOutput(file, "the frame");
            frame_plan.checkCollisions();
            writeLinearImage(file, composite.composite);
        }
    }
    std::fflush(stdout);
    const BehaviourFrameStats& last = host.lastStats();
    const std::size_t errors = host.errors().size();
    std::fprintf(stderr,
                 "lumis run: %d frames of %.4g s in %.0f ms: %d behaviours (%d paused), %lld callbacks, %.3f ms in Lua "
                 "(%.3f ms per frame), %zu errors\n",
                 ran, a.dt, msSince(start), last.instances, last.paused, callbacks, lua_ms,
                 ran > 0 ? lua_ms / ran : 0.0, errors);
    if (errors > 0) {
        std::fprintf(stderr, "lumis run: %zu script error%s (above)\n", errors, errors == 1 ? "" : "s");
        return 1;
    }
    return 0;
}

} // namespace

RunCommand declareRun(CommandOptions& o)
{
    auto a = std::make_shared<RunArguments>();
    o.positional("SCENE", a->scene_path, "the scene file (format 1, or an AR scene file)");
    o.value("--frames", "N", "frames to run (default: the --pano-video's length, else " + std::to_string(kStillFrames) + ")",
            readWhole(a->frames, 1, 1000000000, "needs a whole number of frames >= 1"));
    o.value("--dt", "S", "seconds between frames, the dt every on_update gets (default 1/30)",
            readPositive(a->dt, "time step in seconds"));
    o.text("--pano-video", a->pano_video, "PATH",
           "run the live pipeline on this 360° recording (a video, an image sequence or an image)\n"
           "instead of one still estimate of the scene's panorama");
    o.group("rendering");
    o.text("--render-out", a->render_out, "DIR", "render each frame over the scene's camera frame: DIR/frame_NNNNN.png");
    o.value("--render-size", "WxH", "render size (default the scene camera's); " + frameSizeLimit(),
            readFrameSize(a->render_width, a->render_height));
    o.group("output");
    o.flag("--quiet", a->quiet, "leave the scripts' print and log.info lines out (warnings and errors still go to stderr)");
    o.notes("The scripts' log: print and log.info on stdout, warnings and errors (file:line, traceback) on stderr; a summary\n"
            "on stderr at the end. A failing script is paused and the run goes on; the exit code is then 1.");
    return [a] { return runRun(*a); };
}

} // namespace lumis::cli
