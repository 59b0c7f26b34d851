// DocumentEdit: the checked operations every command changes a document with. Each checks all
// of its input first and changes nothing when it throws.
#include <lumis/scene/document/scene_document.hpp>

#include <lumis/core/error.hpp>
#include <lumis/scene/document/detail/document_checks.hpp>

#include <algorithm>
#include <unordered_set>

namespace lumis {

using document_detail::describe;

namespace {

[[noreturn]] void fail(const std::string& what) { throw Error(what); }

std::vector<NodeId>& siblings(std::map<NodeId, Node>& nodes, std::vector<NodeId>& roots, NodeId parent)
{
    return parent == kNoNode ? roots : nodes.at(parent).children;
}

// Levels from the root down to `id` (a root is at depth 1; kNoNode at 0).
int depthOf(const std::map<NodeId, Node>& nodes, NodeId id)
{
    int depth = 0;
    for (; id != kNoNode; id = nodes.at(id).parent)
        ++depth;
    return depth;
}

// Levels of the subtree under `id`, itself included.
int heightOf(const std::map<NodeId, Node>& nodes, NodeId id)
{
    int height = 0;
    for (const NodeId child : nodes.at(id).children)
        height = std::max(height, heightOf(nodes, child));
    return height + 1;
}

int modelCount(const std::map<NodeId, Node>& nodes)
{
    return static_cast<int>(std::count_if(nodes.begin(), nodes.end(), [](const auto& e) { return e.second.model.has_value(); }));
}

void checkModelLimit(int models)
{
    if (models > kMaxSceneDocumentModels)
        fail(std::to_string(models) + " nodes with a model, more than " + std::to_string(kMaxSceneDocumentModels) +
             " (kMaxSceneDocumentModels)");
}

void checkDepth(int depth, const std::string& what)
{
    if (depth > kMaxSceneDocumentTreeDepth)
        fail(what + ": the tree would be " + std::to_string(depth) + " levels deep, more than " +
             std::to_string(kMaxSceneDocumentTreeDepth) + " (kMaxSceneDocumentTreeDepth)");
}

} // namespace

const Node& DocumentEdit::node(NodeId id) const
{
    const Node* n = doc_.node(id);
    if (!n)
        fail("no node " + std::to_string(id) + " in the document" +
             (doc_.retired_.count(id) ? " (it was removed)" : ""));
    return *n;
}

void DocumentEdit::setTransform(NodeId id, const Transform& transform)
{
    const Node& n = node(id);
    document_detail::checkTransform(transform, describe(n) + " transform");
    doc_.nodes_.at(id).transform = transform;
    doc_.pending_.push_back({ChangeKind::Transform, id, {}});
}

void DocumentEdit::setVisible(NodeId id, bool visible)
{
    node(id);
    doc_.nodes_.at(id).visible = visible;
    doc_.pending_.push_back({ChangeKind::Visibility, id, {}});
}

void DocumentEdit::rename(NodeId id, const std::string& name, const std::string& description)
{
    const Node& n = node(id);
    document_detail::checkText(name, describe(n) + " name");
    document_detail::checkText(description, describe(n) + " description");
    Node& m = doc_.nodes_.at(id);
    m.name = name;
    m.description = description;
    doc_.pending_.push_back({ChangeKind::Renamed, id, {}});
}

void DocumentEdit::setModel(NodeId id, const std::optional<ModelComponent>& model)
{
    const Node& n = node(id);
    if (model) {
        document_detail::checkAssetPath(model->path, doc_.allow_outside_, describe(n) + " model.path");
        if (!n.model)
            checkModelLimit(modelCount(doc_.nodes_) + 1);
    }
    doc_.nodes_.at(id).model = model;
    doc_.pending_.push_back({ChangeKind::Model, id, {}});
}

void DocumentEdit::setMaterial(NodeId id, const std::optional<MaterialComponent>& material)
{
    const Node& n = node(id);
    if (material) {
        document_detail::checkMaterial(*material, doc_.materials_, doc_.materialsFolder(), describe(n) + " material");
        document_detail::checkMaterialTextures(*material, doc_.allow_outside_, describe(n) + " material");
    }
    doc_.nodes_.at(id).material = material;
    doc_.pending_.push_back({ChangeKind::Material, id, {}});
}

void DocumentEdit::setParameter(NodeId id, const std::string& parameter, const std::optional<std::vector<double>>& value)
{
    const Node& n = node(id);
    if (!n.material)
        fail(describe(n) + " has no material, so no parameter '" + parameter.substr(0, 80) + "'");
    MaterialComponent material = *n.material;
    if (value)
        material.parameters[parameter] = *value;
    else
        material.parameters.erase(parameter);
    document_detail::checkMaterial(material, doc_.materials_, doc_.materialsFolder(), describe(n) + " material");
    if (!value && !doc_.materials_.at(material.name).find(parameter)) // resetting a name the schema lacks
        fail(describe(n) + " material.parameters." + parameter.substr(0, 80) + ": material '" + material.name +
             "' has no parameter '" + parameter.substr(0, 80) + "'");
    doc_.nodes_.at(id).material = std::move(material);
    doc_.pending_.push_back({ChangeKind::Parameter, id, parameter});
}

void DocumentEdit::setScript(NodeId id, const std::optional<ScriptComponent>& script)
{
    const Node& n = node(id);
    if (script)
        document_detail::checkScript(*script, doc_.allow_outside_, [&](NodeId other) { return other < doc_.next_id_; },
                                     describe(n) + " script");
    doc_.nodes_.at(id).script = script;
    doc_.pending_.push_back({ChangeKind::Script, id, {}});
}

void DocumentEdit::setProperty(NodeId id, const std::string& property, const std::optional<PropertyValue>& value)
{
    const Node& n = node(id);
    if (!n.script)
        fail(describe(n) + " has no script, so no property '" + property.substr(0, 80) + "'");
    ScriptComponent script = *n.script;
    if (value)
        script.properties[property] = *value;
    else
        script.properties.erase(property);
    document_detail::checkPropertyName(property, describe(n) + " script.properties");
    document_detail::checkScript(script, doc_.allow_outside_, [&](NodeId other) { return other < doc_.next_id_; },
                                 describe(n) + " script");
    doc_.nodes_.at(id).script = std::move(script);
    doc_.pending_.push_back({ChangeKind::Property, id, property});
}

void DocumentEdit::setLight(NodeId id, const std::optional<VirtualLightComponent>& light)
{
    const Node& n = node(id);
    if (light)
        document_detail::checkLight(*light, describe(n) + " light");
    doc_.nodes_.at(id).light = light;
    doc_.pending_.push_back({ChangeKind::Light, id, {}});
}

void DocumentEdit::setSettings(const SceneSettings& settings)
{
    document_detail::checkSettings(settings, doc_.allow_outside_, "settings");
    const std::string folder = settings.materials.empty() ? doc_.default_materials_folder_ : doc_.resolvePath(settings.materials);
    if (folder != doc_.library_folder_) {
        // Another folder: every material in use must be in it (and fit its schema) before it is taken.
        MaterialLibrary library;
        try {
            library = loadMaterialLibrary(folder);
        } catch (const Error& e) {
            fail(std::string("settings.materials: ") + e.what());
        }
        for (const auto& [id, n] : doc_.nodes_)
            if (n.material)
                document_detail::checkMaterial(*n.material, library, folder, describe(n) + " material");
        doc_.materials_ = std::move(library);
        doc_.library_folder_ = folder;
    }
    doc_.settings_ = settings;
    doc_.pending_.push_back({ChangeKind::Settings, kNoNode, {}});
}

NodeId DocumentEdit::newId()
{
    const NodeId id = doc_.next_id_++;
    doc_.retired_.insert(id); // handed out and not in the document: insert() takes it, nothing else will
    return id;
}

void DocumentEdit::insert(std::vector<Node> subtree, NodeId parent, std::size_t index)
{
    if (subtree.empty())
        fail("insert: no node given");
    if (parent != kNoNode)
        node(parent);
    if (doc_.nodes_.size() + subtree.size() > static_cast<std::size_t>(kMaxSceneDocumentNodes))
        fail(std::to_string(doc_.nodes_.size() + subtree.size()) + " nodes, more than " + std::to_string(kMaxSceneDocumentNodes) +
             " (kMaxSceneDocumentNodes)");
    subtree[0].parent = parent;
    // Ids: fresh, or retired by remove(); each once. Parents come before their children.
    std::map<NodeId, std::size_t> position;
    for (std::size_t k = 0; k < subtree.size(); ++k) {
        const Node& n = subtree[k];
        if (n.id == kNoNode)
            fail("insert: node " + std::to_string(k) + " of the subtree has no id (0)");
        if (doc_.nodes_.count(n.id) || position.count(n.id))
            fail("insert: " + describe(n) + ": the id is already in use");
        if (n.id < doc_.next_id_ && !doc_.retired_.count(n.id))
            fail("insert: " + describe(n) + ": id " + std::to_string(n.id) + " was handed out before (ids are never reused)");
        if (k > 0 && !position.count(n.parent))
            fail("insert: " + describe(n) + ": its parent " + std::to_string(n.parent) + " is not before it in the subtree");
        position[n.id] = k;
    }
    // Children lists and parent links must agree.
    std::size_t links = 0;
    for (const Node& n : subtree) {
        std::unordered_set<NodeId> seen;
        for (const NodeId child : n.children) {
            const auto it = position.find(child);
            if (it == position.end() || subtree[it->second].parent != n.id || !seen.insert(child).second || it->second == 0)
                fail("insert: " + describe(n) + ": child " + std::to_string(child) + " does not name it as its parent");
            ++links;
        }
    }
    if (links != subtree.size() - 1)
        fail("insert: a node of the subtree is missing from its parent's children");
    int height = 1;
    std::map<NodeId, int> level;
    for (const Node& n : subtree) {
        level[n.id] = n.parent == parent ? 1 : level[n.parent] + 1;
        height = std::max(height, level[n.id]);
    }
    checkDepth(depthOf(doc_.nodes_, parent) + height, "insert: " + describe(subtree[0]));
    int models = modelCount(doc_.nodes_);
    const auto exists = [&](NodeId other) { return other < doc_.next_id_ || position.count(other) > 0; };
    for (const Node& n : subtree) {
        const std::string who = describe(n);
        document_detail::checkText(n.name, who + " name");
        document_detail::checkText(n.description, who + " description");
        document_detail::checkTransform(n.transform, who + " transform");
        if (n.model) {
            document_detail::checkAssetPath(n.model->path, doc_.allow_outside_, who + " model.path");
            checkModelLimit(++models);
        }
        if (n.material) {
            document_detail::checkMaterial(*n.material, doc_.materials_, doc_.materialsFolder(), who + " material");
            document_detail::checkMaterialTextures(*n.material, doc_.allow_outside_, who + " material");
        }
        if (n.script)
            document_detail::checkScript(*n.script, doc_.allow_outside_, exists, who + " script");
        if (n.light)
            document_detail::checkLight(*n.light, who + " light");
    }
    // Everything checked: insert.
    std::vector<NodeId>& list = siblings(doc_.nodes_, doc_.roots_, parent);
    list.insert(list.begin() + static_cast<std::ptrdiff_t>(std::min(index, list.size())), subtree[0].id);
    for (Node& n : subtree) {
        const NodeId id = n.id;
        doc_.next_id_ = std::max(doc_.next_id_, id + 1);
        doc_.retired_.erase(id);
        doc_.nodes_.emplace(id, std::move(n));
        doc_.pending_.push_back({ChangeKind::NodeAdded, id, {}});
    }
}

DocumentEdit::Removed DocumentEdit::remove(NodeId id)
{
    const Node& root = node(id);
    Removed removed;
    removed.parent = root.parent;
    std::vector<NodeId>& list = siblings(doc_.nodes_, doc_.roots_, root.parent);
    removed.index = static_cast<std::size_t>(std::find(list.begin(), list.end(), id) - list.begin());
    // Depth-first, parents first (as insert takes it back).
    std::vector<NodeId> stack{id};
    while (!stack.empty()) {
        const Node& n = doc_.nodes_.at(stack.back());
        stack.pop_back();
        removed.subtree.push_back(n);
        stack.insert(stack.end(), n.children.rbegin(), n.children.rend());
    }
    list.erase(list.begin() + static_cast<std::ptrdiff_t>(removed.index));
    // Children before parents: a view drops the leaves first.
    for (auto it = removed.subtree.rbegin(); it != removed.subtree.rend(); ++it) {
        doc_.nodes_.erase(it->id);
        doc_.retired_.insert(it->id);
        doc_.pending_.push_back({ChangeKind::NodeRemoved, it->id, {}});
    }
    return removed;
}

void DocumentEdit::reparent(NodeId id, NodeId parent, std::size_t index)
{
    const Node& n = node(id);
    if (parent != kNoNode) {
        const Node& p = node(parent);
        for (NodeId up = parent; up != kNoNode; up = doc_.nodes_.at(up).parent)
            if (up == id)
                fail("cannot move " + describe(n) + " under " + describe(p) + ": " +
                     (parent == id ? "a node cannot be its own parent" : "that node is inside it (a cycle)"));
    }
    checkDepth(depthOf(doc_.nodes_, parent) + heightOf(doc_.nodes_, id), "cannot move " + describe(n));
    std::vector<NodeId>& old_list = siblings(doc_.nodes_, doc_.roots_, n.parent);
    old_list.erase(std::find(old_list.begin(), old_list.end(), id));
    std::vector<NodeId>& new_list = siblings(doc_.nodes_, doc_.roots_, parent);
    new_list.insert(new_list.begin() + static_cast<std::ptrdiff_t>(std::min(index, new_list.size())), id);
    doc_.nodes_.at(id).parent = parent;
    doc_.pending_.push_back({ChangeKind::Reparented, id, {}});
}

} // namespace lumis
