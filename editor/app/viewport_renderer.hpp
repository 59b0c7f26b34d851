#pragma once
// The viewport's picture: the AR composite of the session's document — the AR camera frame
// behind the virtual objects lit by the estimate of the scene's 360° source (SourceEstimate:
// stills, recordings, cameras) — drawn by the SDK's LiveArScene (following the document's
// commands) into its own offscreen context and handed to the window as an sRGB image. It
// renders only when something changed (a command, the camera, the estimate, a new frame of a
// playing source), so an idle editor costs no render. While the user drags (setInteractive) it
// draws a cheaper picture (LiveArScene::RenderQuality::Interactive), and the full one when the
// drag ends.
#include <editor/core/source_estimate.hpp>
#include <editor/core/view_camera.hpp>

#include <lumis/core/spatial/pinhole_camera.hpp>
#include <lumis/scene/document/scene_document.hpp>
#include <lumis/scene/live/live_ar_scene.hpp>

#include <opencv2/core/mat.hpp>

#include <memory>

struct GLFWwindow;

namespace lumis::editor {

// The free camera as the SDK's pinhole camera (LiveArScene::setCamera), for a picture of
// camera.width × camera.height pixels.
PinholeCamera pinholeCamera(const ViewCamera& camera);

class ViewportRenderer {
public:
    // Renders at the document camera's size (960 × 540 when it has none). `window` is the
    // context to give back after each SDK call (OffscreenScope). Throws lumis::Error when the
    // scene cannot be built (a model or material that cannot be loaded, no EGL).
    ViewportRenderer(SceneDocument& document, GLFWwindow* window);
    ~ViewportRenderer();
    ViewportRenderer(const ViewportRenderer&) = delete;
    ViewportRenderer& operator=(const ViewportRenderer&) = delete;

    // The document's AR camera (the composite over its frame), or a free camera over a neutral
    // background. A document without a camera is always seen through the free camera.
    bool hasArCamera() const;
    void useArCamera();
    void useFreeCamera(const PinholeCamera& camera);
    bool freeCamera() const { return free_; }
    const PinholeCamera& camera() const; // the one drawn with, at the render size

    // While on (the user drags a handle, the camera or a slider), pictures are drawn at the
    // interactive quality; turning it off redraws a picture drawn so at full quality.
    void setInteractive(bool interactive);
    bool interactive() const { return interactive_; }

    // Renders when a command, the camera or the estimate changed since the last picture (or
    // `force`). Returns true when image() is new.
    bool renderIfNeeded(bool force = false);
    const cv::Mat& image() const { return image_; } // CV_8UC3 sRGB RGB, width() × height()
    int width() const;
    int height() const;
    double lastRenderMs() const { return last_render_ms_; } // the passes and the composite
    bool lastRenderReduced() const { return reduced_; }     // drawn at the interactive quality
    double lastEstimateMs() const { return estimate_.lastRunMs(); }
    int renders() const { return renders_; }

    // One editor frame of the scene's sources (SourceEstimate::advance): a playing recording or
    // camera moves on while `playing`, or by one frame on `step`. Returns true when a new
    // AR frame came (a new 360° frame is estimated and shown by the next renderIfNeeded).
    bool advanceSources(bool playing, bool step, double dt_s);
    // The settings named other files (frame, panorama): read them and estimate again.
    void reloadEstimate();
    const SourceEstimate& estimate() const { return estimate_; }
    LiveArScene& scene() { return *scene_; }

private:
    SceneDocument& document_;
    GLFWwindow* window_;
    SourceEstimate estimate_;
    std::unique_ptr<LiveArScene> scene_;
    cv::Mat image_;
    bool free_ = false;
    bool dirty_ = true;
    bool estimate_reload_ = false;
    bool interactive_ = false, reduced_ = false;
    int subscription_ = 0;
    double last_render_ms_ = 0;
    int renders_ = 0;
};

} // namespace lumis::editor
