#pragma once
// The real light of a document's scene as the editor shows it: its AR camera frame
// (settings.frame) and its 360° source (settings.panorama, stitched from two fisheyes when
// settings.panorama_calibration names a dual-fisheye calibration) played as SourceStreams
// (stills, recordings, V4L2 cameras), through one FramePipeline with the still frame's options
// (the AR camera registered where the scene puts it, the document's estimate settings, the 360°
// camera's position and the real geometry for light positions). A still
// 360° source gives one pipeline run, as renderArScene does; a playing one runs the pipeline on
// each new frame (with the document's light filter, which a still has no use for). The
// pipeline runs again when the materials read more (a material that samples the environment
// adds the cube map).
#include <editor/core/real_geometry.hpp>
#include <editor/core/source_stream.hpp>

#include <lumis/core/capture/dual_fisheye.hpp>
#include <lumis/core/pipeline/frame_pipeline.hpp>
#include <lumis/scene/document/scene_document.hpp>

#include <opencv2/core/mat.hpp>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace lumis::editor {

class SourceEstimate {
public:
    SourceEstimate();
    ~SourceEstimate();
    SourceEstimate(const SourceEstimate&) = delete;
    SourceEstimate& operator=(const SourceEstimate&) = delete;

    // Opens the document's frame and 360° source when it names them. A scene without them gets
    // a neutral grey frame and no estimate; one that cannot be opened the same, with error()
    // naming the file (the editor goes on). Called again (the settings changed), a source still
    // named the same stays open on its current frame, which is estimated again.
    void load(const SceneDocument& document);
    // One editor frame of the sources (SourceStream::advance). Returns true when the camera
    // frame is new (a new 360° frame shows after update()).
    bool advance(bool playing, bool step, double dt_s);
    // Runs the pipeline when a new 360° frame came, when `demand` asks for more than the last
    // run gave, after load(), or for a new AR frame when the demand cuts local samples from it.
    // Returns true when outputs() changed (the caller applies them to its scene).
    bool update(const PipelineDemand& demand);

    bool hasPanorama() const { return panorama_ != nullptr && panorama_->hasFrame(); }
    bool plays() const; // a source that moves while the editor plays
    const SourceStream* panoramaSource() const { return panorama_.get(); }
    const SourceStream* frameSource() const { return frame_.get(); }
    const FrameOutputs* outputs() const { return outputs_; }
    // The pipeline's per-stage statistics (runs, skips, times) since load(); null without one.
    const FramePipeline* pipeline() const { return pipeline_.get(); }
    const LightEstimate& estimate() const;
    // The AR camera frame at the camera's size: CV_8UC3 sRGB RGB or CV_32FC3 linear (as the
    // source gave it; LiveArScene::render takes both).
    const cv::Mat& cameraFrame() const { return camera_frame_; }
    const cv::Mat& panoramaPreview() const { return panorama_preview_; } // CV_8UC3 sRGB RGB, ≤ 1024 wide
    // What is wrong now ("" when nothing): a file that could not be opened, a camera that is
    // reconnecting. problemVersion() changes with it (log each new one once).
    const std::string& error() const { return error_; }
    unsigned problemVersion() const { return problem_version_; }
    double lastRunMs() const { return last_run_ms_; }
    // Change with outputs() / cameraFrame() / panoramaPreview() (a view applies them again).
    unsigned version() const { return version_; }
    unsigned cameraFrameVersion() const { return camera_version_; }
    unsigned panoramaVersion() const { return panorama_version_; }

private:
    void takeCameraFrame();
    void refreshError();

    std::unique_ptr<FramePipeline> pipeline_;
    // The real geometry unpinned lights are placed on (its planes and mesh as pipeline options),
    // read again only when the scene's real_mesh or catcher changes.
    RealGeometryCache real_geometry_;
    int real_geometry_loads_ = -1;
    std::vector<Plane> real_planes_;
    std::shared_ptr<const Mesh> real_mesh_;
    std::unique_ptr<SourceStream> frame_, panorama_;
    std::string calibration_location_; // of dual_fisheye_, resolved
    std::optional<DualFisheyeCalibration> dual_fisheye_;
    PinholeCamera camera_;
    cv::Mat camera_frame_, panorama_preview_;
    Frame ar_; // camera_frame_ as the pipeline's AR frame
    PipelineDemand served_;
    bool fresh_ = false, new_panorama_ = false, new_ar_ = false;
    const FrameOutputs* outputs_ = nullptr;
    std::string load_error_, run_error_, error_;
    double last_run_ms_ = 0;
    unsigned version_ = 0, camera_version_ = 0, panorama_version_ = 0, problem_version_ = 0;
};

// Linear float RGB → 8-bit sRGB (the display's encoding), exact transfer function.
cv::Mat linearToSrgb8(const cv::Mat& linear_rgb);

} // namespace lumis::editor
