#include <lumis/core/pipeline/frame_pipeline.hpp>

#include <lumis/core/capture/detail/frame_decode.hpp>
#include <lumis/core/environment/spherical_harmonics.hpp>
#include <lumis/core/error.hpp>

#include <glm/geometric.hpp>

#include <chrono>
#include <cmath>
#include <limits>
#include <string>

namespace lumis {
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point start)
{
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

} // namespace

struct FramePipeline::Due {
    bool lights = false;      // detection (and the ambient SH with it)
    bool sh_full = false;     // SH of the whole map (no direct lights consumed)
    bool cube = false;
    bool prefilter = false;
    bool decode_ar = false;
    bool tracking = false;
    bool local = false;
    bool panoramaNeeded() const { return lights || sh_full || cube; }
};

LightDetectionOptions FramePipelineOptions::liveDetectionOptions()
{
    LightDetectionOptions o;
    o.working_width = 256; // 0.006° worst error at a third of the 1024 cost (docs/lights.md)
    return o;
}

FramePipelineOptions FramePipelineOptions::stillFrame(const PinholeCamera& camera)
{
    FramePipelineOptions o;
    o.detection = LightDetectionOptions{};
    o.filter_lights = false;
    o.registered_camera = camera;
    return o;
}

CubeMapUpdateOptions FramePipelineOptions::liveCubeMapOptions()
{
    CubeMapUpdateOptions o;
    o.size = 128;
    return o;
}

std::array<int, kStageCount> FramePipelineOptions::filledIntervals(int every)
{
    std::array<int, kStageCount> a{};
    a.fill(every);
    return a;
}

FramePipeline::FramePipeline(FramePipelineOptions options)
    : options_(std::move(options)), light_tracker_(options_.light_filter), cube_updater_(options_.cube_map),
      local_sampler_(options_.local_samples)
{
    validate(options_.detection);
    for (std::size_t k = 0; k < options_.light_pins.size(); ++k)
        validate(options_.light_pins[k], "frame pipeline: light_pins[" + std::to_string(k) + "]");
    validate(options_.light_placement);
    for (int axis = 0; axis < 3; ++axis)
        if (!std::isfinite(options_.panorama_position[axis]))
            throw Error("frame pipeline: panorama_position must be finite, not " +
                        std::to_string(options_.panorama_position[axis]) + " on axis " + "xyz"[axis]);
    for (std::size_t s = 0; s < kStageCount; ++s)
        if (options_.interval[s] < 1)
            throw Error(std::string("frame pipeline: the interval of stage '") + toString(static_cast<Stage>(s)) +
                        "' must be at least 1 frame, not " + std::to_string(options_.interval[s]));
    if (options_.change_mean_threshold < 0.0 || options_.change_peak_threshold < 0.0 || options_.max_unchanged_frames < 0)
        throw Error("frame pipeline: the change thresholds and max_unchanged_frames must not be negative");
    const int size = options_.cube_map.size;
    if (size < 1 || (size & (size - 1)) != 0 || size < (1 << (options_.prefilter.levels - 1)))
        throw Error("frame pipeline: the cube map size " + std::to_string(size) + " must be a power of two of at least 2^(levels − 1) = " +
                    std::to_string(1 << (options_.prefilter.levels - 1)) + " for the prefilter");
    if (options_.cube_map.format != CubeMapFormat::Float)
        throw Error("frame pipeline: the cube map must be float (the prefilter and the probes read linear radiance)");
    if (options_.dual_fisheye)
        stitcher_ = std::make_unique<DualFisheyeStitcher>(*options_.dual_fisheye, options_.stitched_width);
    last_run_.fill(std::numeric_limits<long long>::min() / 2);
    out_.estimate.state = EstimateState::NotReady; // no 360° frame yet
}

FramePipeline::~FramePipeline() = default;

void FramePipeline::resetStats()
{
    for (StageTimer& t : timers_)
        t.reset();
}

bool FramePipeline::intervalDue(Stage stage) const
{
    const std::size_t s = static_cast<std::size_t>(stage);
    return frames_ - last_run_[s] >= options_.interval[s];
}

