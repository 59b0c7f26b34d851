#pragma once
// One AR frame from a scene (lumis render): the scene's 360° panorama and AR camera frame go
// through one FramePipeline run (FramePipelineOptions::stillFrame: full-resolution detection,
// the camera registered where the scene puts it), whose outputs a LiveArScene applies and renders
// as the one-pass composite (docs/rendering.md). Estimation happens in core, once; a live
// stream and a still frame are lit by the same code.
#include <lumis/core/lights/light_estimate.hpp>
#include <lumis/core/pipeline/frame_pipeline.hpp>
#include <lumis/scene/ar/ar_scene.hpp>
#include <lumis/scene/document/scene_document.hpp>

#include <opencv2/core/mat.hpp>

namespace lumis {

struct ArRenderTiming {
    double estimate_ms = 0, environment_ms = 0, upload_ms = 0, draw_ms = 0, readback_ms = 0, composite_ms = 0;
};

struct ArRenderResult {
    LightEstimate estimate;
    cv::Mat composite;                  // CV_32FC3 linear, the AR frame
    cv::Mat mask;                       // CV_32FC1 coverage of the virtual objects
    ArRenderTiming timing;
};

// Renders the document at its camera's size (or `width` × `height`, scaling the intrinsics). The
// frame (settings.frame) must have the camera's size, or its aspect ratio within
// kMaxFrameAspectMismatch (it is then scaled to the camera's size, which the intrinsics refer
// to); any other frame is refused with an Error naming both sizes rather than drawn squeezed.
// The lights are always estimated (the result reports them, without the document's virtual
// lights); the environment and local samples only when a material reads them. The estimate's
// settings (detection width, cube face size) apply; a still frame has no light filter.
inline constexpr double kMaxFrameAspectMismatch = 0.01; // relative
ArRenderResult renderArScene(const SceneDocument& document, int width = 0, int height = 0);
// The same for an AR scene as loadArScene reads it (drawn through sceneDocumentOf).
ArRenderResult renderArScene(const ArScene& scene, int width = 0, int height = 0);

// A document's estimate settings on pipeline options: detection at its working width and cube
// faces of its size (0 keeps the options' own), the detector's detection_ratio and
// min_power_fraction when set, the user's light pins; filter_lights off turns the light filter off.
void applyEstimateSettings(const EstimateSettings& settings, FramePipelineOptions& options);

} // namespace lumis
