// The scene view's graph: built once from the document, then each change applied to the part of
// the graph it names (docs/rendering.md, "The scene view").
#include <lumis/scene/view/scene_view.hpp>

#include <lumis/core/error.hpp>
#include <lumis/scene/document/detail/document_checks.hpp>
#include <lumis/scene/materials/detail/material_textures.hpp>
#include <lumis/scene/materials/material_program.hpp>
#include <lumis/scene/nodes/horizontal_plane.hpp>
#include <lumis/scene/nodes/shadow_maps.hpp>
#include <lumis/scene/view/detail/scene_view_impl.hpp>

#include <osg/ComputeBoundsVisitor>

#include <algorithm>

namespace lumis {

using document_detail::describe;
using view_detail::drawnVariant;
using view_detail::localMatrix;

namespace {

constexpr const char* kDefaultMaterial = "lambert"; // models without a material; the catcher floor
const std::set<std::string> kFloorVariant = {"SHADOWS"};

unsigned visibleMask(bool visible) { return visible ? ~0u : 0u; }

osg::BoundingBox boxOf(osg::Node& model)
{
    osg::ComputeBoundsVisitor bounds;
    model.accept(bounds);
    return bounds.getBoundingBox();
}

} // namespace

void SceneView::Impl::problem(const std::string& what)
{
    if (strict)
        throw Error(what);
    if (problems.size() >= kMaxProblems)
        problems.erase(problems.begin());
    problems.push_back(what);
}

const MaterialDefinition* SceneView::Impl::definition(const std::string& name, const std::string& who)
{
    const auto it = doc.materials().find(name);
    if (it != doc.materials().end())
        return &it->second;
    problem((doc.file().empty() ? std::string() : doc.file() + ": ") + who + ": no material '" + name + "' in " +
            doc.materialsFolder());
    return nullptr;
}

void SceneView::Impl::build()
{
    virtual_root = new osg::Group;
    virtual_root->setName("lumis SceneView");
    virtual_root->setNodeMask(kCastsShadowMask | kReceivesShadowMask);
    floor = new osg::Geode;
    floor->setName("lumis catcher floor");
    floor->setNodeMask(kReceivesShadowMask);
    applySettings(true);
    doc.forEachNode([&](const Node& n) { addNode(n); });
}

void SceneView::Impl::rebuildRootState()
{
    // What a model without a material (here or above) draws with.
    osg::ref_ptr<osg::StateSet> state = new osg::StateSet;
    if (const MaterialDefinition* m = definition(kDefaultMaterial, "the default material")) {
        state->setAttributeAndModes(programs.get(*m, drawnVariant(*m, {}), stats.programs_built));
        applyParameters(*state, *m, resolveParameters(*m, {}, "the default material"));
        stats.uniforms_set += static_cast<int>(m->parameters.size());
    }
    virtual_root->setStateSet(state);
}

// The settings the view draws: the catcher floor, and the material library every program is
// built from (another folder rebuilds every node's state).
void SceneView::Impl::applySettings(bool force)
{
    const SceneSettings& s = doc.settings();
    const bool library_changed = force || doc.materialsFolder() != library_folder;
    if (library_changed) {
        library_folder = doc.materialsFolder();
        programs.clear();
        rebuildRootState();
        for (auto& [id, view] : nodes)
            if (const Node* n = doc.node(id))
                rebuildState(*n, view);
    }
    if (force || s.catcher_z != settings.catcher_z || s.catcher_size != settings.catcher_size) {
        const osg::ref_ptr<osg::Geode> plane = makeHorizontalPlane(s.catcher_z, s.catcher_size);
        floor->removeDrawables(0, floor->getNumDrawables());
        for (unsigned i = 0; i < plane->getNumDrawables(); ++i)
            floor->addDrawable(plane->getDrawable(i));
        ++stats.floors_built;
    }
    const MaterialDefinition* lambert = definition(kDefaultMaterial, "the catcher floor");
    if (lambert && (library_changed || s.catcher_albedo != settings.catcher_albedo)) {
        const glm::dvec3& a = s.catcher_albedo.rgb;
        const auto values = resolveParameters(*lambert, {{"albedo", {a.x, a.y, a.z}}}, "settings.catcher");
        if (library_changed) {
            osg::ref_ptr<osg::StateSet> state = new osg::StateSet;
            state->setAttributeAndModes(programs.get(*lambert, kFloorVariant, stats.programs_built));
            applyParameters(*state, *lambert, values);
            stats.uniforms_set += static_cast<int>(lambert->parameters.size());
            floor->setStateSet(state);
        } else if (const MaterialParameter* albedo = lambert->find("albedo")) {
            applyParameter(*floor->getOrCreateStateSet(), *albedo, values.at("albedo"));
            ++stats.uniforms_set;
        }
    }
    settings = s;
}

osg::Group* SceneView::Impl::groupOf(NodeId parent) const
{
    if (parent == kNoNode)
        return virtual_root.get();
    const auto it = nodes.find(parent);
    return it == nodes.end() ? nullptr : it->second.transform.get();
}

// Where a node's transform goes among its parent's children: after the parent's model, among
// the siblings the view has built, in the document's order.
unsigned SceneView::Impl::insertIndex(const Node& node) const
{
    const Node* parent = doc.node(node.parent);
    const std::vector<NodeId>& siblings = parent ? parent->children : doc.roots();
    unsigned index = 0;
    if (parent) {
        const auto it = nodes.find(parent->id);
        if (it != nodes.end() && it->second.model)
            index = 1;
    }
    for (const NodeId sibling : siblings) {
        if (sibling == node.id)
            break;
        index += nodes.count(sibling) ? 1u : 0u;
    }
    return index;
}

void SceneView::Impl::addNode(const Node& n)
{
    if (nodes.count(n.id))
        return;
    osg::Group* parent = groupOf(n.parent);
    if (!parent) {
        problem(describe(n) + ": its parent " + std::to_string(n.parent) + " is not in the view");
        return;
    }
    ViewNode& view = nodes[n.id];
    view.transform = new osg::MatrixTransform;
    view.transform->setName(n.name);
    view.transform->setMatrix(localMatrix(n.transform));
    ++stats.matrices_set;
    view.transform->setNodeMask(visibleMask(n.visible));
    ++stats.masks_set;
    setModel(n, view);
    rebuildState(n, view);
    parent->insertChild(insertIndex(n), view.transform.get());
    ++stats.nodes_built;
    dirty = true;
}

void SceneView::Impl::removeNode(NodeId id)
{
    const auto it = nodes.find(id);
    if (it == nodes.end())
        return;
    ViewNode& view = it->second;
    // Children are removed first (Change::NodeRemoved), so only the node itself goes.
    while (view.transform->getNumParents() > 0)
        view.transform->getParent(0)->removeChild(view.transform.get());
    if (!view.model_path.empty())
        models.release(view.model_path);
    nodes.erase(it);
    ++stats.nodes_removed;
    dirty = true;
}

void SceneView::Impl::reparent(const Node& n)
{
    const auto it = nodes.find(n.id);
    osg::Group* parent = groupOf(n.parent);
    if (it == nodes.end() || !parent)
        return;
    osg::ref_ptr<osg::MatrixTransform> transform = it->second.transform;
    while (transform->getNumParents() > 0)
        transform->getParent(0)->removeChild(transform.get());
    parent->insertChild(insertIndex(n), transform.get());
    ++stats.nodes_moved;
    dirty = true;
}

void SceneView::Impl::setModel(const Node& n, ViewNode& view)
{
    const std::string path = n.model ? doc.resolvePath(n.model->path) : std::string();
    osg::ref_ptr<osg::Node> model;
    try {
        if (!path.empty() && path == view.model_path) {
            // The same file set again: read it anew (it may have changed) for every node using it.
            model = models.reload(path, stats.models_loaded);
            for (auto& [id, other] : nodes)
                if (other.model_path == path && other.model) {
                    other.transform->replaceChild(other.model.get(), model.get());
                    other.model = model;
                    other.model_box = boxOf(*model);
                }
            dirty = true;
            return;
        }
        if (!path.empty())
            model = models.acquire(path, stats.models_loaded);
    } catch (const Error& e) {
        problem(describe(n) + " model: " + e.what());
        model = nullptr;
    }
    if (view.model) {
        view.transform->removeChild(view.model.get());
        models.release(view.model_path);
    }
    view.model = model;
    view.model_path = model ? path : std::string();
    view.model_box = model ? boxOf(*model) : osg::BoundingBox();
    if (model)
        view.transform->insertChild(0, model.get());
    dirty = true;
}

// The node's StateSet from scratch: its material's program and every parameter uniform, and its
// local probe. A node with neither has none (it draws with its parent's state).
void SceneView::Impl::rebuildState(const Node& n, ViewNode& view)
{
    view.material.reset();
    osg::ref_ptr<osg::StateSet> state;
    if (n.material) {
        if (const MaterialDefinition* m = definition(n.material->name, describe(n) + " material")) {
            try {
                checkTextureSlots(*m, n.material->textures, describe(n) + " material.textures");
                osg::ref_ptr<osg::StateSet> built = new osg::StateSet;
                built->setAttributeAndModes(
                    programs.get(*m, drawnVariant(*m, n.material->variant, n.material->textures), stats.programs_built));
                applyParameters(*built, *m, resolveParameters(*m, n.material->parameters, describe(n) + " material.parameters"));
                stats.uniforms_set += static_cast<int>(m->parameters.size());
                state = built;
                view.material = n.material;
            } catch (const Error& e) {
                problem(describe(n) + " material: " + e.what());
            }
            if (state)
                applyTextures(n, *m, *state);
        }
    }
    if (view.probe) {
        if (!state)
            state = new osg::StateSet;
        view.probe->apply(*state);
    }
    view.transform->setStateSet(state.get());
    dirty = true;
}

// The images of the node's texture slots on its state, over its model's own. A file that cannot
// be read is a problem naming the node, the slot and the file; the slot keeps its default (flat
// normal, white) and the rest of the material is drawn.
void SceneView::Impl::applyTextures(const Node& n, const MaterialDefinition& m, osg::StateSet& state)
{
    for (const auto& [slot, path] : n.material->textures) {
        const MaterialTextureSlot* found = m.findTexture(slot);
        if (!found)
            continue; // checkTextureSlots said so
        try {
            const osg::ref_ptr<osg::Texture2D> texture =
                slot_textures.get(doc.resolvePath(path), found->color_space, textures_loaded);
            material_detail::applySlotTexture(state, *found, texture.get());
        } catch (const Error& e) {
            problem(describe(n) + " material.textures." + slot + ": " + e.what());
        }
    }
}

// A material change: the same material with another variant swaps the program; other
// parameters write their uniforms; another material (or none), or other textures, rebuild the
// state (a texture's slot may switch a define, and a cleared slot falls back to the default).
void SceneView::Impl::setMaterial(const Node& n, ViewNode& view)
{
    osg::StateSet* state = view.transform->getStateSet();
    if (!n.material || !view.material || !state || n.material->name != view.material->name ||
        n.material->textures != view.material->textures) {
        rebuildState(n, view);
        return;
    }
    const MaterialDefinition* m = definition(n.material->name, describe(n) + " material");
    if (!m)
        return;
    try {
        if (n.material->variant != view.material->variant) {
            state->setAttributeAndModes(
                programs.get(*m, drawnVariant(*m, n.material->variant, n.material->textures), stats.programs_built));
            view.material->variant = n.material->variant;
        }
    } catch (const Error& e) {
        problem(describe(n) + " material: " + e.what());
    }
    for (const MaterialParameter& p : m->parameters) {
        const auto now = n.material->parameters.find(p.name);
        const auto was = view.material->parameters.find(p.name);
        const bool same = (now == n.material->parameters.end()) == (was == view.material->parameters.end()) &&
                          (now == n.material->parameters.end() || now->second == was->second);
        if (!same)
            setParameter(n, view, p.name);
    }
    dirty = true;
}

void SceneView::Impl::setParameter(const Node& n, ViewNode& view, const std::string& key)
{
    osg::StateSet* state = view.transform->getStateSet();
    if (!n.material || !view.material || !state || n.material->name != view.material->name) {
        rebuildState(n, view);
        return;
    }
    const MaterialDefinition* m = definition(n.material->name, describe(n) + " material");
    const MaterialParameter* p = m ? m->find(key) : nullptr;
    if (!p)
        return;
    ParameterValue value = p->default_value;
    const auto set = n.material->parameters.find(key);
    try {
        if (set != n.material->parameters.end())
            value = resolveParameters(*m, {{key, set->second}}, describe(n) + " material.parameters").at(key);
    } catch (const Error& e) {
        problem(describe(n) + " material: " + e.what());
        return;
    }
    applyParameter(*state, *p, value);
    ++stats.uniforms_set;
    if (set != n.material->parameters.end())
        view.material->parameters[key] = set->second;
    else
        view.material->parameters.erase(key);
}

void SceneView::Impl::onChange(const Change& change)
{
    if (change.kind == ChangeKind::Settings) {
        applySettings(false);
        dirty = true;
        return;
    }
    if (change.kind == ChangeKind::NodeRemoved) {
        removeNode(change.node);
        return;
    }
    const Node* n = doc.node(change.node);
    if (!n)
        return; // gone again later in the same command: its NodeRemoved follows
    if (change.kind == ChangeKind::NodeAdded) {
        addNode(*n);
        return;
    }
    const auto it = nodes.find(n->id);
    if (it == nodes.end())
        return;
    ViewNode& view = it->second;
    switch (change.kind) {
    case ChangeKind::Reparented: reparent(*n); break;
    case ChangeKind::Renamed: view.transform->setName(n->name); break;
    case ChangeKind::Transform:
        view.transform->setMatrix(localMatrix(n->transform));
        ++stats.matrices_set;
        dirty = true;
        break;
    case ChangeKind::Visibility:
        view.transform->setNodeMask(visibleMask(n->visible));
        ++stats.masks_set;
        dirty = true;
        break;
    case ChangeKind::Model: setModel(*n, view); break;
    case ChangeKind::Material: setMaterial(*n, view); break;
    case ChangeKind::Parameter: setParameter(*n, view, change.key); break;
    case ChangeKind::Light: dirty = true; break;
    case ChangeKind::Script:
    case ChangeKind::Property: break; // behaviours, not drawing
    case ChangeKind::NodeAdded:
    case ChangeKind::NodeRemoved:
    case ChangeKind::Settings: break; // handled above
    }
}

// ---- SceneView

SceneView::SceneView(const SceneDocument& document, SceneDocument* follow) : impl_(std::make_unique<Impl>(document, follow))
{
    Impl& s = *impl_;
    s.build();
    s.refresh();
    s.strict = false;
    if (follow)
        s.subscription = follow->subscribe([impl = impl_.get()](const Change& change) {
            // A listener must not throw (the document has changed already): what fails is kept
            // in problems() and the node is drawn without it.
            try {
                impl->onChange(change);
            } catch (const std::exception& e) {
                impl->problem(std::string("scene view: ") + e.what());
            }
        });
}

SceneView::SceneView(SceneDocument& document) : SceneView(document, &document) {}

std::unique_ptr<SceneView> SceneView::snapshot(const SceneDocument& document)
{
    return std::unique_ptr<SceneView>(new SceneView(document, nullptr));
}

SceneView::~SceneView()
{
    if (impl_->follow)
        impl_->follow->unsubscribe(impl_->subscription);
}

osg::Group* SceneView::virtualRoot() const { return impl_->virtual_root.get(); }
osg::Geode* SceneView::realRoot() const { return impl_->floor.get(); }

osg::MatrixTransform* SceneView::transformOf(NodeId id) const
{
    const auto it = impl_->nodes.find(id);
    return it == impl_->nodes.end() ? nullptr : it->second.transform.get();
}

osg::Node* SceneView::modelOf(NodeId id) const
{
    const auto it = impl_->nodes.find(id);
    return it == impl_->nodes.end() ? nullptr : it->second.model.get();
}

const SceneViewStats& SceneView::stats() const { return impl_->stats; }
void SceneView::resetStats() { impl_->stats = {}; }
const std::vector<std::string>& SceneView::problems() const { return impl_->problems; }
void SceneView::clearProblems() { impl_->problems.clear(); }

} // namespace lumis
