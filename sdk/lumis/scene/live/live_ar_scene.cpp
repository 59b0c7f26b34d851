#include <lumis/scene/live/live_ar_scene.hpp>

#include <lumis/core/error.hpp>
#include <lumis/core/image/color.hpp>
#include <lumis/scene/ar/ar_scene_document.hpp>
#include <lumis/scene/composite/occluder_spheres.hpp>
#include <lumis/scene/composite/receiver_region.hpp>
#include <lumis/scene/materials/shader_interface.hpp>
#include <lumis/scene/nodes/environment_probe.hpp>
#include <lumis/scene/nodes/light_rig.hpp>
#include <lumis/scene/nodes/shadow_maps.hpp>
#include <lumis/scene/render/offscreen_renderer.hpp>
#include <lumis/scene/render/pinhole_projection.hpp>
#include <lumis/scene/view/scene_view.hpp>
#include <lumis/scene/view/virtual_lights.hpp>

#include <opencv2/imgproc.hpp>

namespace lumis {
namespace {

bool sameCamera(const PinholeCamera& a, const PinholeCamera& b)
{
    return a.fx == b.fx && a.fy == b.fy && a.cx == b.cx && a.cy == b.cy && a.width == b.width && a.height == b.height &&
           a.rotation == b.rotation && a.translation == b.translation && a.near == b.near;
}

} // namespace

struct LiveArScene::Impl {
    // Declared first, destroyed last: the view and the subscription go before the document.
    std::unique_ptr<SceneDocument> owned; // the ArScene constructor's document
    const SceneDocument* doc = nullptr;
    SceneDocument* follow = nullptr;
    int subscription = 0;
    std::unique_ptr<SceneView> view;
    PinholeCamera camera;
    PinholeCamera settings_camera; // the document's, as last applied
    osg::ref_ptr<LightRig> rig;
    EnvironmentProbe probe;
    osg::ref_ptr<osg::Uniform> camera_position;
    osg::ref_ptr<ShadowMaps> shadows;
    RenderQuality quality = RenderQuality::Full;
    std::unique_ptr<OffscreenRenderer> renderer;
    std::unique_ptr<ArCompositor> compositor;
    // The last estimate (its lights and ambient SH) and what the rig gets: those lights merged
    // with the document's virtual lights. Reused: nothing is allocated per frame once they are large enough.
    LightEstimate estimate, merged;
    unsigned long long lights_version = 0; // of the virtual lights in `merged`
    bool rig_fed = false;
    unsigned long long occluders_version = ~0ull; // the view's, when the occluder spheres were taken
    std::vector<OccluderSphere> occluders;
    std::vector<RegionLight> region_lights; // reused each frame
    cv::Mat frame_linear;
    cv::Mat srgb_lut;
};

LiveArScene::LiveArScene(SceneDocument& document, int width, int height) : impl_(std::make_unique<Impl>())
{
    init(document, &document, width, height);
}

LiveArScene::LiveArScene(const ArScene& scene, int width, int height) : impl_(std::make_unique<Impl>())
{
    impl_->owned = std::make_unique<SceneDocument>(sceneDocumentOf(scene));
    init(*impl_->owned, impl_->owned.get(), width, height);
}

LiveArScene::LiveArScene(const SceneDocument& document, int width, int height, Still) : impl_(std::make_unique<Impl>())
{
    init(document, nullptr, width, height);
}

std::unique_ptr<LiveArScene> LiveArScene::still(const SceneDocument& document, int width, int height)
{
    return std::unique_ptr<LiveArScene>(new LiveArScene(document, width, height, Still{}));
}

void LiveArScene::init(const SceneDocument& document, SceneDocument* follow, int width, int height)
{
    Impl& s = *impl_;
    s.doc = &document;
    s.view = follow ? std::make_unique<SceneView>(*follow) : SceneView::snapshot(document);
    const PinholeCamera& camera = document.settings().camera;
    s.camera = s.settings_camera = camera;
    const int w = width > 0 ? width : camera.width;
    const int h = height > 0 ? height : camera.height;
    if (w <= 0 || h <= 0)
        throw Error((document.file().empty() ? std::string("the scene document") : document.file()) +
                    ": no camera to render with (settings.camera is " + std::to_string(camera.width) + " × " +
                    std::to_string(camera.height) + "): give the document a camera or the scene a render size");

    s.rig = new LightRig;
    osg::StateSet* root_state = s.rig->getOrCreateStateSet();
    s.probe.apply(*root_state);
    s.camera_position = new osg::Uniform(kCameraPositionUniform, osg::Vec3(0, 0, 0));
    root_state->addUniform(s.camera_position);
    root_state->addUniform(new osg::Uniform(kLinearOutputUniform, true));
    s.renderer = std::make_unique<OffscreenRenderer>(w, h);
    const auto catcher = document.materials().find(kCatcherMaterial);
    if (catcher == document.materials().end())
        throw Error((document.file().empty() ? std::string("the scene document") : document.file()) + ": no material '" +
                    kCatcherMaterial + "' in " + document.materialsFolder() + " to composite the AR frame with");
    s.compositor = std::make_unique<ArCompositor>(*s.renderer, catcher->second);
    s.compositor->setForm(document.settings().catcher_composite);
    // The real floor (it receives the objects' shadows and occlusion over the camera frame:
    // ArCompositor), then the document's nodes, under the shadow maps.
    s.shadows = new ShadowMaps(s.rig.get());
    s.shadows->setMaxShadowedLights(document.settings().catcher_shadow_lights);
    s.rig->addChild(s.shadows);
    s.compositor->receivers()->addChild(s.view->realRoot());
    s.shadows->addChild(s.compositor->receivers());
    s.shadows->addChild(s.view->virtualRoot());
    s.renderer->setScene(s.rig.get());
    setCamera(camera);
    if (follow) {
        s.follow = follow;
        // A new camera in the settings moves the view's camera (a tracked pose moves it again
        // on the next tracked frame).
        s.subscription = follow->subscribe([impl = impl_.get(), this](const Change& change) {
            if (change.kind != ChangeKind::Settings)
                return;
            impl->compositor->setForm(impl->doc->settings().catcher_composite);
            impl->shadows->setMaxShadowedLights(impl->doc->settings().catcher_shadow_lights);
            if (sameCamera(impl->doc->settings().camera, impl->settings_camera))
                return;
            impl->settings_camera = impl->doc->settings().camera;
            setCamera(impl->settings_camera);
        });
    }
}

LiveArScene::~LiveArScene()
{
    if (impl_->follow)
        impl_->follow->unsubscribe(impl_->subscription);
}

PipelineDemand LiveArScene::demand(bool tracked_camera) const
{
    PipelineDemand d = impl_->view->demand();
    d.ar_frame = d.ar_frame || tracked_camera;
    d.camera_pose = d.camera_pose || tracked_camera;
    return d;
}

// The rig gets the last estimate's lights and the document's virtual lights, strongest first.
void LiveArScene::feedRig()
{
    Impl& s = *impl_;
    const std::vector<Light>& virtual_lights = s.view->virtualLights();
    s.lights_version = s.view->lightsVersion();
    mergeLights(s.estimate.lights, virtual_lights, s.merged.lights);
    s.merged.ambient_sh = s.estimate.ambient_sh;
    s.rig->setEstimate(s.merged, s.view->demand().lights ? LightRig::kMaxLights : 0);
    s.rig_fed = true;
}

void LiveArScene::setLights(const LightEstimate& estimate)
{
    impl_->estimate.lights.assign(estimate.lights.begin(), estimate.lights.end());
    impl_->estimate.ambient_sh = estimate.ambient_sh;
    feedRig();
}

void LiveArScene::setEnvironment(const CubeMap& cube, const PrefilteredCubeMap* prefiltered)
{
    impl_->probe.update(cube, prefiltered);
}

void LiveArScene::setLocalSample(int object_id, const LocalSample* sample)
{
    if (object_id > 0)
        impl_->view->setLocalSample(static_cast<NodeId>(object_id), sample);
}

void LiveArScene::setCamera(const PinholeCamera& camera)
{
    Impl& s = *impl_;
    s.camera = camera;
    osg::Matrixd view, projection;
    cameraMatrices(camera, s.renderer->width(), s.renderer->height(), view, projection);
    s.renderer->setCamera(view, projection);
    const glm::dvec3 centre = -glm::transpose(camera.rotation) * camera.translation;
    s.camera_position->set(osg::Vec3(static_cast<float>(centre.x), static_cast<float>(centre.y), static_cast<float>(centre.z)));
}

void LiveArScene::apply(const FrameOutputs& outputs)
{
    if (outputs.lights_updated || outputs.sh_updated)
        setLights(outputs.estimate);
    if (outputs.cube_map && (outputs.cube_faces_rebuilt > 0 || outputs.prefiltered_updated))
        setEnvironment(*outputs.cube_map, impl_->view->demand().glossy_environment ? outputs.prefiltered : nullptr);
    for (const auto& [id, sample] : outputs.local_samples)
        setLocalSample(id, sample);
    if (outputs.tracking && outputs.tracking->state != TrackingState::NeverSeen)
        setCamera(outputs.tracking->camera);
}

void LiveArScene::prepareRender(RenderQuality quality)
{
    Impl& s = *impl_;
    // A virtual light moved, appeared or went since the rig was fed: feed it again.
    if (s.rig_fed ? s.view->lightsVersion() != s.lights_version : !s.view->virtualLights().empty())
        feedRig();
    // The objects moved, appeared, went or changed model: the ambient occlusion's spheres again.
    if (s.view->lightsVersion() != s.occluders_version) {
        s.occluders = occluderSpheres(*s.view->virtualRoot(), kMaxOccluders);
        setOccluderUniforms(*s.rig->getOrCreateStateSet(), s.occluders);
        s.occluders_version = s.view->lightsVersion();
    }
    // What casts moved, appeared or went: the shadow maps are drawn again.
    s.shadows->setCastersVersion(s.view->lightsVersion());
    if (quality == s.quality)
        return;
    s.quality = quality;
    s.shadows->setTileSize(quality == RenderQuality::Interactive ? kInteractiveShadowMapSize : 0);
}

// The part of the view where the objects can change the floor, under every light the rig draws
// (each may get a shadow map this frame).
std::optional<ScreenRect> LiveArScene::receiverRegion()
{
    Impl& s = *impl_;
    s.rig->applyPending(); // this frame's lights (the update traversal finds nothing left to apply)
    std::vector<RegionLight>& lights = s.region_lights;
    lights.clear();
    for (int k = 0; k < LightRig::kMaxLights; ++k) {
        if (!s.rig->slotActive(k))
            continue;
        RegionLight l;
        l.positioned = s.rig->slotPositioned(k);
        l.position = s.rig->slotPosition(k);
        l.direction = s.rig->slotDirection(k);
        l.angular_radius_rad = s.rig->slotAngularRadius(k);
        lights.push_back(l);
    }
    osg::Matrixd view, projection;
    cameraMatrices(s.camera, s.renderer->width(), s.renderer->height(), view, projection);
    const SceneSettings& settings = s.doc->settings();
    return lumis::receiverRegion(s.occluders, lights, settings.catcher_z, settings.catcher_size / 2.0, view * projection,
                                 s.renderer->width(), s.renderer->height());
}

cv::Mat LiveArScene::renderModel(RenderQuality quality)
{
    prepareRender(quality);
    cv::Mat rgb;
    cv::cvtColor(impl_->renderer->renderRgbaFloat(), rgb, cv::COLOR_RGBA2RGB);
    return rgb;
}

ArFrame LiveArScene::render(const cv::Mat& camera_frame, RenderQuality quality)
{
    Impl& s = *impl_;
    prepareRender(quality);
    if (camera_frame.type() == CV_8UC3) {
        // sRGB → linear: the exact transfer function tabulated for the 256 byte values.
        if (s.srgb_lut.empty()) {
            s.srgb_lut.create(1, 256, CV_32FC1);
            for (int i = 0; i < 256; ++i)
                s.srgb_lut.at<float>(0, i) = color::srgbToLinear(static_cast<float>(i) / 255.0f);
        }
        cv::LUT(camera_frame, s.srgb_lut, s.frame_linear);
    } else if (camera_frame.type() == CV_32FC3) {
        s.frame_linear = camera_frame;
    } else {
        throw Error(s.doc->file() + ": the AR camera frame must be CV_8UC3 (sRGB) or CV_32FC3 (linear)");
    }
    cv::Mat frame = s.frame_linear;
    if (frame.cols != s.renderer->width() || frame.rows != s.renderer->height())
        cv::resize(frame, frame, cv::Size(s.renderer->width(), s.renderer->height()), 0, 0, cv::INTER_AREA);
    s.compositor->setRegion(receiverRegion());
    return s.compositor->render(frame);
}

void LiveArScene::setCompositeForm(CompositeForm form) { impl_->compositor->setForm(form); }
CompositeForm LiveArScene::compositeForm() const { return impl_->compositor->form(); }

int LiveArScene::width() const { return impl_->renderer->width(); }
const RenderTiming& LiveArScene::lastRenderTiming() const { return impl_->renderer->lastTiming(); }
int LiveArScene::height() const { return impl_->renderer->height(); }
const PinholeCamera& LiveArScene::camera() const { return impl_->camera; }
osg::Group* LiveArScene::root() { return impl_->rig.get(); }
const SceneDocument& LiveArScene::document() const { return *impl_->doc; }
const SceneView& LiveArScene::view() const { return *impl_->view; }
const ShadowMaps& LiveArScene::shadows() const { return *impl_->shadows; }

} // namespace lumis
