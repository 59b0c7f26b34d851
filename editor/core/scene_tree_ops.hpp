#pragma once
// What the scene tree panel does, each as the document's commands run through the CommandStack,
// one undo step each (several commands run inside one gesture). Each throws lumis::Error, with
// the document unchanged, naming the node and what was wrong.
#include <lumis/scene/document/commands.hpp>
#include <lumis/scene/document/scene_document.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace lumis::editor {

// "ball" → "ball 2"; "ball 2" → "ball 3"; the first such name no node of the document has.
std::string copyName(const SceneDocument& document, const std::string& name);

// Deep copies of the subtrees (new ids, the copies' roots named by copyName, each right after
// its original among the siblings); script properties that name a node inside a copied subtree
// name its copy. Returns the copies' root ids in the order given.
std::vector<NodeId> duplicateNodes(CommandStack& stack, const SceneDocument& document, const std::vector<NodeId>& nodes);
// Removes the subtrees (a node below another given one goes with it).
void deleteNodes(CommandStack& stack, const SceneDocument& document, const std::vector<NodeId>& nodes);
void renameNode(CommandStack& stack, NodeId node, const std::string& name);
void setNodeVisible(CommandStack& stack, NodeId node, bool visible);

// Drag-and-drop in the tree: the dragged node goes into the target (its last child), or before
// or after it among the target's siblings. kNoNode as target with Into: to the roots' end.
enum class DropPlace { Into, Before, After };
// Why the drop is refused ("" when allowed): onto itself, into its own subtree (a cycle), too deep.
std::string reparentRefusal(const SceneDocument& document, NodeId dragged, NodeId target, DropPlace place);
// Moves it; keep_world keeps where it is in the world (its local transform recomputed under the
// new parent), else keeps its local transform. Returns false, recording nothing, when the node
// is there already (dropped on the gap right before or after itself).
bool reparentByDrop(CommandStack& stack, const SceneDocument& document, NodeId dragged, NodeId target,
                    DropPlace place, bool keep_world);
// Where a drop onto a tree row goes, from the pointer's height in the row (0 its top, 1 its
// bottom): the top quarter is the gap before the node, the bottom quarter the gap after it (as
// its next sibling), the middle makes it a child.
DropPlace dropPlaceInRow(double fraction_down);

// A node with the glTF model at `path` (absolute or relative to the working directory; stored
// relative to the scene's folder), named after the file, with the default material (lambert),
// under `parent`. Returns its id.
NodeId addModelNode(CommandStack& stack, const SceneDocument& document, const std::string& path,
                    NodeId parent = kNoNode, const Transform& transform = {});
// A node holding a virtual light ("point light", "spot light", "directional light"), under
// `parent`. Returns its id.
NodeId addLightNode(CommandStack& stack, const SceneDocument& document, VirtualLightKind kind,
                    NodeId parent = kNoNode, const Transform& transform = {});

} // namespace lumis::editor
