// The inspector: the selected node's name, visibility and transform (a drag of a field is one
// undo step), its virtual light, its material (material_editor.cpp) and its script
// (script_section.cpp).
#include "panels.hpp"

#include <editor/core/scene_tree_ops.hpp>
#include <lumis/core/error.hpp>
#include <lumis/scene/document/commands.hpp>

#include <imgui.h>
#include <imgui_stdlib.h>

namespace lumis::editor {
namespace {

// One gesture per field drag: begun on activation, ended on release.
void gestureAround(CommandStack& commands, bool& open)
{
    if (ImGui::IsItemActivated() && !open) {
        commands.beginGesture();
        open = true;
    }
    if (ImGui::IsItemDeactivated() && open) {
        commands.endGesture();
        open = false;
    }
}

bool vec3Field(const char* label, glm::dvec3& value, float speed, float minimum = 0.0f, float maximum = 0.0f)
{
    float v[3] = {static_cast<float>(value.x), static_cast<float>(value.y), static_cast<float>(value.z)};
    const bool changed = ImGui::DragFloat3(label, v, speed, minimum, maximum, "%.3f");
    if (changed)
        value = glm::dvec3(v[0], v[1], v[2]);
    return changed;
}

void drawTransform(EditorState& state, const Node& node)
{
    static bool gesture_open = false;
    CommandStack& commands = state.session.commands();
    Transform transform = node.transform;
    bool changed = vec3Field("position", transform.position, 0.01f);
    gestureAround(commands, gesture_open);
    changed = vec3Field("rotation", transform.rotation_deg, 0.5f) || changed;
    gestureAround(commands, gesture_open);
    changed = vec3Field("scale", transform.scale, 0.01f, 0.001f, 1000.0f) || changed;
    gestureAround(commands, gesture_open);
    if (changed)
        commands.execute(std::make_unique<SetTransform>(node.id, transform));
}

void drawLight(EditorState& state, const Node& node)
{
    static bool gesture_open = false;
    CommandStack& commands = state.session.commands();
    VirtualLightComponent light = *node.light;
    bool changed = false;
    int kind = static_cast<int>(light.kind);
    if (ImGui::Combo("kind", &kind, "directional\0point\0spot\0")) {
        light.kind = static_cast<VirtualLightKind>(kind);
        changed = true;
    }
    changed = ImGui::Checkbox("enabled", &light.enabled) || changed;
    float colour[3] = {static_cast<float>(light.colour.rgb.x), static_cast<float>(light.colour.rgb.y),
                       static_cast<float>(light.colour.rgb.z)};
    if (ImGui::ColorEdit3("colour (linear)", colour, ImGuiColorEditFlags_Float)) {
        light.colour.rgb = glm::dvec3(colour[0], colour[1], colour[2]);
        changed = true;
    }
    gestureAround(commands, gesture_open);
    float intensity = static_cast<float>(light.intensity);
    if (ImGui::DragFloat("intensity", &intensity, 0.05f, 0.0f, 1000.0f)) {
        light.intensity = intensity;
        changed = true;
    }
    gestureAround(commands, gesture_open);
    if (light.kind != VirtualLightKind::Directional) {
        float range = static_cast<float>(light.range);
        if (ImGui::DragFloat("range", &range, 0.05f, 0.01f, 1000.0f)) {
            light.range = range;
            changed = true;
        }
        gestureAround(commands, gesture_open);
    }
    if (light.kind == VirtualLightKind::Spot) {
        float angle = static_cast<float>(light.spot_angle_deg);
        if (ImGui::SliderFloat("cone half-angle", &angle, 1.0f, 90.0f)) {
            light.spot_angle_deg = angle;
            changed = true;
        }
        gestureAround(commands, gesture_open);
    }
    if (changed)
        commands.execute(std::make_unique<SetLight>(node.id, light));
}

} // namespace

void drawInspector(EditorState& state, const Layout& layout)
{
    ImGui::SetNextWindowPos(ImVec2(layout.inspector_x, layout.menu_height));
    ImGui::SetNextWindowSize(ImVec2(layout.inspector_w, layout.bottom_y - layout.menu_height + layout.bottom_h * 0.0f));
    ImGui::Begin("Inspector", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
    ImGui::PushItemWidth(-110);
    const NodeId id = state.selected();
    const Node* node = state.session.document().node(id);
    if (node == nullptr) {
        ImGui::TextDisabled("Select a node (click it in the viewport or the tree).");
        ImGui::PopItemWidth();
        ImGui::End();
        return;
    }
    try {
        CommandStack& commands = state.session.commands();
        static std::string name;
        static NodeId name_of = kNoNode;
        if (name_of != id || !ImGui::IsAnyItemActive())
            name = node->name, name_of = id;
        if (ImGui::InputText("name", &name, ImGuiInputTextFlags_EnterReturnsTrue) ||
            (ImGui::IsItemDeactivatedAfterEdit() && name != node->name))
            renameNode(commands, id, name);
        bool visible = node->visible;
        if (ImGui::Checkbox("visible", &visible))
            setNodeVisible(commands, id, visible);
        ImGui::SameLine();
        ImGui::TextDisabled("id %llu", static_cast<unsigned long long>(id));
        if (ImGui::CollapsingHeader("Transform", ImGuiTreeNodeFlags_DefaultOpen))
            drawTransform(state, *node);
        node = state.session.document().node(id);
        if (node && node->light && ImGui::CollapsingHeader("Virtual light", ImGuiTreeNodeFlags_DefaultOpen))
            drawLight(state, *node);
        // The script before the material: it is short, the material's sliders run long.
        node = state.session.document().node(id);
        if (node && ImGui::CollapsingHeader("Script", ImGuiTreeNodeFlags_DefaultOpen))
            drawScriptSection(state, id);
        node = state.session.document().node(id);
        if (node && (node->model || node->material) && ImGui::CollapsingHeader("Material", ImGuiTreeNodeFlags_DefaultOpen))
            drawMaterialEditor(state, id);
    } catch (const Error& e) {
        state.error(e.what());
    }
    ImGui::PopItemWidth();
    ImGui::End();
}

} // namespace lumis::editor