// Whether a consumer may keep its last result: the frame changed by less than the thresholds
// since its reference, and it has not kept it for max_unchanged_frames frames already.
bool FramePipeline::unchanged(const std::vector<float>& reference, int& unchanged_frames) const
{
    const bool off = options_.change_mean_threshold <= 0.0 && options_.change_peak_threshold <= 0.0;
    if (!off && unchanged_frames < options_.max_unchanged_frames &&
        !change_meter_.compare(reference).exceeds(options_.change_mean_threshold, options_.change_peak_threshold)) {
        ++unchanged_frames;
        return true;
    }
    unchanged_frames = 0;
    return false;
}

void FramePipeline::recordRun(Stage stage, double ms)
{
    const std::size_t s = static_cast<std::size_t>(stage);
    last_run_[s] = frames_;
    timers_[s].recordRun(ms);
    out_.stage_ms[s] = ms;
}

FramePipeline::Due FramePipeline::schedule(const PipelineDemand& demand, bool have_pano, bool have_ar)
{
    Due due;
    // A stage the demand needs is due when its interval allows; otherwise the skip is counted.
    auto dueBy = [&](Stage stage, bool needed, bool input) {
        if (!needed || !input)
            return false;
        if (intervalDue(stage))
            return true;
        timer(stage).recordSkipInterval();
        return false;
    };
    due.lights = dueBy(Stage::Lights, demand.lights, have_pano);
    due.sh_full = dueBy(Stage::AmbientSh, demand.ambient_sh && !demand.lights, have_pano);
    const bool cube_needed = demand.environment || demand.glossy_environment;
    due.cube = dueBy(Stage::CubeMap, cube_needed, have_pano);
    due.prefilter = dueBy(Stage::Prefilter, demand.glossy_environment, have_pano);
    const bool local_needed = !demand.local_samples.empty();
    due.local = dueBy(Stage::LocalSamples, local_needed, have_ar);
    due.tracking = dueBy(Stage::Tracking, (demand.camera_pose || local_needed) && !options_.registered_camera, have_ar);
    due.decode_ar = have_ar && (demand.ar_frame || due.tracking || due.local);
    return due;
}

const FrameOutputs& FramePipeline::process(const Frame* panorama_frame, const Frame* ar_frame, const PipelineDemand& demand)
{
    out_.frame_index = frames_;
    out_.panorama = nullptr;
    out_.ar_frame = nullptr;
    out_.lights_updated = out_.sh_updated = out_.prefiltered_updated = false;
    out_.cube_faces_rebuilt = 0;
    out_.stage_ms.fill(-1.0);

    Due due = schedule(demand, panorama_frame != nullptr, ar_frame != nullptr);
    if (panorama_frame) {
        out_.timestamp_s = panorama_frame->timestamp_s;
        if (preparePanorama(*panorama_frame, due))
            runPanoramaStages(due);
        runPrefilter(due);
    }
    if (out_.lights_updated) {
        out_.estimate.timestamp_s = out_.timestamp_s; // the capture time of the frame it stands for
        // Once per new estimate (a kept one has them already): the filter tracks the detector's
        // lights, and the user's word stands over both.
        applyLightPins(out_.estimate, options_.light_pins, options_.panorama_position);
        // Then the real geometry gives the others a position (a pinned distance wins).
        if (!options_.real_planes.empty() || options_.real_mesh)
            placeLights(out_.estimate, options_.panorama_position, options_.real_planes, options_.real_mesh.get(),
                        options_.light_placement);
    }
    if (!cube_.empty())
        out_.cube_map = &cube_;
    if (ar_frame) {
        if (!panorama_frame)
            out_.timestamp_s = ar_frame->timestamp_s;
        runArStages(*ar_frame, demand, due);
    }
    ++frames_;
    return out_;
}

