// The scene tree: the hierarchy, click to select (Ctrl adds), drag onto a node to reparent it
// or onto the gap before / after it to put it there among its siblings (keeping its place in
// the world), a visibility box per node, and rename / duplicate / delete in its context menu;
// buttons to add a glTF model (file browser) or a virtual light.
#include "panels.hpp"

#include <editor/core/scene_tree_ops.hpp>
#include <lumis/core/error.hpp>

#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <filesystem>

namespace lumis::editor {
namespace {

constexpr const char* kNodePayload = "LUMIS_NODE";

struct TreeAction {
    NodeId drop_dragged = kNoNode, drop_target = kNoNode;
    DropPlace drop_place = DropPlace::Into;
    bool drop_to_root = false;
    NodeId duplicate = kNoNode, remove = kNoNode, visibility = kNoNode;
    bool visible = true;
};

void drawNode(EditorState& state, const Node& node, TreeAction& action)
{
    const SceneDocument& document = state.session.document();
    ImGui::PushID(static_cast<int>(node.id));
    bool visible = node.visible;
    if (ImGui::Checkbox("##visible", &visible)) {
        action.visibility = node.id;
        action.visible = visible;
    }
    ImGui::SameLine();
    ImGuiTreeNodeFlags flags = ImGuiTreeNodeFlags_OpenOnArrow | ImGuiTreeNodeFlags_DefaultOpen |
                               ImGuiTreeNodeFlags_SpanAvailWidth;
    if (node.children.empty())
        flags |= ImGuiTreeNodeFlags_Leaf;
    if (state.selection->contains(node.id))
        flags |= ImGuiTreeNodeFlags_Selected;
    std::string label = node.name.empty() ? "node " + std::to_string(node.id) : node.name;
    if (node.light)
        label += "  (light)";
    if (node.script)
        label += "  [lua]";
    const bool open = ImGui::TreeNodeEx("node", flags, "%s", label.c_str());
    const ImVec2 row_min = ImGui::GetItemRectMin(), row_max = ImGui::GetItemRectMax();
    if (ImGui::IsItemClicked() && !ImGui::IsItemToggledOpen()) {
        if (ImGui::GetIO().KeyCtrl)
            state.selection->toggle(node.id);
        else
            state.selection->select(node.id);
    }
    if (ImGui::BeginDragDropSource()) {
        ImGui::SetDragDropPayload(kNodePayload, &node.id, sizeof(NodeId));
        ImGui::Text("move %s", label.c_str());
        ImGui::EndDragDropSource();
    }
    if (ImGui::BeginDragDropTarget()) {
        // The row's top and bottom quarters are the gaps before and after it, the middle is "into".
        const float fraction = (ImGui::GetIO().MousePos.y - row_min.y) / std::max(1.0f, row_max.y - row_min.y);
        const DropPlace place = dropPlaceInRow(fraction);
        if (const ImGuiPayload* payload = ImGui::AcceptDragDropPayload(
                kNodePayload, ImGuiDragDropFlags_AcceptBeforeDelivery | ImGuiDragDropFlags_AcceptNoDrawDefaultRect)) {
            ImDrawList* draw = ImGui::GetWindowDrawList();
            const ImU32 colour = ImGui::GetColorU32(ImGuiCol_DragDropTarget);
            if (place == DropPlace::Into) {
                draw->AddRect(row_min, row_max, colour, 0.0f, 0, 2.0f);
            } else {
                const float y = place == DropPlace::Before ? row_min.y : row_max.y;
                draw->AddLine(ImVec2(row_min.x, y), ImVec2(row_max.x, y), colour, 3.0f);
            }
            if (payload->IsDelivery()) {
                action.drop_dragged = *static_cast<const NodeId*>(payload->Data);
                action.drop_target = node.id;
                action.drop_place = place;
            }
        }
        ImGui::EndDragDropTarget();
    }
    if (ImGui::BeginPopupContextItem("node_menu")) {
        static std::string name;
        if (ImGui::IsWindowAppearing())
            name = node.name;
        ImGui::SetNextItemWidth(180);
        if (ImGui::InputText("name", &name, ImGuiInputTextFlags_EnterReturnsTrue)) {
            renameNode(state.session.commands(), node.id, name);
            ImGui::CloseCurrentPopup();
        }
        if (ImGui::MenuItem("Duplicate"))
            action.duplicate = node.id;
        if (ImGui::MenuItem("Delete"))
            action.remove = node.id;
        ImGui::EndPopup();
    }
    if (open) {
        for (NodeId child : node.children)
            if (const Node* c = document.node(child))
                drawNode(state, *c, action);
        ImGui::TreePop();
    }
    ImGui::PopID();
}

} // namespace

void drawSceneTree(EditorState& state, const Layout& layout)
{
    ImGui::SetNextWindowPos(ImVec2(layout.tree_x, layout.menu_height));
    ImGui::SetNextWindowSize(ImVec2(layout.tree_w, layout.top_h));
    ImGui::Begin("Scene", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
    SceneDocument& document = state.session.document();
    CommandStack& commands = state.session.commands();
    if (ImGui::Button("Add model...")) {
        const std::string folder = state.session.path().empty()
                                       ? std::string(".")
                                       : std::filesystem::path(state.session.path()).parent_path().string();
        state.file_dialog.open(FilePurpose::AddModel, "Add glTF model", {".glb", ".gltf"}, folder);
    }
    ImGui::SameLine();
    if (ImGui::Button("Add light")) {
        try {
            Transform above;
            above.position = glm::dvec3(0.0, 0.0, 1.5);
            state.selection->select(addLightNode(commands, document, VirtualLightKind::Point, kNoNode, above));
        } catch (const Error& e) {
            state.error(e.what());
        }
    }
    ImGui::Separator();
    TreeAction action;
    ImGui::BeginChild("tree");
    for (NodeId root : document.roots())
        if (const Node* node = document.node(root))
            drawNode(state, *node, action);
    // The space below the nodes takes a drop to the top level.
    ImGui::Dummy(ImVec2(ImGui::GetContentRegionAvail().x, std::max(20.0f, ImGui::GetContentRegionAvail().y)));
    if (ImGui::BeginDragDropTarget()) {
        if (const ImGuiPayload* payload = ImGui::AcceptDragDropPayload(kNodePayload)) {
            action.drop_dragged = *static_cast<const NodeId*>(payload->Data);
            action.drop_to_root = true;
        }
        ImGui::EndDragDropTarget();
    }
    ImGui::EndChild();
    ImGui::End();

    // Edits after the tree is drawn: it walks the document.
    try {
        if (action.visibility != kNoNode)
            setNodeVisible(commands, action.visibility, action.visible);
        if (action.drop_dragged != kNoNode) {
            const NodeId target = action.drop_to_root ? kNoNode : action.drop_target;
            const DropPlace place = action.drop_to_root ? DropPlace::Into : action.drop_place;
            const std::string refusal = reparentRefusal(document, action.drop_dragged, target, place);
            if (!refusal.empty())
                state.error(refusal);
            else
                reparentByDrop(commands, document, action.drop_dragged, target, place, true);
        }
        if (action.duplicate != kNoNode) {
            const std::vector<NodeId> copies = duplicateNodes(commands, document, {action.duplicate});
            if (!copies.empty())
                state.selection->select(copies.front());
        }
        if (action.remove != kNoNode)
            deleteNodes(commands, document, {action.remove});
    } catch (const Error& e) {
        state.error(e.what());
    }
}

} // namespace lumis::editor
