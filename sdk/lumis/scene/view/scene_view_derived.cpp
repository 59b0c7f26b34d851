// What the scene view computes from the whole document, when it is read after a change: the
// pipeline's demand (the drawn materials' inputs, the local samples' boxes), the local probes,
// and the virtual lights as rig lights. Edits mark it stale; one pass over the document (parents
// before children, so each world matrix is its parent's times its own) brings it up to date.
#include <lumis/scene/view/scene_view.hpp>

#include <lumis/scene/materials/shader_interface.hpp>
#include <lumis/scene/view/detail/scene_view_impl.hpp>
#include <lumis/scene/view/virtual_lights.hpp>

#include <algorithm>
#include <climits>

namespace lumis {
namespace {

void addInputs(PipelineDemand& demand, const std::set<std::string>& inputs)
{
    demand.lights = demand.lights || inputs.count("lights") > 0;
    demand.ambient_sh = demand.ambient_sh || inputs.count("ambient_sh") > 0;
    demand.environment = demand.environment || inputs.count("environment") > 0;
    demand.glossy_environment = demand.glossy_environment || inputs.count("glossy_environment") > 0;
}

glm::dvec3 toGlm(const osg::Vec3d& v) { return {v.x(), v.y(), v.z()}; }

// What a node passes to its children: where it is, whether it is drawn, what it draws with.
struct Inherited {
    osg::Matrixd world;
    bool visible = true;
    const MaterialComponent* material = nullptr; // nullptr: the default material
};

} // namespace

void SceneView::Impl::refresh()
{
    if (!dirty)
        return;
    dirty = false;
    PipelineDemand d;
    if (const auto lambert = doc.materials().find("lambert"); lambert != doc.materials().end())
        addInputs(d, materialInputs(lambert->second, {"SHADOWS"})); // the floor
    std::unordered_map<NodeId, Inherited> inherited;
    inherited.reserve(doc.nodeCount());
    std::set<NodeId> local;
    osg::BoundingBox lit; // every drawn model, in the world
    std::vector<std::pair<NodeId, VirtualLightPose>> lamps;

    doc.forEachNode([&](const Node& n) {
        const auto up = inherited.find(n.parent);
        Inherited here;
        here.world = view_detail::localMatrix(n.transform) * (up != inherited.end() ? up->second.world : osg::Matrixd());
        here.visible = n.visible && (up == inherited.end() || up->second.visible);
        here.material = n.material ? &*n.material : (up != inherited.end() ? up->second.material : nullptr);
        const auto view = nodes.find(n.id);
        if (here.visible && view != nodes.end() && view->second.model) {
            const MaterialComponent fallback{"lambert", {}, {}, {}};
            const MaterialComponent& used = here.material ? *here.material : fallback;
            const auto m = doc.materials().find(used.name);
            if (m != doc.materials().end()) {
                const std::set<std::string> inputs =
                    materialInputs(m->second, view_detail::drawnVariant(m->second, used.variant, used.textures));
                addInputs(d, inputs);
                osg::BoundingBox b; // the model's box in the world: its corners moved
                for (unsigned corner = 0; corner < 8 && view->second.model_box.valid(); ++corner)
                    b.expandBy(view->second.model_box.corner(corner) * here.world);
                lit.expandBy(b);
                if (inputs.count("local_sample") && n.id <= static_cast<NodeId>(INT_MAX)) {
                    LocalSampleRequest request;
                    request.object_id = static_cast<int>(n.id);
                    request.bounds.min = {b.xMin(), b.yMin(), b.zMin()};
                    request.bounds.max = {b.xMax(), b.yMax(), b.zMax()};
                    d.local_samples.push_back(request);
                    local.insert(n.id);
                }
            }
        }
        if (here.visible && n.light) {
            VirtualLightPose pose;
            pose.position = toGlm(osg::Vec3d(0, 0, 0) * here.world);
            pose.forward = toGlm(osg::Matrixd::transform3x3(osg::Vec3d(0, 0, -1), here.world));
            if (const double length = glm::length(pose.forward); length > 0.0)
                pose.forward /= length;
            lamps.emplace_back(n.id, pose);
        }
        inherited.emplace(n.id, here);
    });
    demand = d;

    // A local probe on each model whose material reads a local sample, and on no other.
    for (auto& [id, view] : nodes) {
        const bool wanted = local.count(id) > 0;
        if (wanted == static_cast<bool>(view.probe))
            continue;
        if (wanted) {
            view.probe = std::make_unique<LocalProbe>();
            view.probe->apply(*view.transform->getOrCreateStateSet());
        } else {
            if (osg::StateSet* state = view.transform->getStateSet()) {
                state->removeTextureAttribute(kLocalSampleTextureUnit, view.probe->texture());
                state->removeUniform(kLocalSampleSampler);
            }
            view.probe.reset();
        }
    }

    const glm::dvec3 centre = lit.valid() ? toGlm(lit.center()) : glm::dvec3(0.0);
    lights.clear();
    for (const auto& [id, pose] : lamps)
        if (const std::optional<Light> l = rigLight(*doc.node(id)->light, pose, centre, id))
            lights.push_back(*l);
    std::stable_sort(lights.begin(), lights.end(), [](const Light& a, const Light& b) { return a.irradiance > b.irradiance; });
    ++lights_version;
}

const PipelineDemand& SceneView::demand() const
{
    impl_->refresh();
    return impl_->demand;
}

const std::vector<Light>& SceneView::virtualLights() const
{
    impl_->refresh();
    return impl_->lights;
}

unsigned long long SceneView::lightsVersion() const
{
    impl_->refresh();
    return impl_->lights_version;
}

void SceneView::setLocalSample(NodeId node, const LocalSample* sample)
{
    impl_->refresh();
    const auto it = impl_->nodes.find(node);
    if (it != impl_->nodes.end() && it->second.probe)
        it->second.probe->update(sample);
}

} // namespace lumis