bool FramePipeline::preparePanorama(const Frame& frame, Due& due)
{
    if (!due.panoramaNeeded())
        return false;
    auto start = Clock::now();
    const bool compressed = frame.format == PixelFormat::Yuyv || frame.format == PixelFormat::Mjpeg;
    if (compressed)
        decodeToRgb8(frame, pano_pixels_);
    else
        pano_pixels_ = frame.data;

    // Change detection on the frame as captured: a skip costs neither linearising nor stitching.
    change_meter_.measure(pano_pixels_);
    if (due.lights && unchanged(lights_reference_, lights_unchanged_)) {
        due.lights = false;
        timer(Stage::Lights).recordSkipUnchanged();
        timer(Stage::AmbientSh).recordSkipUnchanged();
        // The same room: its last detections stand for this frame, so the light filter's
        // hysteresis keeps counting (a static room's lights are confirmed on time).
        if (options_.filter_lights && has_detection_)
            filterLights(last_detection_);
    }
    if (due.sh_full && unchanged(sh_reference_, sh_unchanged_)) {
        due.sh_full = false;
        timer(Stage::AmbientSh).recordSkipUnchanged();
    }
    if (due.cube && unchanged(cube_reference_, cube_unchanged_)) {
        due.cube = false;
        timer(Stage::CubeMap).recordSkipUnchanged();
    }
    if (!due.panoramaNeeded()) {
        if (compressed)
            recordRun(Stage::DecodePanorama, msSince(start));
        return false;
    }

    const bool float_input = pano_pixels_.type() == CV_32FC3;
    Frame pixels;
    pixels.data = pano_pixels_;
    pixels.format = float_input ? PixelFormat::RgbFloat : PixelFormat::Rgb8;
    pixels.width = pano_pixels_.cols;
    pixels.height = pano_pixels_.rows;
    decodeToLinear(pixels, pano_linear_);
    recordRun(Stage::DecodePanorama, msSince(start));

    const float clip = float_input ? std::numeric_limits<float>::infinity() : 1.0f;
    const std::string source = "360° frame " + std::to_string(frame.sequence);
    if (stitcher_) {
        start = Clock::now();
        cv::Mat stitched = panorama_.rgb; // reuse the buffer of the last frame
        stitcher_->stitch(pano_linear_, stitched);
        recordRun(Stage::Stitch, msSince(start));
        panorama_ = makePanorama(stitched, source, clip);
    } else {
        panorama_ = makePanorama(pano_linear_, source, clip);
    }
    out_.panorama = &panorama_;
    return true;
}

void FramePipeline::runPanoramaStages(Due& due)
{
    if (due.lights) {
        auto start = Clock::now();
        last_detection_ = detector_.detect(panorama_, options_.detection);
        has_detection_ = true;
        if (options_.filter_lights) {
            filterLights(last_detection_);
        } else {
            out_.estimate = last_detection_; // untracked: every id stays 0
            out_.estimate.state = EstimateState::Ok;
            out_.lights_updated = true;
        }
        lights_reference_ = change_meter_.cells();
        recordRun(Stage::Lights, msSince(start));

        // The ambient SH comes with detection (its projection is part of the detection's time).
        out_.sh_updated = true;
        recordRun(Stage::AmbientSh, 0.0);
    }
    if (due.sh_full) {
        const auto start = Clock::now();
        out_.estimate.sh = projectToSh(panorama_.rgb, ShProjectionOptions{256});
        out_.estimate.ambient_sh = out_.estimate.sh; // no direct lights: the whole map is ambient
        out_.sh_updated = true;
        sh_reference_ = change_meter_.cells();
        recordRun(Stage::AmbientSh, msSince(start));
    }
    if (due.cube) {
        const auto start = Clock::now();
        const CubeMapUpdate update = cube_updater_.update(panorama_, cube_);
        cube_reference_ = change_meter_.cells();
        out_.cube_faces_rebuilt = update.facesRebuilt();
        cube_changed_since_prefilter_ = cube_changed_since_prefilter_ || out_.cube_faces_rebuilt > 0;
        recordRun(Stage::CubeMap, msSince(start));
    }
}

