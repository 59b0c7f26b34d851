#include <editor/core/scene_tree_ops.hpp>

#include <editor/core/detail/one_step.hpp>
#include <editor/core/transform_math.hpp>

#include <lumis/core/error.hpp>

#include <glm/matrix.hpp>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>
#include <set>

namespace lumis::editor {

namespace fs = std::filesystem;
using detail::asOneStep;

namespace {

constexpr std::size_t kAtEnd = static_cast<std::size_t>(-1);

std::string describe(const SceneDocument& doc, NodeId id)
{
    const Node* n = doc.node(id);
    if (!n)
        return "node " + std::to_string(id);
    return n->name.empty() ? "node " + std::to_string(id) : "'" + n->name + "'";
}

const Node& require(const SceneDocument& doc, NodeId id)
{
    const Node* n = doc.node(id);
    if (!n)
        throw Error("node " + std::to_string(id) + " is not in the document");
    return *n;
}

bool isBelow(const SceneDocument& doc, NodeId node, NodeId ancestor)
{
    for (NodeId up = node; up != kNoNode; up = doc.node(up)->parent)
        if (up == ancestor)
            return true;
    return false;
}

// The given nodes without those below another given one, in the order given, checked.
std::vector<NodeId> topLevel(const SceneDocument& doc, const std::vector<NodeId>& nodes)
{
    for (NodeId id : nodes)
        require(doc, id);
    std::vector<NodeId> out;
    for (NodeId id : nodes) {
        const bool covered = std::any_of(nodes.begin(), nodes.end(), [&](NodeId other) {
            return other != id && isBelow(doc, doc.node(id)->parent, other);
        });
        if (!covered && std::find(out.begin(), out.end(), id) == out.end())
            out.push_back(id);
    }
    return out;
}

// A copy of a node for AddNode: a fresh id (AddNode keeps a non-zero id, for its redo).
Node freshCopy(const Node& original)
{
    Node copy = original;
    copy.id = kNoNode;
    copy.parent = kNoNode;
    copy.children.clear();
    return copy;
}

NodeId execute(CommandStack& stack, std::unique_ptr<AddNode> add)
{
    AddNode* raw = add.get();
    stack.execute(std::move(add));
    return raw->id(); // the stack keeps the command; its id is set once applied
}

const std::vector<NodeId>& siblingsOf(const SceneDocument& doc, NodeId parent)
{
    return parent == kNoNode ? doc.roots() : doc.node(parent)->children;
}

std::size_t indexIn(const std::vector<NodeId>& list, NodeId id)
{
    return static_cast<std::size_t>(std::find(list.begin(), list.end(), id) - list.begin());
}

int depthOf(const SceneDocument& doc, NodeId id) // a root: 1
{
    int depth = 0;
    for (NodeId up = id; up != kNoNode; up = doc.node(up)->parent)
        ++depth;
    return depth;
}

int heightOf(const SceneDocument& doc, NodeId id) // a leaf: 1
{
    int height = 0;
    for (NodeId child : doc.node(id)->children)
        height = std::max(height, heightOf(doc, child));
    return height + 1;
}

} // namespace

std::string copyName(const SceneDocument& document, const std::string& name)
{
    std::string base = name;
    int number = 2;
    const std::size_t space = name.find_last_of(' ');
    if (space != std::string::npos && space + 1 < name.size() && name.size() - space <= 10 &&
        std::all_of(name.begin() + static_cast<std::ptrdiff_t>(space) + 1, name.end(),
                    [](unsigned char c) { return std::isdigit(c); })) {
        base = name.substr(0, space);
        number = std::stoi(name.substr(space + 1)) + 1;
    }
    while (document.findByName(base + " " + std::to_string(number)))
        ++number;
    return base + " " + std::to_string(number);
}

std::vector<NodeId> duplicateNodes(CommandStack& stack, const SceneDocument& document, const std::vector<NodeId>& nodes)
{
    const std::vector<NodeId> roots = topLevel(document, nodes);
    std::vector<NodeId> copies;
    asOneStep(stack, [&] {
        std::map<NodeId, NodeId> copy_of;
        std::vector<NodeId> copied; // every new node
        for (NodeId root : roots) {
            const Node& original = *document.node(root);
            Node copy = freshCopy(original);
            copy.name = copyName(document, original.name.empty() ? "node" : original.name);
            const std::size_t index = indexIn(siblingsOf(document, original.parent), root) + 1;
            const NodeId root_copy = execute(stack, std::make_unique<AddNode>(std::move(copy), original.parent, index));
            copy_of[root] = root_copy;
            copied.push_back(root_copy);
            copies.push_back(root_copy);
            // Descendants, parents first, each after its siblings: the same order below the copy.
            std::vector<NodeId> pending(original.children.begin(), original.children.end());
            for (std::size_t i = 0; i < pending.size(); ++i) {
                const Node& n = *document.node(pending[i]);
                copy_of[n.id] = execute(stack, std::make_unique<AddNode>(freshCopy(n), copy_of.at(n.parent)));
                copied.push_back(copy_of[n.id]);
                pending.insert(pending.end(), n.children.begin(), n.children.end());
            }
        }
        // References inside a copied subtree follow it to the copies (collected first: each
        // SetProperty changes the properties being read).
        std::vector<std::unique_ptr<Command>> retarget;
        for (NodeId id : copied) {
            const Node& n = *document.node(id);
            if (!n.script)
                continue;
            for (const auto& [key, value] : n.script->properties) {
                const auto* ref = std::get_if<NodeRef>(&value);
                const auto target = ref ? copy_of.find(ref->id) : copy_of.end();
                if (target != copy_of.end())
                    retarget.push_back(std::make_unique<SetProperty>(id, key, PropertyValue{NodeRef{target->second}}));
            }
        }
        for (auto& command : retarget)
            stack.execute(std::move(command));
    });
    return copies;
}

void deleteNodes(CommandStack& stack, const SceneDocument& document, const std::vector<NodeId>& nodes)
{
    const std::vector<NodeId> roots = topLevel(document, nodes);
    asOneStep(stack, [&] {
        for (NodeId id : roots)
            stack.execute(std::make_unique<RemoveNode>(id));
    });
}

void renameNode(CommandStack& stack, NodeId node, const std::string& name)
{
    stack.execute(std::make_unique<Rename>(node, name));
}

void setNodeVisible(CommandStack& stack, NodeId node, bool visible)
{
    stack.execute(std::make_unique<SetVisible>(node, visible));
}

std::string reparentRefusal(const SceneDocument& document, NodeId dragged, NodeId target, DropPlace place)
{
    if (!document.node(dragged))
        return "node " + std::to_string(dragged) + " is not in the document";
    if (target == kNoNode) {
        if (place != DropPlace::Into)
            return "nothing to drop " + describe(document, dragged) + " before or after";
    } else if (!document.node(target)) {
        return "node " + std::to_string(target) + " is not in the document";
    }
    if (target == dragged)
        return "cannot drop " + describe(document, dragged) + " onto itself";
    const NodeId parent = place == DropPlace::Into ? target : document.node(target)->parent;
    if (parent != kNoNode && isBelow(document, parent, dragged))
        return "cannot move " + describe(document, dragged) + " into its own subtree (" + describe(document, parent) +
               " is inside it)";
    const int depth = (parent == kNoNode ? 0 : depthOf(document, parent)) + heightOf(document, dragged);
    if (depth > kMaxSceneDocumentTreeDepth)
        return "cannot move " + describe(document, dragged) + " there: the tree would be " + std::to_string(depth) +
               " levels deep (at most " + std::to_string(kMaxSceneDocumentTreeDepth) + ")";
    return {};
}

bool reparentByDrop(CommandStack& stack, const SceneDocument& document, NodeId dragged, NodeId target, DropPlace place,
                    bool keep_world)
{
    const std::string refusal = reparentRefusal(document, dragged, target, place);
    if (!refusal.empty())
        throw Error(refusal);
    NodeId parent = target;
    std::size_t index = kAtEnd;
    if (place != DropPlace::Into) {
        parent = document.node(target)->parent;
        const std::vector<NodeId>& list = siblingsOf(document, parent);
        index = indexIn(list, target) + (place == DropPlace::After ? 1 : 0);
        // Reparent counts the index without the dragged node in the list.
        const std::size_t from = indexIn(list, dragged);
        if (from < index)
            --index;
    }
    if (parent == document.node(dragged)->parent) { // the same parent: is it a move at all?
        const std::vector<NodeId>& list = siblingsOf(document, parent);
        const std::size_t to = std::min(index, list.size() - 1); // Reparent clamps to the end
        if (to == indexIn(list, dragged))
            return false;
    }
    const glm::dmat4 world = worldMatrix(document, dragged);
    asOneStep(stack, [&] {
        stack.execute(std::make_unique<Reparent>(dragged, parent, index));
        if (keep_world)
            stack.execute(std::make_unique<SetTransform>(
                dragged, decompose(glm::inverse(worldMatrix(document, parent)) * world)));
    });
    return true;
}

DropPlace dropPlaceInRow(double fraction_down)
{
    if (fraction_down < 0.25)
        return DropPlace::Before;
    if (fraction_down > 0.75)
        return DropPlace::After;
    return DropPlace::Into;
}

NodeId addModelNode(CommandStack& stack, const SceneDocument& document, const std::string& path, NodeId parent,
                    const Transform& transform)
{
    std::error_code ec;
    if (!fs::is_regular_file(path, ec))
        throw Error("cannot add the model " + path + ": " + (fs::exists(path, ec) ? "not a regular file" : "no such file"));
    const fs::path folder = fs::absolute(document.file().empty() ? fs::path(".") : fs::path(document.file()).parent_path());
    const fs::path absolute = fs::absolute(path).lexically_normal();
    const fs::path relative = absolute.lexically_relative(folder.lexically_normal());
    std::string stored;
    if (!relative.empty() && *relative.begin() != "..") {
        stored = relative.generic_string();
    } else if (document.assetsOutsideFolderAllowed()) {
        stored = absolute.string();
    } else {
        throw Error("cannot add the model " + path + ": it is outside the scene's folder " + folder.string() +
                    " (copy it into that folder first)");
    }
    Node n;
    const std::string stem = fs::path(path).stem().string();
    n.name = document.findByName(stem) ? copyName(document, stem) : stem;
    n.transform = transform;
    n.model = ModelComponent{stored};
    if (document.materials().count(MaterialComponent{}.name))
        n.material = MaterialComponent{};
    return execute(stack, std::make_unique<AddNode>(std::move(n), parent));
}

NodeId addLightNode(CommandStack& stack, const SceneDocument& document, VirtualLightKind kind, NodeId parent,
                    const Transform& transform)
{
    Node n;
    const std::string name = kind == VirtualLightKind::Point ? "point light"
                             : kind == VirtualLightKind::Spot ? "spot light"
                                                               : "directional light";
    n.name = document.findByName(name) ? copyName(document, name) : name;
    n.transform = transform;
    VirtualLightComponent light;
    light.kind = kind;
    n.light = light;
    return execute(stack, std::make_unique<AddNode>(std::move(n), parent));
}

} // namespace lumis::editor
