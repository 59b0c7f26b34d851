#pragma once
// The live per-frame estimator (docs/live.md). Each call takes the newest 360° frame and AR
// frame and runs only the stages whose outputs the scene's declared demand depends on, each at
// its own interval, skipping work when its input barely changed. Buffers are reused between
// frames; every stage's cost and its runs and skips are counted.
#include <lumis/core/capture/dual_fisheye.hpp>
#include <lumis/core/capture/frame_source.hpp>
#include <lumis/core/environment/cube_map_updater.hpp>
#include <lumis/core/environment/local_sample.hpp>
#include <lumis/core/environment/specular_prefilter.hpp>
#include <lumis/core/lights/detect_incident_lights.hpp>
#include <lumis/core/pipeline/frame_change.hpp>
#include <lumis/core/pipeline/light_placement.hpp>
#include <lumis/core/lights/light_pins.hpp>
#include <lumis/core/lights/light_tracker.hpp>
#include <lumis/core/pipeline/pipeline_demand.hpp>
#include <lumis/core/pipeline/stage_stats.hpp>
#include <lumis/core/tracking/camera_intrinsics.hpp>
#include <lumis/core/tracking/marker_tracker.hpp>

#include <glm/vec3.hpp>

#include <array>
#include <map>
#include <memory>
#include <optional>

namespace lumis {

struct FramePipelineOptions {
    LightDetectionOptions detection = liveDetectionOptions();
    bool filter_lights = true;          // temporal filter: stable ids, smoothing, hysteresis
    LightTrackerOptions light_filter;
    // The user's lights over the detector's (light_pins.hpp), applied after the filter to every
    // estimate reported; each is checked by the constructor.
    std::vector<LightPin> light_pins;
    // Where the 360° camera stands (world, metres): a pin's distance places its light at
    // panorama_position + distance · direction (docs/lights.md, "Positions"). Finite.
    glm::dvec3 panorama_position{0.0};
    // The real scene's geometry, for the lights no pin gives a distance (light_placement.hpp):
    // each one's ray from panorama_position is cast, after the pins, against these planes (the
    // roles of light_placement.plane_roles, inside their polygon) and this mesh, and the nearest
    // plausible hit places it. With neither, only pinned lights have a position.
    std::vector<Plane> real_planes;
    std::shared_ptr<const Mesh> real_mesh;
    LightPlacementOptions light_placement; // checked by the constructor
    CubeMapUpdateOptions cube_map = liveCubeMapOptions(); // 128² faces, changed faces only
    SpecularPrefilterOptions prefilter;
    LocalSamplerOptions local_samples;
    // A 360° camera that streams two fisheye images (e.g. RICOH THETA S), stitched to this width.
    std::optional<DualFisheyeCalibration> dual_fisheye;
    int stitched_width = 2048;
    // The AR camera: needed when the demand asks for its pose or for local samples.
    std::optional<CameraIntrinsics> ar_intrinsics;
    MarkerTrackerOptions marker;
    // An AR camera whose pose is known and fixed (a still frame, a calibrated rig): local samples
    // are cut with it and no marker is tracked. AR frames must then have its size.
    std::optional<PinholeCamera> registered_camera;
    // Run a stage at most every N frames (1 = every frame). Indexed by Stage.
    std::array<int, kStageCount> interval = filledIntervals(1);
    // Light detection, the full-map SH and the cube map keep their last result while the 360°
    // frame changed by less than these since their last run (frame_change.hpp), for at most
    // `max_unchanged_frames` frames in a row. Both 0 turns change detection off.
    double change_mean_threshold = 0.01; // mean relative change of the cells (exposure, dimming)
    double change_peak_threshold = 0.25; // largest relative change of one cell (a lamp on/off/moving)
    int max_unchanged_frames = 30;

