#pragma once
// The real light of a document's scene as the editor shows it: its AR camera frame and its 360°
// source (settings.frame, settings.panorama, both stills) through one FramePipeline run, as
// renderArScene does (live/still_frame.hpp). Run again when the materials read more (a material
// switched to one that samples the environment adds the cube map) or when the settings name
// other files.
#include <lumis/core/capture/frame_source.hpp>
#include <lumis/core/pipeline/frame_pipeline.hpp>
#include <lumis/scene/document/scene_document.hpp>

#include <opencv2/core/mat.hpp>

#include <memory>
#include <string>

namespace lumis::editor {

class StillEstimate {
public:
    // Reads the document's frame and panorama when it names them; a scene without them gets a
    // neutral grey frame and no estimate (error() says why when a file could not be read).
    void load(const SceneDocument& document);
    // Runs the pipeline when `demand` asks for more than the last run gave, or after load().
    // Returns true when the outputs changed (the caller applies them to its scene).
    bool update(const PipelineDemand& demand);

    bool hasPanorama() const { return !panorama_.data.empty(); }
    const FrameOutputs* outputs() const { return outputs_; }
    const LightEstimate& estimate() const;
    const cv::Mat& cameraFrame() const { return camera_frame_; } // CV_32FC3 linear, the camera's size
    const cv::Mat& panoramaPreview() const { return panorama_preview_; } // CV_8UC3 sRGB RGB, ≤ 1024 wide
    const std::string& error() const { return error_; }
    double lastRunMs() const { return last_run_ms_; }
    // Changes whenever outputs() or cameraFrame() do (a view applies them again).
    unsigned version() const { return version_; }

private:
    std::unique_ptr<FramePipeline> pipeline_;
    Frame panorama_, ar_;
    cv::Mat camera_frame_, panorama_preview_;
    PipelineDemand served_;
    bool fresh_ = false;
    const FrameOutputs* outputs_ = nullptr;
    std::string error_;
    double last_run_ms_ = 0;
    unsigned version_ = 0;
};

// Linear float RGB → 8-bit sRGB (the display's encoding), exact transfer function.
cv::Mat linearToSrgb8(const cv::Mat& linear_rgb);

} // namespace lumis::editor
