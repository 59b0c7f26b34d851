// The inspector's script section: attach a Lua behaviour from the scene's scripts/ folder or the
// behaviour library (scripts/, copied into the scene's scripts/ so the scene stays whole), its
// exposed properties (from the script's declarations once the behaviour host loaded it), detach,
// and open the file in $EDITOR (the host reloads it when it changes).
#include "panels.hpp"

#include <lumis/core/error.hpp>
#include <lumis/scene/document/commands.hpp>

#include <imgui.h>

#include <cstdlib>
#include <filesystem>
#include <set>

#ifndef LUMIS_EDITOR_SCRIPTS_DIR
#error "LUMIS_EDITOR_SCRIPTS_DIR must name the behaviour library (editor/app/CMakeLists.txt)"
#endif

namespace lumis::editor {
namespace fs = std::filesystem;
namespace {

fs::path sceneFolder(const EditorState& state)
{
    const std::string& path = state.session.path();
    return path.empty() ? fs::current_path() : fs::absolute(path).parent_path();
}

// "scripts/spin.lua" for the scene's own, the library's file for the others.
std::vector<std::pair<std::string, fs::path>> availableScripts(const EditorState& state)
{
    std::vector<std::pair<std::string, fs::path>> scripts;
    std::set<std::string> names;
    std::error_code ec;
    for (const fs::path& folder : {sceneFolder(state) / "scripts", fs::path(LUMIS_EDITOR_SCRIPTS_DIR)}) {
        std::vector<fs::path> files;
        for (const auto& entry : fs::directory_iterator(folder, ec))
            if (entry.path().extension() == ".lua")
                files.push_back(entry.path());
        std::sort(files.begin(), files.end());
        for (const fs::path& file : files)
            if (names.insert(file.filename().string()).second)
                scripts.emplace_back(file.filename().string(), file);
    }
    return scripts;
}

// The path the document stores: relative to the scene's folder, the file copied into its
// scripts/ when it lies outside.
std::string attachablePath(const EditorState& state, const fs::path& file)
{
    const fs::path folder = sceneFolder(state);
    const fs::path relative = fs::relative(fs::absolute(file), folder);
    if (!relative.empty() && *relative.begin() != "..")
        return relative.generic_string();
    const fs::path target = folder / "scripts" / file.filename();
    fs::create_directories(target.parent_path());
    if (!fs::exists(target))
        fs::copy_file(file, target);
    return (fs::path("scripts") / file.filename()).generic_string();
}

void openInEditor(EditorState& state, const std::string& file)
{
    const char* editor = std::getenv("EDITOR");
    if (editor == nullptr || *editor == '\0') {
        state.error("open in editor: $EDITOR is not set (the script is " + file + ")");
        return;
    }
    std::string quoted = "'";
    for (char c : file)
        quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    quoted += "'";
    // In the background: the editor window stays live, and the host reloads the file on save.
    const std::string command = std::string(editor) + " " + quoted + " &";
    if (std::system(command.c_str()) != 0)
        state.error("open in editor: '" + command + "' failed");
    else
        state.info("opened " + file + " in " + editor);
}

void drawProperties(EditorState& state, const Node& node)
{
    CommandStack& commands = state.session.commands();
    const std::optional<InstanceId> instance = state.behaviours ? state.behaviours->instanceOf(node.id) : std::nullopt;
    if (!instance) {
        ImGui::TextDisabled("properties appear once the behaviour runs (Step or Play)");
        for (const auto& [name, value] : node.script->properties)
            if (const double* number = std::get_if<double>(&value))
                ImGui::Text("%s = %g", name.c_str(), *number);
        return;
    }
    LuaRuntime& runtime = state.behaviours->runtime();
    static bool gesture_open = false;
    for (const PropertyDeclaration& declaration : runtime.properties(runtime.scriptOf(*instance))) {
        const auto set = node.script->properties.find(declaration.name);
        const PropertyValue value = set != node.script->properties.end() ? set->second : declaration.default_value;
        std::optional<PropertyValue> changed;
        ImGui::PushID(declaration.name.c_str());
        switch (declaration.type) {
        case PropertyType::Number: {
            float v = static_cast<float>(std::get<double>(value));
            const bool edited = declaration.min && declaration.max
                                    ? ImGui::SliderFloat(declaration.name.c_str(), &v, static_cast<float>(*declaration.min),
                                                         static_cast<float>(*declaration.max))
                                    : ImGui::DragFloat(declaration.name.c_str(), &v, 0.05f);
            if (edited)
                changed = static_cast<double>(v);
            break;
        }
        case PropertyType::Boolean: {
            bool v = std::get<bool>(value);
            if (ImGui::Checkbox(declaration.name.c_str(), &v))
                changed = v;
            break;
        }
        case PropertyType::Colour: {
            const glm::dvec3 rgb = std::get<Colour>(value).rgb;
            float v[3] = {static_cast<float>(rgb.x), static_cast<float>(rgb.y), static_cast<float>(rgb.z)};
            if (ImGui::ColorEdit3((declaration.name + " (linear)").c_str(), v, ImGuiColorEditFlags_Float))
                changed = Colour{glm::dvec3(v[0], v[1], v[2])};
            break;
        }
        case PropertyType::Node: {
            const NodeId target = std::get<NodeRef>(value).id;
            const Node* target_node = state.session.document().node(target);
            if (ImGui::BeginCombo(declaration.name.c_str(), target_node ? target_node->name.c_str() : "(none)")) {
                if (ImGui::Selectable("(none)", target == kNoNode))
                    changed = NodeRef{kNoNode};
                state.session.document().forEachNode([&](const Node& candidate) {
                    ImGui::PushID(static_cast<int>(candidate.id));
                    if (ImGui::Selectable(candidate.name.c_str(), candidate.id == target))
                        changed = NodeRef{candidate.id};
                    ImGui::PopID();
                });
                ImGui::EndCombo();
            }
            break;
        }
        }
        if (ImGui::IsItemActivated() && !gesture_open) {
            commands.beginGesture();
            gesture_open = true;
        }
        if (changed)
            commands.execute(std::make_unique<SetProperty>(node.id, declaration.name, *changed));
        if (ImGui::IsItemDeactivated() && gesture_open) {
            commands.endGesture();
            gesture_open = false;
        }
        ImGui::PopID();
    }
}

} // namespace

void drawScriptSection(EditorState& state, NodeId id)
{
    const Node* node = state.session.document().node(id);
    if (node == nullptr)
        return;
    CommandStack& commands = state.session.commands();
    try {
        if (!node->script) {
            const auto scripts = availableScripts(state);
            if (ImGui::BeginCombo("attach", "choose a behaviour")) {
                for (const auto& [name, file] : scripts)
                    if (ImGui::Selectable(name.c_str())) {
                        ScriptComponent script;
                        script.path = attachablePath(state, file);
                        commands.execute(std::make_unique<AttachScript>(id, script));
                        state.info("attached " + script.path + " to " + node->name);
                    }
                ImGui::EndCombo();
            }
            return;
        }
        ImGui::Text("%s", node->script->path.c_str());
        if (state.behaviours && state.behaviours->paused(id))
            ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.35f, 1.0f), "paused after an error (see the log)");
        if (ImGui::Button("Open in $EDITOR"))
            openInEditor(state, state.session.document().resolvePath(node->script->path));
        ImGui::SameLine();
        if (ImGui::Button("Detach")) {
            commands.execute(std::make_unique<DetachScript>(id));
            return;
        }
        drawProperties(state, *node);
    } catch (const std::exception& e) {
        state.error(e.what());
    }
}

} // namespace lumis::editor
