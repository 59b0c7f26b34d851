#include "viewport_renderer.hpp"

#include "offscreen_scope.hpp"

#include <chrono>

namespace lumis::editor {
namespace {

constexpr int kDefaultWidth = 960, kDefaultHeight = 540;

} // namespace

PinholeCamera pinholeCamera(const ViewCamera& view)
{
    // cameraMatrices (pinhole_projection.cpp) inverted: eye space flips Y and Z against
    // OpenCV's, and the projection's first two rows hold fx, fy, cx, cy.
    PinholeCamera camera;
    camera.width = static_cast<int>(view.width);
    camera.height = static_cast<int>(view.height);
    const double flip[3] = {1.0, -1.0, -1.0};
    for (int row = 0; row < 3; ++row) {
        for (int col = 0; col < 3; ++col)
            camera.rotation[col][row] = flip[row] * view.view[col][row];
        camera.translation[row] = flip[row] * view.view[3][row];
    }
    const glm::dmat4& p = view.projection;
    camera.fx = p[0][0] * view.width / 2.0;
    camera.fy = p[1][1] * view.height / 2.0;
    camera.cx = (1.0 - p[2][0]) * view.width / 2.0 - 0.5;
    camera.cy = (p[2][1] + 1.0) * view.height / 2.0 - 0.5;
    return camera;
}

ViewportRenderer::ViewportRenderer(SceneDocument& document, GLFWwindow* window) : document_(document), window_(window)
{
    const PinholeCamera& camera = document.settings().camera;
    const bool has_camera = camera.width > 0 && camera.height > 0 && camera.fx > 0;
    {
        OffscreenScope scope(window_);
        scene_ = std::make_unique<LiveArScene>(document, has_camera ? 0 : kDefaultWidth, has_camera ? 0 : kDefaultHeight);
    }
    free_ = !has_camera;
    estimate_.load(document_);
    // Every change of the document may change the picture.
    subscription_ = document_.subscribe([this](const Change& change) {
        dirty_ = true;
        // The settings may name another frame or 360° source, or other estimate settings.
        if (change.kind == ChangeKind::Settings)
            estimate_reload_ = true;
    });
}

ViewportRenderer::~ViewportRenderer()
{
    document_.unsubscribe(subscription_);
    OffscreenScope scope(window_);
    scene_.reset();
}

bool ViewportRenderer::hasArCamera() const
{
    const PinholeCamera& camera = document_.settings().camera;
    return camera.width > 0 && camera.height > 0 && camera.fx > 0;
}

void ViewportRenderer::useArCamera()
{
    if (!hasArCamera())
        return;
    free_ = false;
    scene_->setCamera(document_.settings().camera);
    dirty_ = true;
}

void ViewportRenderer::useFreeCamera(const PinholeCamera& camera)
{
    free_ = true;
    scene_->setCamera(camera);
    dirty_ = true;
}

const PinholeCamera& ViewportRenderer::camera() const { return scene_->camera(); }
int ViewportRenderer::width() const { return scene_->width(); }
int ViewportRenderer::height() const { return scene_->height(); }

void ViewportRenderer::reloadEstimate()
{
    estimate_.load(document_);
    dirty_ = true;
}

void ViewportRenderer::setInteractive(bool interactive)
{
    if (interactive_ == interactive)
        return;
    interactive_ = interactive;
    if (!interactive_ && reduced_)
        dirty_ = true; // the drag ended: the full picture
}

bool ViewportRenderer::advanceSources(bool playing, bool step, double dt_s)
{
    // A new 360° frame is estimated and shown by renderIfNeeded (update()).
    const bool camera_frame = estimate_.advance(playing, step, dt_s);
    if (camera_frame && !free_)
        dirty_ = true; // the free camera does not show the camera frame
    return camera_frame;
}

bool ViewportRenderer::renderIfNeeded(bool force)
{
    // The materials may read more than the last estimate gave (a material switched to one that
    // samples the environment): estimate again, then apply what came out.
    if (estimate_reload_) {
        estimate_reload_ = false;
        estimate_.load(document_);
    }
    if (estimate_.update(scene_->demand(false))) {
        OffscreenScope scope(window_);
        scene_->apply(*estimate_.outputs());
        if (free_)
            scene_->setCamera(camera()); // apply() keeps the camera (no tracking), stated for clarity
        dirty_ = true;
    }
    if (!dirty_ && !force && !image_.empty())
        return false;
    const auto start = std::chrono::steady_clock::now();
    const LiveArScene::RenderQuality quality =
        interactive_ ? LiveArScene::RenderQuality::Interactive : LiveArScene::RenderQuality::Full;
    {
        OffscreenScope scope(window_);
        // The free camera has no camera frame to composite over: it shows the modelled real
        // scene (the catcher floor lit by the estimate) with the virtual objects, one pass.
        image_ = linearToSrgb8(free_ ? scene_->renderModel(quality) : scene_->render(estimate_.cameraFrame(), quality).composite);
    }
    reduced_ = interactive_;
    last_render_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    ++renders_;
    dirty_ = false;
    return true;
}

} // namespace lumis::editor
