#include <lumis/scene/document/scene_document.hpp>

#include <lumis/core/error.hpp>
#include <lumis/scene/document/commands.hpp>

#include <exception>
#include <filesystem>
#include <iostream>

namespace lumis {

bool SceneSettings::operator==(const SceneSettings& o) const
{
    const PinholeCamera &a = camera, &b = o.camera;
    const bool same_camera = a.fx == b.fx && a.fy == b.fy && a.cx == b.cx && a.cy == b.cy && a.width == b.width &&
                             a.height == b.height && a.rotation == b.rotation && a.translation == b.translation && a.near == b.near;
    return same_camera && description == o.description && frame == o.frame && panorama == o.panorama &&
           panorama_calibration == o.panorama_calibration &&
           catcher_z == o.catcher_z && catcher_size == o.catcher_size && catcher_albedo == o.catcher_albedo &&
           catcher_composite == o.catcher_composite && catcher_shadow_lights == o.catcher_shadow_lights &&
           real_mesh == o.real_mesh && materials == o.materials && panorama_position == o.panorama_position &&
           estimate == o.estimate && unknown_keys == o.unknown_keys;
}

SceneDocument::SceneDocument(MaterialLibrary library, std::string materials_folder)
    : materials_(std::move(library)), default_materials_folder_(std::move(materials_folder))
{
    if (!materials_.empty())
        library_folder_ = default_materials_folder_;
}

SceneDocument::SceneDocument(SceneDocument&&) noexcept = default;
SceneDocument& SceneDocument::operator=(SceneDocument&&) noexcept = default;
SceneDocument::~SceneDocument() = default;

const Node* SceneDocument::node(NodeId id) const
{
    const auto it = nodes_.find(id);
    return it == nodes_.end() ? nullptr : &it->second;
}

const Node* SceneDocument::findByName(std::string_view name) const
{
    // Depth-first with an explicit stack, stopping at the first match.
    std::vector<NodeId> stack(roots_.rbegin(), roots_.rend());
    while (!stack.empty()) {
        const Node& n = nodes_.at(stack.back());
        stack.pop_back();
        if (n.name == name)
            return &n;
        stack.insert(stack.end(), n.children.rbegin(), n.children.rend());
    }
    return nullptr;
}

void SceneDocument::forEachNode(const std::function<void(const Node&)>& visit) const
{
    std::vector<NodeId> stack(roots_.rbegin(), roots_.rend());
    while (!stack.empty()) {
        const Node& n = nodes_.at(stack.back());
        stack.pop_back();
        visit(n);
        stack.insert(stack.end(), n.children.rbegin(), n.children.rend());
    }
}

std::string SceneDocument::resolvePath(const std::string& asset) const
{
    const std::filesystem::path path = asset;
    const std::filesystem::path folder = std::filesystem::path(file_).parent_path();
    if (path.is_absolute() || folder.empty())
        return asset;
    return (folder / path).string();
}

const std::string& SceneDocument::materialsFolder() const
{
    return library_folder_.empty() ? default_materials_folder_ : library_folder_;
}

int SceneDocument::subscribe(Listener listener)
{
    const int handle = next_listener_++;
    listeners_.emplace(handle, std::move(listener));
    return handle;
}

void SceneDocument::unsubscribe(int handle) { listeners_.erase(handle); }

void SceneDocument::apply(Command& command)
{
    DocumentEdit edit(*this);
    try {
        command.apply(edit);
    } catch (...) {
        deliver(); // what a command changed before it failed still reaches the views
        throw;
    }
    deliver();
}

void SceneDocument::revert(Command& command)
{
    DocumentEdit edit(*this);
    try {
        command.undo(edit);
    } catch (...) {
        deliver();
        throw;
    }
    deliver();
}

void SceneDocument::deliver()
{
    // Listeners may subscribe, unsubscribe or apply commands of their own: take this command's
    // changes first and look each listener up again before calling it.
    std::vector<Change> changes;
    changes.swap(pending_);
    for (const Change& change : changes) {
        std::vector<int> handles;
        for (const auto& entry : listeners_)
            handles.push_back(entry.first);
        for (const int handle : handles) {
            const auto it = listeners_.find(handle);
            if (it == listeners_.end())
                continue;
            try {
                it->second(change);
            } catch (const std::exception& e) {
                listenerFailed(e.what());
            } catch (...) {
                listenerFailed("an exception that is not a std::exception");
            }
        }
    }
}

void SceneDocument::listenerFailed(const std::string& what)
{
    const std::string message = "a scene document listener failed: " + what;
    if (listener_error_)
        listener_error_(message);
    else
        std::cerr << "lumis: " << message << "\n";
}

void SceneDocument::setListenerErrorHandler(ListenerErrorHandler handler) { listener_error_ = std::move(handler); }

void SceneDocument::setFile(std::string file) { file_ = std::move(file); }
void SceneDocument::setUnknownKeys(UnknownKeys keys) { unknown_keys_ = std::move(keys); }
void SceneDocument::setAssetsOutsideFolderAllowed(bool allowed) { allow_outside_ = allowed; }
void SceneDocument::setMaterialLibrary(MaterialLibrary library, std::string folder)
{
    materials_ = std::move(library);
    library_folder_ = std::move(folder);
}
void SceneDocument::assign(SceneSettings settings, std::vector<Node> nodes, NodeId next_id)
{
    std::map<NodeId, Node> by_id;
    std::vector<NodeId> roots;
    for (Node& n : nodes) {
        const std::string who = "node " + std::to_string(n.id);
        if (n.id == kNoNode || n.id >= next_id)
            throw Error(who + ": ids run from 1 to next_id - 1 (" + std::to_string(next_id - 1) + ")");
        if (by_id.count(n.id))
            throw Error(who + ": the id is used twice");
        if (n.parent == kNoNode)
            roots.push_back(n.id);
        else if (!by_id.count(n.parent))
            throw Error(who + ": its parent " + std::to_string(n.parent) + " does not come before it");
        by_id.emplace(n.id, std::move(n));
    }
    std::size_t links = 0;
    for (const auto& [id, n] : by_id)
        for (const NodeId child : n.children) {
            const auto it = by_id.find(child);
            if (it == by_id.end() || it->second.parent != id)
                throw Error("node " + std::to_string(id) + ": child " + std::to_string(child) + " does not name it as its parent");
            ++links;
        }
    if (links + roots.size() != by_id.size())
        throw Error("a node is missing from its parent's children");
    nodes_ = std::move(by_id);
    roots_ = std::move(roots);
    settings_ = std::move(settings);
    next_id_ = next_id;
    retired_.clear();
}

} // namespace lumis