    static LightDetectionOptions liveDetectionOptions(); // working width 256 (docs/lights.md)
    // One still frame (lumis render): full-resolution detection, no light filter (a single frame
    // has nothing to filter), and the AR camera registered where the scene file puts it.
    static FramePipelineOptions stillFrame(const PinholeCamera& camera);
    // 128² faces: their prefiltered chain costs half of 256²'s (docs/live.md).
    static CubeMapUpdateOptions liveCubeMapOptions();
    static std::array<int, kStageCount> filledIntervals(int every);
};

// What one frame produced. Pointers stay valid until the next process() call; an output whose
// stage did not run this frame holds its last value, with its `*_updated` flag false.
struct FrameOutputs {
    long long frame_index = -1;
    double timestamp_s = 0.0;
    const Panorama* panorama = nullptr;  // the linear 360° map, when it was decoded this frame
    // The light estimate: filtered when the filter is on (strongest first, each light with its
    // tracker id); on a frame kept as unchanged the filter runs on the last detections, so
    // lights_updated can be true then. estimate.state: NotReady before the first 360° frame and
    // while the filter has confirmed no light yet and had fewer than confirm_frames updates: the
    // lights are then the raw detections (the first frames are lit), each with the id its track
    // keeps once confirmed (0 for one the filter skipped as invalid); Ok after.
    // estimate.timestamp_s: the capture time of the frame it was last updated for.
    // estimate.ambient_sh is the one ambient SH the scene adds: the map without its lights when
    // the lights are computed, else the whole map's (then equal to estimate.sh); sh_updated says
    // when it changed.
    LightEstimate estimate;
    bool lights_updated = false;
    bool sh_updated = false;
    const CubeMap* cube_map = nullptr;
    int cube_faces_rebuilt = 0;
    const PrefilteredCubeMap* prefiltered = nullptr;
    bool prefiltered_updated = false;
    const cv::Mat* ar_frame = nullptr;   // CV_8UC3 sRGB RGB, when decoded this frame (local samples
                                         // of a float AR frame are cut from its linear pixels)
    std::optional<TrackingResult> tracking;
    std::map<int, const LocalSample*> local_samples; // objects in view (sample maybe from earlier)
    std::array<double, kStageCount> stage_ms{};      // this frame's time per stage, −1 = did not run
};

class FramePipeline {
public:
    // Throws lumis::Error for inconsistent options (a non-positive interval, a cube size the
    // prefilter cannot use, a light pin out of range, placement limits out of order).
    explicit FramePipeline(FramePipelineOptions options = {});
    ~FramePipeline();
    FramePipeline(const FramePipeline&) = delete;
    FramePipeline& operator=(const FramePipeline&) = delete;

    // Runs one frame. Either frame may be null (no new frame from that camera). Throws
    // lumis::Error for frames that cannot be decoded and when the demand needs the AR pose but
    // no intrinsics were given.
    const FrameOutputs& process(const Frame* panorama_frame, const Frame* ar_frame, const PipelineDemand& demand);

    StageStats stats(Stage stage) const { return timers_[static_cast<std::size_t>(stage)].stats(); }
    long long framesProcessed() const { return frames_; }
    void resetStats();
    const FramePipelineOptions& options() const { return options_; }

private:
    struct Due;
    Due schedule(const PipelineDemand& demand, bool have_pano, bool have_ar);
    bool preparePanorama(const Frame& frame, Due& due);
    void runPanoramaStages(Due& due);
    void runPrefilter(const Due& due);
    void filterLights(const LightEstimate& detections);
    void runArStages(const Frame& frame, const PipelineDemand& demand, Due& due);
    StageTimer& timer(Stage stage) { return timers_[static_cast<std::size_t>(stage)]; }
    bool intervalDue(Stage stage) const;
    bool unchanged(const std::vector<float>& reference, int& unchanged_frames) const;
    void recordRun(Stage stage, double ms); // counts the run and marks it for the interval

    FramePipelineOptions options_;
    FrameOutputs out_;
    std::array<StageTimer, kStageCount> timers_;
    std::array<long long, kStageCount> last_run_{};
    long long frames_ = 0;

    // Panorama path.
    cv::Mat pano_pixels_;           // decoded capture (8-bit or float), before stitching
    cv::Mat pano_linear_;           // linear float, capture geometry
    Panorama panorama_;
    FrameChangeMeter change_meter_;
    std::vector<float> lights_reference_, sh_reference_, cube_reference_; // the cells each last ran on
    int lights_unchanged_ = 0, sh_unchanged_ = 0, cube_unchanged_ = 0;
    std::unique_ptr<DualFisheyeStitcher> stitcher_;
    LightDetector detector_;
    LightTracker light_tracker_;
    LightEstimate last_detection_; // raw, as detected on the last run
    bool has_detection_ = false;
    long long filter_updates_ = 0; // light filter updates so far
    bool filter_ready_ = false;    // a light was confirmed, or confirm_frames updates have run
    CubeMapUpdater cube_updater_;
    CubeMap cube_;
    SpecularPrefilter prefilter_;
    PrefilteredCubeMap prefiltered_;
    bool cube_changed_since_prefilter_ = false;

    // AR path.
    cv::Mat ar_rgb8_;
    cv::Mat ar_linear_; // the AR frame's linear pixels when it came as float (HDR stays HDR)
    std::unique_ptr<MarkerTracker> marker_tracker_;
    LocalSampler local_sampler_;
};

} // namespace lumis
