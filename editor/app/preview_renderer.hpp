#pragma once
// The material preview: a shader ball (data/models/sphere.glb) in the selected node's material,
// lit by the same estimate as the viewport (lights, ambient SH, the environment cube when
// the material reads it), drawn by a LiveArScene of its own over a one-node document. The
// material is copied into that document when it changes, so a slider drag redraws the ball.
#include <editor/core/source_estimate.hpp>

#include <lumis/scene/document/scene_document.hpp>
#include <lumis/scene/live/live_ar_scene.hpp>

#include <opencv2/core/mat.hpp>

#include <memory>
#include <optional>

struct GLFWwindow;

namespace lumis::editor {

class PreviewRenderer {
public:
    // Uses the material library of `source`. Throws lumis::Error when the ball's model or the
    // offscreen context cannot be made.
    PreviewRenderer(const SceneDocument& source, GLFWwindow* window, int size = 256);
    ~PreviewRenderer();
    PreviewRenderer(const PreviewRenderer&) = delete;
    PreviewRenderer& operator=(const PreviewRenderer&) = delete;

    // Draws `material` (nullopt: the default lambert) when it or the estimate changed since the
    // last picture. Returns true when image() is new. A material the library refuses leaves the
    // last picture and sets error().
    // `asset_folder`: what the material's relative texture paths are relative to (the scene's
    // folder). While `interactive` (a slider held), the ball is drawn with the small shadow map
    // (LiveArScene::RenderQuality::Interactive); the full picture follows when it is let go.
    bool update(const std::optional<MaterialComponent>& material, const SourceEstimate& estimate,
                const std::string& asset_folder = {}, bool interactive = false);
    const cv::Mat& image() const { return image_; } // CV_8UC3 sRGB RGB
    double lastRenderMs() const { return last_render_ms_; }
    const std::string& error() const { return error_; }

private:
    SceneDocument document_;
    GLFWwindow* window_;
    NodeId ball_ = kNoNode;
    std::unique_ptr<LiveArScene> scene_;
    std::optional<MaterialComponent> shown_;
    unsigned estimate_version_ = ~0u;
    cv::Mat background_, image_;
    double last_render_ms_ = 0;
    std::string error_;
    bool drawn_ = false;
    bool reduced_ = false; // the last picture was drawn at the interactive quality
};

} // namespace lumis::editor
