// The material editor: the widgets of editor/core's material panel model (built from the
// material's schema) drawn as sliders with the schema's range and label, sRGB colour pickers
// that edit the document's linear values, variant switches and choices; a drag is one undo
// step (MaterialEdit begins on activation and ends on release). Texture slots: the image a slot
// has, "..." to choose one in a file dialog filtered to images, "clear". Presets and copy / paste.
#include "panels.hpp"

#include <lumis/core/error.hpp>

#include <imgui.h>

#include <algorithm>
#include <filesystem>

namespace lumis::editor {
namespace {

// Begin / end the edit around a widget that was just drawn; `apply` runs when it changed.
template <class Apply>
void edited(MaterialEdit& edit, bool changed, Apply apply)
{
    if (ImGui::IsItemActivated() && !edit.editing())
        edit.beginEdit();
    if (changed)
        apply();
    if (ImGui::IsItemDeactivated() && edit.editing())
        edit.endEdit();
}

void drawWidget(EditorState& state, NodeId node, const MaterialWidget& widget)
{
    MaterialEdit& edit = *state.material_edit;
    ImGui::PushID(widget.key.c_str());
    const char* label = widget.label.c_str();
    switch (widget.kind) {
    case WidgetKind::SliderFloat: {
        float v = static_cast<float>(widget.value.at(0));
        const bool changed = ImGui::SliderFloat(label, &v, static_cast<float>(widget.minimum),
                                                static_cast<float>(widget.maximum), "%.3f");
        edited(edit, changed, [&] { edit.setParameter(node, widget.key, {static_cast<double>(v)}); });
        break;
    }
    case WidgetKind::SliderInt: {
        int v = static_cast<int>(widget.value.at(0));
        const bool changed = ImGui::SliderInt(label, &v, static_cast<int>(widget.minimum), static_cast<int>(widget.maximum));
        edited(edit, changed, [&] { edit.setParameter(node, widget.key, {static_cast<double>(v)}); });
        break;
    }
    case WidgetKind::Checkbox: {
        bool v = widget.value.at(0) != 0.0;
        if (ImGui::Checkbox(label, &v))
            edit.setParameter(node, widget.key, {v ? 1.0 : 0.0});
        break;
    }
    case WidgetKind::Colour: {
        // The picker shows and edits sRGB; the document keeps linear values (material_panel.hpp).
        float srgb[3] = {static_cast<float>(widget.srgb.x), static_cast<float>(widget.srgb.y),
                         static_cast<float>(widget.srgb.z)};
        const bool changed = ImGui::ColorEdit3(label, srgb, ImGuiColorEditFlags_Float);
        edited(edit, changed, [&] { edit.setColourSrgb(node, widget.key, glm::dvec3(srgb[0], srgb[1], srgb[2])); });
        if (ImGui::IsItemHovered())
            ImGui::SetTooltip("linear %.3f %.3f %.3f", widget.value.at(0), widget.value.at(1), widget.value.at(2));
        break;
    }
    case WidgetKind::Vec3: {
        float v[3] = {static_cast<float>(widget.value.at(0)), static_cast<float>(widget.value.at(1)),
                      static_cast<float>(widget.value.at(2))};
        const bool changed = ImGui::SliderFloat3(label, v, static_cast<float>(widget.minimum), static_cast<float>(widget.maximum));
        edited(edit, changed, [&] { edit.setParameter(node, widget.key, {v[0], v[1], v[2]}); });
        break;
    }
    case WidgetKind::VariantSwitch: {
        bool on = widget.value.at(0) != 0.0;
        if (ImGui::Checkbox(label, &on))
            edit.setVariantSwitch(node, widget.key, on);
        break;
    }
    case WidgetKind::VariantChoice: {
        int selected = widget.selected;
        std::vector<const char*> names;
        for (const std::string& option : widget.options)
            names.push_back(option.c_str());
        if (ImGui::Combo(label, &selected, names.data(), static_cast<int>(names.size())))
            edit.chooseVariant(node, widget, selected);
        break;
    }
    }
    if (widget.kind != WidgetKind::VariantSwitch && widget.kind != WidgetKind::VariantChoice &&
        ImGui::BeginPopupContextItem("reset")) {
        if (ImGui::MenuItem("Reset to default", nullptr, false, !widget.is_default))
            edit.resetParameter(node, widget.key);
        ImGui::EndPopup();
    }
    ImGui::PopID();
}

// The texture slot dialog: its own FileDialog (the shared one's answers go to file_actions.cpp),
// with the slot it was opened for. One editor window per process: one of these.
struct TextureDialog {
    FileDialog dialog;
    NodeId node = kNoNode;
    std::string slot;
};
TextureDialog& textureDialog()
{
    static TextureDialog dialog;
    return dialog;
}

const std::vector<std::string> kImageExtensions = {".png", ".jpg", ".jpeg", ".exr", ".hdr", ".tif", ".tiff", ".bmp"};

// One row per slot: the label, the file (its full path on hover), "..." and "clear".
void drawTextureSlot(EditorState& state, NodeId node, const TextureSlotRow& row)
{
    ImGui::PushID(row.slot.c_str());
    const std::string shown = row.path.empty() ? std::string("(none)") : std::filesystem::path(row.path).filename().string();
    ImGui::TextUnformatted(row.label.c_str());
    ImGui::SameLine(ImGui::GetContentRegionAvail().x * 0.4f);
    ImGui::TextUnformatted(shown.c_str());
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("%s%s%s (%s)", row.path.empty() ? "no image" : row.path.c_str(),
                          row.define.empty() ? "" : "; switches on ", row.define.c_str(), row.srgb ? "sRGB colour" : "linear data");
    ImGui::SameLine();
    if (ImGui::SmallButton("...")) {
        TextureDialog& t = textureDialog();
        const std::filesystem::path current = state.session.document().resolvePath(row.path.empty() ? "." : row.path);
        t.node = node;
        t.slot = row.slot;
        t.dialog.open(FilePurpose::Open, "Image for " + row.label, kImageExtensions,
                      row.path.empty() ? documentFolder(state.session.document()) : current.parent_path().string());
    }
    ImGui::SameLine();
    ImGui::BeginDisabled(row.path.empty());
    if (ImGui::SmallButton("clear"))
        state.material_edit->clearTexture(node, row.slot);
    ImGui::EndDisabled();
    ImGui::PopID();
}

std::string presetFolder(const EditorState& state)
{
    const std::string& path = state.session.path();
    return path.empty() ? std::string(".") : std::filesystem::path(path).parent_path().string();
}

} // namespace

void drawMaterialEditor(EditorState& state, NodeId node)
{
    SceneDocument& document = state.session.document();
    CommandStack& commands = state.session.commands();
    try {
        const std::optional<MaterialPanel> panel = buildMaterialPanel(document, node);
        if (!panel) {
            if (ImGui::Button("Add material"))
                applyMaterial(commands, node, MaterialComponent{});
            ImGui::SameLine();
            if (ImGui::Button("Paste material") && state.clipboard.hasMaterial())
                state.clipboard.paste(commands, {node});
            return;
        }
        // The material itself.
        if (ImGui::BeginCombo("material", panel->material.c_str())) {
            for (const auto& [name, definition] : document.materials()) {
                if (name == "shadow_catcher")
                    continue; // the floor's, not an object's
                if (ImGui::Selectable(name.c_str(), name == panel->material))
                    state.material_edit->setMaterialName(node, name);
            }
            ImGui::EndCombo();
        }
        if (ImGui::Button("Copy"))
            state.clipboard.copy(document, node);
        ImGui::SameLine();
        if (ImGui::Button("Paste") && state.clipboard.hasMaterial()) {
            const std::vector<NodeId> targets = state.selection->nodes();
            state.clipboard.paste(commands, targets);
        }
        ImGui::SameLine();
        if (ImGui::Button("Save preset..."))
            state.file_dialog.open(FilePurpose::SavePreset, "Save material preset", {".json"}, presetFolder(state),
                                   panel->material + ".preset.json");
        ImGui::SameLine();
        if (ImGui::Button("Load preset..."))
            state.file_dialog.open(FilePurpose::LoadPreset, "Load material preset", {".json"}, presetFolder(state));

        // By group, the groups in the order the schema first names them.
        std::vector<std::string> groups;
        for (const MaterialWidget& widget : panel->widgets)
            if (std::find(groups.begin(), groups.end(), widget.group) == groups.end())
                groups.push_back(widget.group);
        for (const TextureSlotRow& row : panel->textures)
            if (std::find(groups.begin(), groups.end(), row.group) == groups.end())
                groups.push_back(row.group);
        for (const std::string& group : groups) {
            ImGui::TextDisabled("%s", group.c_str());
            for (const MaterialWidget& widget : panel->widgets)
                if (widget.group == group)
                    drawWidget(state, node, widget);
            for (const TextureSlotRow& row : panel->textures)
                if (row.group == group)
                    drawTextureSlot(state, node, row);
        }
    } catch (const Error& e) {
        state.error(e.what());
    }
    // The slot's image, once chosen (the dialog was opened by this panel, for that node).
    TextureDialog& t = textureDialog();
    try {
        if (const std::optional<std::string> chosen = t.dialog.draw()) {
            state.material_edit->setTexture(t.node, t.slot, *chosen);
            state.info(t.slot + ": " + *chosen);
        }
    } catch (const Error& e) {
        state.error(e.what());
    }
}

} // namespace lumis::editor
