#include "preview_renderer.hpp"

#include "offscreen_scope.hpp"

#include <lumis/core/error.hpp>
#include <lumis/scene/document/commands.hpp>

#include <glm/gtc/matrix_transform.hpp>

#include <chrono>
#include <filesystem>

#ifndef LUMIS_EDITOR_DATA_DIR
#error "LUMIS_EDITOR_DATA_DIR must name the data folder (editor/app/CMakeLists.txt)"
#endif

namespace lumis::editor {
namespace {

// The ball: data/models/sphere.glb, radius 0.15 m standing on its origin (samples/ar_room).
constexpr double kBallRadius = 0.15;

PinholeCamera previewCamera(int size)
{
    // Looking at the ball's centre from the front (−Y), a little above, as the room's camera.
    const glm::dvec3 centre(0.0, 0.0, kBallRadius);
    const glm::dvec3 eye = centre + glm::dvec3(0.0, -0.62, 0.22);
    const glm::dmat4 view = glm::lookAt(eye, centre, glm::dvec3(0.0, 0.0, 1.0));
    PinholeCamera camera;
    camera.width = camera.height = size;
    camera.fx = camera.fy = size * 1.25;
    camera.cx = camera.cy = (size - 1) / 2.0;
    const double flip[3] = {1.0, -1.0, -1.0};
    for (int row = 0; row < 3; ++row) {
        for (int col = 0; col < 3; ++col)
            camera.rotation[col][row] = flip[row] * view[col][row];
        camera.translation[row] = flip[row] * view[3][row];
    }
    return camera;
}

} // namespace

PreviewRenderer::PreviewRenderer(const SceneDocument& source, GLFWwindow* window, int size)
    : document_(source.materials(), source.materialsFolder()), window_(window)
{
    document_.setAssetsOutsideFolderAllowed(true); // the ball lives in the data folder
    SceneSettings settings;
    settings.camera = previewCamera(size);
    // The floor far below, out of view: the ball alone over the checker (a floor taking its
    // shadow would darken the checker by the room's light colour, which reads as a tint).
    settings.catcher_z = -100.0;
    settings.catcher_size = 1.0;
    settings.materials = source.materialsFolder();
    SetSettings set_settings(settings);
    document_.apply(set_settings);
    Node ball;
    ball.name = "shader ball";
    ball.model = ModelComponent{std::string(LUMIS_EDITOR_DATA_DIR) + "/models/sphere.glb"};
    ball.material = MaterialComponent{};
    AddNode add(ball);
    document_.apply(add);
    ball_ = add.id();
    {
        OffscreenScope scope(window_);
        scene_ = std::make_unique<LiveArScene>(document_);
    }
    // A checker behind the ball shows transparency and reflections against something.
    background_ = cv::Mat(size, size, CV_32FC3);
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            const float v = ((x / 16 + y / 16) % 2 == 0) ? 0.20f : 0.12f;
            background_.at<cv::Vec3f>(y, x) = cv::Vec3f(v, v, v);
        }
}

PreviewRenderer::~PreviewRenderer()
{
    OffscreenScope scope(window_);
    scene_.reset();
}

bool PreviewRenderer::update(const std::optional<MaterialComponent>& material, const SourceEstimate& estimate,
                             const std::string& asset_folder, bool interactive)
{
    MaterialComponent wanted = material.value_or(MaterialComponent{});
    // The ball's document has no folder of its own: its textures are named absolutely.
    for (auto& [slot, path] : wanted.textures)
        path = std::filesystem::absolute(std::filesystem::path(asset_folder) / path).lexically_normal().string();
    const bool material_changed = !shown_ || *shown_ != wanted;
    // Another material, variant or texture may read more of the estimate (the prefiltered
    // environment is handed over only to a scene whose materials read it) or switch a define on
    // (a texture slot's): set the whole material and apply the estimate again then.
    const bool reads_changed =
        !shown_ || shown_->name != wanted.name || shown_->variant != wanted.variant || shown_->textures != wanted.textures;
    const bool estimate_changed = estimate.version() != estimate_version_;
    const bool full_again = reduced_ && !interactive; // the drag ended: the full picture
    if (drawn_ && !material_changed && !estimate_changed && !full_again)
        return false;
    if (material_changed) {
        try {
            if (reads_changed) {
                SetMaterial set(ball_, wanted);
                document_.apply(set);
            } else {
                // Only values: one parameter command each, as a slider's edit reaches the viewport.
                for (const MaterialParameter& parameter : document_.materials().at(wanted.name).parameters) {
                    const auto now = wanted.parameters.find(parameter.name);
                    const auto was = shown_->parameters.find(parameter.name);
                    const bool same = (now == wanted.parameters.end()) == (was == shown_->parameters.end()) &&
                                      (now == wanted.parameters.end() || now->second == was->second);
                    if (same)
                        continue;
                    SetParameter set(ball_, parameter.name,
                                     now == wanted.parameters.end() ? std::nullopt
                                                                    : std::optional<std::vector<double>>(now->second));
                    document_.apply(set);
                }
            }
            error_.clear();
        } catch (const Error& e) {
            error_ = e.what();
        }
        shown_ = wanted;
    }
    const auto start = std::chrono::steady_clock::now();
    {
        OffscreenScope scope(window_);
        if ((estimate_changed || reads_changed) && estimate.outputs() != nullptr)
            scene_->apply(*estimate.outputs());
        estimate_version_ = estimate.version();
        const auto quality = interactive ? LiveArScene::RenderQuality::Interactive : LiveArScene::RenderQuality::Full;
        image_ = linearToSrgb8(scene_->render(background_, quality).composite);
        reduced_ = interactive;
    }
    last_render_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    drawn_ = true;
    return true;
}

} // namespace lumis::editor