void FramePipeline::filterLights(const LightEstimate& detections)
{
    const std::vector<TrackedLight>& tracks = light_tracker_.update(detections, frames_);
    ++filter_updates_;
    const std::vector<Light>& reported = light_tracker_.reportedLights();
    // Ready once a light was confirmed, or once the filter has had enough updates to confirm one
    // (a room without lights is then known to have none).
    filter_ready_ = filter_ready_ || !reported.empty() || filter_updates_ >= options_.light_filter.confirm_frames;
    // Copy-assigned into the last frame's buffers: no allocation once they have grown.
    out_.estimate = detections;
    out_.lights_updated = true;
    if (filter_ready_) {
        out_.estimate.lights = reported;
        out_.estimate.state = EstimateState::Ok;
        return;
    }
    // Not ready: the raw detections, so the first frames are lit, each with the id of the track
    // it started (the id it keeps once confirmed); 0 for one the filter skipped as invalid.
    out_.estimate.state = EstimateState::NotReady;
    for (std::size_t k = 0; k < out_.estimate.lights.size(); ++k) {
        const glm::dvec3 d = out_.estimate.lights[k].direction;
        const double length = glm::length(d);
        if (!(length > 0.0) || !std::isfinite(length))
            continue;
        for (const TrackedLight& t : tracks)
            if (t.last_seen_frame == frames_ && t.frames_missed == 0 && glm::dot(t.measured_direction, d / length) > 1.0 - 1e-12) {
                out_.estimate.lights[k].id = t.light.id;
                break;
            }
    }
}

// The prefilter follows the cube: it runs when the cube changed since its last run, whether or
// not the cube was rebuilt this frame.
void FramePipeline::runPrefilter(const Due& due)
{
    if (due.prefilter) {
        if (cube_.empty() || (!cube_changed_since_prefilter_ && !prefiltered_.levels.empty())) {
            timer(Stage::Prefilter).recordSkipUnchanged();
        } else {
            const auto start = Clock::now();
            prefilter_.build(cube_, options_.prefilter, prefiltered_);
            cube_changed_since_prefilter_ = false;
            out_.prefiltered_updated = true;
            recordRun(Stage::Prefilter, msSince(start));
        }
    }
    if (!prefiltered_.levels.empty())
        out_.prefiltered = &prefiltered_;
}

void FramePipeline::runArStages(const Frame& frame, const PipelineDemand& demand, Due& due)
{
    if (!due.decode_ar)
        return;
    auto start = Clock::now();
    decodeToRgb8(frame, ar_rgb8_);
    recordRun(Stage::DecodeAr, msSince(start));
    out_.ar_frame = &ar_rgb8_;

    if (due.tracking) {
        if (!options_.ar_intrinsics)
            throw Error("frame pipeline: the scene needs the AR camera's pose (a registered camera or local samples) "
                        "but no camera intrinsics were given");
        start = Clock::now();
        if (!marker_tracker_ || marker_tracker_->intrinsics().width != ar_rgb8_.cols ||
            marker_tracker_->intrinsics().height != ar_rgb8_.rows)
            marker_tracker_ = std::make_unique<MarkerTracker>(options_.ar_intrinsics->scaledTo(ar_rgb8_.cols, ar_rgb8_.rows),
                                                              options_.marker);
        out_.tracking = marker_tracker_->update(ar_rgb8_, frame.timestamp_s);
        recordRun(Stage::Tracking, msSince(start));
    }
    if (due.local) {
        start = Clock::now();
        out_.local_samples.clear();
        const PinholeCamera* camera = options_.registered_camera ? &*options_.registered_camera
                                      : out_.tracking && out_.tracking->state != TrackingState::NeverSeen ? &out_.tracking->camera
                                                                                                          : nullptr;
        const cv::Mat* pixels = &ar_rgb8_;
        if (frame.format == PixelFormat::RgbFloat) {
            decodeToLinear(frame, ar_linear_);
            pixels = &ar_linear_;
        }
        if (camera) {
            for (const LocalSampleRequest& request : demand.local_samples) {
                const LocalSample* sample = local_sampler_.update(request.object_id, frames_, *pixels, *camera, request.bounds);
                if (sample)
                    out_.local_samples[request.object_id] = sample;
            }
        }
        recordRun(Stage::LocalSamples, msSince(start));
    }
}

} // namespace lumis
