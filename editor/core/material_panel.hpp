#pragma once
// The material editor as data: the widgets a panel draws for a node's material, built from the
// material's schema (materials/*.json, material_definition.hpp), and each widget edit as the
// document's commands — a slider drag is one undo step (beginEdit on activate, endEdit on
// release). Presets (a material's values as JSON) and copy/paste between nodes.
#include <lumis/scene/document/commands.hpp>
#include <lumis/scene/document/scene_document.hpp>

#include <glm/vec3.hpp>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace lumis::editor {

enum class WidgetKind {
    SliderFloat,   // one float parameter
    SliderInt,     // one int parameter
    Checkbox,      // a bool parameter
    Colour,        // a colour parameter: linear in the document, sRGB on screen
    Vec3,          // three floats
    VariantSwitch, // a define outside every exclusive group: on/off
    VariantChoice, // an exclusive group of defines: one of options (options[0] "none")
};

struct MaterialWidget {
    WidgetKind kind = WidgetKind::SliderFloat;
    std::string key;   // the parameter; for VariantSwitch the define; for VariantChoice "variant:<i>"
    std::string label; // the schema's label (the key when it has none)
    std::string group; // the schema's group (panel section); "Variant" for variant widgets
    double minimum = 0.0, maximum = 0.0;    // per component (sliders, colour, vec3)
    std::vector<double> value;              // what the material has now (1 or 3 numbers; bool: 0/1)
    std::vector<double> default_value;      // the schema's
    bool is_default = true;                 // the document sets no value (the schema's default applies)
    glm::dvec3 srgb{0.0};                   // Colour: value as sRGB, for the colour picker
    std::vector<std::string> options;       // VariantChoice: "none", then the group's defines
    int selected = 0;                       // VariantChoice: index into options
};

// A texture slot of the schema (materials/*.json "textures") with the image the node sets.
struct TextureSlotRow {
    std::string slot;   // the slot's name (MaterialComponent::textures key)
    std::string label;  // the schema's label
    std::string group;  // the schema's group (panel section)
    std::string path;   // as the document stores it (relative to the scene's folder); empty: none
    std::string define; // what setting it switches on (e.g. NORMAL_MAP); empty: nothing
    bool srgb = true;   // colour (sRGB) or data (linear, normal maps)
};

struct MaterialPanel {
    NodeId node = kNoNode;
    std::string material; // the definition's name
    std::vector<MaterialWidget> widgets; // parameters in schema order, then the variant widgets
    std::vector<TextureSlotRow> textures; // the schema's slots, in its order
};

// Nullopt when the node has no material component (the panel offers "add material").
// Throws lumis::Error when the node is missing or its material is not in the library.
std::optional<MaterialPanel> buildMaterialPanel(const SceneDocument& document, NodeId node);

// sRGB ↔ linear per component (IEC 61966-2-1; values above 1 follow the same curve).
glm::dvec3 srgbToLinear(const glm::dvec3& srgb);
glm::dvec3 linearToSrgb(const glm::dvec3& linear);

// One slider drag / colour pick / checkbox click. beginEdit() on the widget's activation,
// set*() each frame it changes, endEdit() on release: one undo step however many frames.
class MaterialEdit {
public:
    MaterialEdit(CommandStack& stack, const SceneDocument& document) : stack_(stack), document_(document) {}
    ~MaterialEdit(); // ends an open edit
    MaterialEdit(const MaterialEdit&) = delete;
    MaterialEdit& operator=(const MaterialEdit&) = delete;

    void beginEdit();
    void endEdit();
    bool editing() const { return open_; }

    // A parameter's new value, clamped to the schema's range (an int rounded; a bool 0 or 1).
    // Outside an open edit it is one undo step by itself. Throws lumis::Error for an unknown
    // parameter or a wrong number of components.
    void setParameter(NodeId node, const std::string& parameter, std::vector<double> value);
    // A colour parameter from the picker's sRGB.
    void setColourSrgb(NodeId node, const std::string& parameter, const glm::dvec3& srgb);
    // Back to the schema's default (the document stops setting it).
    void resetParameter(NodeId node, const std::string& parameter);
    // A VariantSwitch on or off.
    void setVariantSwitch(NodeId node, const std::string& define, bool on);
    // A VariantChoice: option 0 switches the group off, i > 0 switches on options[i] alone.
    void chooseVariant(NodeId node, const MaterialWidget& choice, int option);
    // Another material (its parameters back to its defaults, the variant emptied, no textures).
    void setMaterialName(NodeId node, const std::string& material);
    // A texture slot's image: `file` (absolute, or relative to the working directory, as a file
    // dialog gives it) is stored relative to the scene's folder; outside it, absolute where the
    // document allows that, else lumis::Error (copy it into the folder first). One undo step.
    // Throws lumis::Error for a slot the material lacks or a file that is not there.
    void setTexture(NodeId node, const std::string& slot, const std::string& file);
    // The slot without an image (its default: white, a flat normal). One undo step.
    void clearTexture(NodeId node, const std::string& slot);

private:
    void run(std::unique_ptr<Command> command);
    CommandStack& stack_;
    const SceneDocument& document_;
    bool open_ = false;
};

// ---- Presets: {"lumis_material_preset": 1, "material": "lambert", "variant": [...], "parameters": {...},
// "textures": {"base_color": "wood.png"}}. A preset's texture paths are relative to the preset
// file's folder (a preset and its images move together); absolute ones stay absolute.
inline constexpr int kMaterialPresetFormat = 1;
std::string materialPresetJson(const MaterialComponent& material); // textures as `material` has them
// Atomically. `scene_folder`: what the material's relative texture paths are relative to (the
// scene's folder; empty: the working directory); they are written relative to the preset's.
void saveMaterialPreset(const MaterialComponent& material, const std::string& path,
                        const std::string& scene_folder = {});
// Reads and checks a preset against `library`: the material exists, the variant's defines are
// the material's with at most one per exclusive group, every parameter passes the schema, every
// texture names a slot of the material. Throws lumis::Error naming the file and what was wrong.
MaterialComponent parseMaterialPreset(const std::string& json_text, const MaterialLibrary& library,
                                      const std::string& where);
// As parseMaterialPreset; relative texture paths come back relative to `scene_folder` (empty:
// the working directory), ready for the document.
MaterialComponent loadMaterialPreset(const std::string& path, const MaterialLibrary& library,
                                     const std::string& scene_folder = {});
// The relative texture paths of `material`, relative to `from_folder`, made relative to
// `to_folder` (lexically; a path may gain "../"). Absolute paths are kept. Empty folders are the
// working directory.
MaterialComponent rebaseTexturePaths(MaterialComponent material, const std::string& from_folder,
                                     const std::string& to_folder);
// The folder a document's relative asset paths resolve against (its file's; empty for a new one).
std::string documentFolder(const SceneDocument& document);
// Sets the node's whole material to the preset (one undo step).
void applyMaterial(CommandStack& stack, NodeId node, const MaterialComponent& material);

// Copy / paste of a material between nodes.
class MaterialClipboard {
public:
    // Throws lumis::Error when the node has no material.
    void copy(const SceneDocument& document, NodeId node);
    bool hasMaterial() const { return material_.has_value(); }
    const std::optional<MaterialComponent>& material() const { return material_; }
    // Gives every target the copied material: one undo step. Throws when nothing was copied.
    void paste(CommandStack& stack, const std::vector<NodeId>& targets) const;

private:
    std::optional<MaterialComponent> material_;
};

} // namespace lumis::editor
