#include <lumis/scene/live/live_ar_scene.hpp>

#include <lumis/core/error.hpp>
#include <lumis/core/image/color.hpp>
#include <lumis/scene/gltf/gltf_loader.hpp>
#include <lumis/scene/materials/material_program.hpp>
#include <lumis/scene/materials/shader_interface.hpp>
#include <lumis/scene/nodes/environment_probe.hpp>
#include <lumis/scene/nodes/horizontal_plane.hpp>
#include <lumis/scene/nodes/light_rig.hpp>
#include <lumis/scene/nodes/local_probe.hpp>
#include <lumis/scene/nodes/shadowed_scene.hpp>
#include <lumis/scene/render/offscreen_renderer.hpp>
#include <lumis/scene/render/pinhole_projection.hpp>

#include <opencv2/imgproc.hpp>
#include <osg/ComputeBoundsVisitor>
#include <osg/Geode>
#include <osg/MatrixTransform>
#include <osgShadow/ShadowedScene>

#include <algorithm>
#include <set>

namespace lumis {
namespace {

void addInputs(PipelineDemand& demand, const std::set<std::string>& inputs)
{
    demand.lights = demand.lights || inputs.count("lights") > 0;
    demand.ambient_sh = demand.ambient_sh || inputs.count("ambient_sh") > 0;
    demand.environment = demand.environment || inputs.count("environment") > 0;
    demand.glossy_environment = demand.glossy_environment || inputs.count("glossy_environment") > 0;
}

} // namespace

struct LiveArScene::Impl {
    PinholeCamera camera;
    std::string file;
    osg::ref_ptr<LightRig> rig;
    EnvironmentProbe probe;
    osg::ref_ptr<osg::Uniform> camera_position;
    osg::ref_ptr<osg::Geode> floor;
    osg::ref_ptr<osg::Group> virtual_root;
    osg::ref_ptr<osgShadow::ShadowedScene> shadowed;
    std::unique_ptr<OffscreenRenderer> renderer;
    std::unique_ptr<ArCompositor> compositor;
    PipelineDemand base_demand;          // from the materials (no pose, no AR frame)
    std::map<int, std::unique_ptr<LocalProbe>> local_probes; // objects whose material reads one
    cv::Mat frame_linear;
    cv::Mat srgb_lut;
};

LiveArScene::LiveArScene(const ArScene& scene, int width, int height) : impl_(std::make_unique<Impl>())
{
    Impl& s = *impl_;
    s.camera = scene.camera;
    s.file = scene.file;
    const int w = width > 0 ? width : scene.camera.width;
    const int h = height > 0 ? height : scene.camera.height;
    const auto library = loadMaterialLibrary(scene.materials);
    const auto material = [&](const std::string& name, const std::string& where) -> const MaterialDefinition& {
        const auto it = library.find(name);
        if (it == library.end())
            throw Error(scene.file + ": " + where + ".material: no material '" + name + "' in " + scene.materials);
        return it->second;
    };

    s.rig = new LightRig;
    osg::StateSet* root_state = s.rig->getOrCreateStateSet();
    s.probe.apply(*root_state);
    s.camera_position = new osg::Uniform(kCameraPositionUniform, osg::Vec3(0, 0, 0));
    root_state->addUniform(s.camera_position);
    root_state->addUniform(new osg::Uniform(kLinearOutputUniform, true));

    // The real floor, modelled for differential rendering: receives the objects' shadows.
    const MaterialDefinition& lambert = material("lambert", "$.catcher");
    const std::set<std::string> floor_variant = {"SHADOWS"};
    s.floor = makeHorizontalPlane(scene.catcher_z, scene.catcher_size);
    s.floor->getOrCreateStateSet()->setAttributeAndModes(buildProgram(lambert, floor_variant));
    applyParameters(*s.floor->getOrCreateStateSet(), lambert,
                    resolveParameters(lambert, {{"albedo", {scene.catcher_albedo.x, scene.catcher_albedo.y, scene.catcher_albedo.z}}},
                                      scene.file + ": $.catcher"));
    s.floor->setNodeMask(kReceivesShadowMask);
    s.rig->addChild(s.floor);
    addInputs(s.base_demand, materialInputs(lambert, floor_variant));

    s.virtual_root = new osg::Group;
    s.virtual_root->setNodeMask(kCastsShadowMask | kReceivesShadowMask);
    for (std::size_t k = 0; k < scene.objects.size(); ++k) {
        const SceneObject& o = scene.objects[k];
        const MaterialDefinition& m = material(o.material, o.json_path);
        std::set<std::string> variant(o.variant.begin(), o.variant.end());
        if (std::find(m.defines.begin(), m.defines.end(), "SHADOWS") != m.defines.end())
            variant.insert("SHADOWS");
        osg::ref_ptr<osg::MatrixTransform> placed = new osg::MatrixTransform;
        const glm::dvec3 r = o.rotation_deg * (osg::PI / 180.0);
        placed->setMatrix(osg::Matrixd::scale(o.scale, o.scale, o.scale) *
                          osg::Matrixd::rotate(r.x, osg::X_AXIS, r.y, osg::Y_AXIS, r.z, osg::Z_AXIS) *
                          osg::Matrixd::translate(o.position.x, o.position.y, o.position.z));
        placed->addChild(loadGltf(o.model));
        osg::StateSet* state = placed->getOrCreateStateSet();
        state->setAttributeAndModes(buildProgram(m, variant));
        applyParameters(*state, m, resolveParameters(m, o.parameters, scene.file + ": " + o.json_path + ".parameters"));
        s.virtual_root->addChild(placed);

        const std::set<std::string> inputs = materialInputs(m, variant);
        addInputs(s.base_demand, inputs);
        if (inputs.count("local_sample")) {
            // The object's box in world space (the placed transform is directly under the root).
            osg::ComputeBoundsVisitor bounds;
            placed->accept(bounds);
            const osg::BoundingBox& b = bounds.getBoundingBox();
            LocalSampleRequest request;
            request.object_id = static_cast<int>(k);
            request.bounds.min = {b.xMin(), b.yMin(), b.zMin()};
            request.bounds.max = {b.xMax(), b.yMax(), b.zMax()};
            s.base_demand.local_samples.push_back(request);
            auto probe = std::make_unique<LocalProbe>();
            probe->apply(*state);
            s.local_probes[request.object_id] = std::move(probe);
        }
    }
    s.rig->addChild(s.virtual_root);
    s.shadowed = makeShadowedScene(s.rig.get());

    s.renderer = std::make_unique<OffscreenRenderer>(w, h);
    s.renderer->setScene(s.shadowed.get());
    s.compositor = std::make_unique<ArCompositor>(*s.renderer, s.floor.get(), s.virtual_root.get());
    setCamera(scene.camera);
}

LiveArScene::~LiveArScene() = default;

PipelineDemand LiveArScene::demand(bool tracked_camera) const
{
    PipelineDemand d = impl_->base_demand;
    d.ar_frame = d.ar_frame || tracked_camera;
    d.camera_pose = d.camera_pose || tracked_camera;
    return d;
}

void LiveArScene::setLights(const LightEstimate& estimate)
{
    impl_->rig->setEstimate(estimate, impl_->base_demand.lights ? LightRig::kMaxLights : 0);
}

void LiveArScene::setEnvironment(const CubeMap& cube, const PrefilteredCubeMap* prefiltered)
{
    impl_->probe.update(cube, prefiltered);
}

void LiveArScene::setLocalSample(int object_id, const LocalSample* sample)
{
    const auto it = impl_->local_probes.find(object_id);
    if (it != impl_->local_probes.end())
        it->second->update(sample);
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
        setEnvironment(*outputs.cube_map, impl_->base_demand.glossy_environment ? outputs.prefiltered : nullptr);
    for (const auto& [id, sample] : outputs.local_samples)
        setLocalSample(id, sample);
    if (outputs.tracking && outputs.tracking->state != TrackingState::NeverSeen)
        setCamera(outputs.tracking->camera);
}

ArFrame LiveArScene::render(const cv::Mat& camera_frame)
{
    Impl& s = *impl_;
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
        throw Error(s.file + ": the AR camera frame must be CV_8UC3 (sRGB) or CV_32FC3 (linear)");
    }
    cv::Mat frame = s.frame_linear;
    if (frame.cols != s.renderer->width() || frame.rows != s.renderer->height())
        cv::resize(frame, frame, cv::Size(s.renderer->width(), s.renderer->height()), 0, 0, cv::INTER_AREA);
    return s.compositor->render(frame);
}

int LiveArScene::width() const { return impl_->renderer->width(); }
const RenderTiming& LiveArScene::lastRenderTiming() const { return impl_->renderer->lastTiming(); }
int LiveArScene::height() const { return impl_->renderer->height(); }
const PinholeCamera& LiveArScene::camera() const { return impl_->camera; }
osg::Group* LiveArScene::root() { return impl_->rig.get(); }

} // namespace lumis
