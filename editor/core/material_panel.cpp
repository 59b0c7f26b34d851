#include <editor/core/material_panel.hpp>

#include <editor/core/detail/one_step.hpp>

#include <lumis/core/error.hpp>
#include <lumis/core/io/file_io.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace lumis::editor {

namespace {

const MaterialDefinition& definitionOf(const SceneDocument& doc, const std::string& name, const std::string& who)
{
    const auto it = doc.materials().find(name);
    if (it == doc.materials().end())
        throw Error(who + ": the material library has no material '" + name + "'");
    return it->second;
}

std::string who(const SceneDocument& doc, NodeId id)
{
    const Node* n = doc.node(id);
    if (!n)
        throw Error("node " + std::to_string(id) + " is not in the document");
    return n->name.empty() ? "node " + std::to_string(id) : "'" + n->name + "'";
}

const MaterialComponent& materialOf(const SceneDocument& doc, NodeId id)
{
    const std::string name = who(doc, id);
    const Node& n = *doc.node(id);
    if (!n.material)
        throw Error(name + " has no material");
    return *n.material;
}

std::size_t components(ParameterType type) { return type == ParameterType::Color || type == ParameterType::Vec3 ? 3 : 1; }

std::vector<double> valueOf(const ParameterValue& v, std::size_t count)
{
    std::vector<double> out;
    for (std::size_t i = 0; i < count; ++i)
        out.push_back(v.value[static_cast<glm::length_t>(i)]);
    return out;
}

// The exclusive group a define belongs to (-1: none).
int groupOf(const MaterialDefinition& m, const std::string& define)
{
    for (std::size_t g = 0; g < m.exclusive.size(); ++g)
        if (std::find(m.exclusive[g].begin(), m.exclusive[g].end(), define) != m.exclusive[g].end())
            return static_cast<int>(g);
    return -1;
}

double srgbComponentToLinear(double c)
{
    return c <= 0.04045 ? c / 12.92 : std::pow((std::max(c, 0.0) + 0.055) / 1.055, 2.4);
}

double linearComponentToSrgb(double c)
{
    return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
}

} // namespace

glm::dvec3 srgbToLinear(const glm::dvec3& s)
{
    return {srgbComponentToLinear(s.x), srgbComponentToLinear(s.y), srgbComponentToLinear(s.z)};
}

glm::dvec3 linearToSrgb(const glm::dvec3& l)
{
    return {linearComponentToSrgb(l.x), linearComponentToSrgb(l.y), linearComponentToSrgb(l.z)};
}

std::optional<MaterialPanel> buildMaterialPanel(const SceneDocument& document, NodeId node)
{
    const std::string name = who(document, node);
    const Node& n = *document.node(node);
    if (!n.material)
        return std::nullopt;
    const MaterialDefinition& def = definitionOf(document, n.material->name, name);
    MaterialPanel panel;
    panel.node = node;
    panel.material = def.name;
    for (const MaterialParameter& p : def.parameters) {
        MaterialWidget w;
        switch (p.type) {
        case ParameterType::Float: w.kind = WidgetKind::SliderFloat; break;
        case ParameterType::Int: w.kind = WidgetKind::SliderInt; break;
        case ParameterType::Bool: w.kind = WidgetKind::Checkbox; break;
        case ParameterType::Color: w.kind = WidgetKind::Colour; break;
        case ParameterType::Vec3: w.kind = WidgetKind::Vec3; break;
        }
        w.key = p.name;
        w.label = p.label.empty() ? p.name : p.label;
        w.group = p.group;
        w.minimum = p.minimum;
        w.maximum = p.maximum;
        w.default_value = valueOf(p.default_value, components(p.type));
        const auto set = n.material->parameters.find(p.name);
        w.is_default = set == n.material->parameters.end();
        w.value = w.is_default ? w.default_value : set->second;
        if (w.kind == WidgetKind::Colour && w.value.size() == 3)
            w.srgb = linearToSrgb({w.value[0], w.value[1], w.value[2]});
        panel.widgets.push_back(std::move(w));
    }
    const auto on = [&](const std::string& define) {
        return std::find(n.material->variant.begin(), n.material->variant.end(), define) != n.material->variant.end();
    };
    for (std::size_t g = 0; g < def.exclusive.size(); ++g) {
        MaterialWidget w;
        w.kind = WidgetKind::VariantChoice;
        w.key = "variant:" + std::to_string(g);
        w.group = "Variant";
        w.options.push_back("none");
        for (const std::string& d : def.exclusive[g]) {
            w.label += (w.label.empty() ? "" : " / ") + d;
            w.options.push_back(d);
            if (on(d))
                w.selected = static_cast<int>(w.options.size()) - 1;
        }
        w.value = {static_cast<double>(w.selected)};
        w.default_value = {0.0};
        w.is_default = w.selected == 0;
        panel.widgets.push_back(std::move(w));
    }
    for (const MaterialTextureSlot& slot : def.textures) {
        TextureSlotRow row;
        row.slot = slot.name;
        row.label = slot.label;
        row.group = slot.group;
        const auto set = n.material->textures.find(slot.name);
        row.path = set == n.material->textures.end() ? std::string() : set->second;
        row.define = slot.define;
        row.srgb = slot.color_space == TextureColorSpace::Srgb;
        panel.textures.push_back(std::move(row));
    }
    for (const std::string& d : def.defines) {
        if (groupOf(def, d) >= 0)
            continue;
        MaterialWidget w;
        w.kind = WidgetKind::VariantSwitch;
        w.key = d;
        w.label = d;
        w.group = "Variant";
        w.value = {on(d) ? 1.0 : 0.0};
        w.default_value = {0.0};
        w.is_default = !on(d);
        panel.widgets.push_back(std::move(w));
    }
    return panel;
}

MaterialEdit::~MaterialEdit() { endEdit(); }

void MaterialEdit::beginEdit()
{
    if (open_)
        return;
    stack_.beginGesture();
    open_ = true;
}

void MaterialEdit::endEdit()
{
    if (!open_)
        return;
    stack_.endGesture();
    open_ = false;
}

void MaterialEdit::run(std::unique_ptr<Command> command) { stack_.execute(std::move(command)); }

void MaterialEdit::setParameter(NodeId node, const std::string& parameter, std::vector<double> value)
{
    const std::string name = who(document_, node);
    const MaterialDefinition& def = definitionOf(document_, materialOf(document_, node).name, name);
    const MaterialParameter* p = def.find(parameter);
    if (!p)
        throw Error(name + ": material '" + def.name + "' has no parameter '" + parameter + "'");
    if (value.size() != components(p->type))
        throw Error(name + ": parameter '" + parameter + "' of '" + def.name + "' takes " +
                    std::to_string(components(p->type)) + " number(s), not " + std::to_string(value.size()));
    for (double& v : value) {
        if (!std::isfinite(v))
            throw Error(name + ": parameter '" + parameter + "' must be a finite number");
        if (p->type == ParameterType::Bool) {
            v = v != 0.0 ? 1.0 : 0.0;
            continue;
        }
        if (p->type == ParameterType::Int)
            v = std::round(v);
        v = std::clamp(v, p->minimum, p->maximum); // a typed-in value may leave the slider's range
    }
    run(std::make_unique<SetParameter>(node, parameter, std::move(value)));
}

void MaterialEdit::setColourSrgb(NodeId node, const std::string& parameter, const glm::dvec3& srgb)
{
    const glm::dvec3 linear = srgbToLinear(srgb);
    setParameter(node, parameter, {linear.x, linear.y, linear.z});
}

void MaterialEdit::resetParameter(NodeId node, const std::string& parameter)
{
    run(std::make_unique<SetParameter>(node, parameter, std::nullopt));
}

void MaterialEdit::setVariantSwitch(NodeId node, const std::string& define, bool on)
{
    const std::string name = who(document_, node);
    const MaterialComponent& m = materialOf(document_, node);
    const MaterialDefinition& def = definitionOf(document_, m.name, name);
    if (std::find(def.defines.begin(), def.defines.end(), define) == def.defines.end())
        throw Error(name + ": material '" + def.name + "' has no variant switch '" + define + "'");
    std::vector<std::string> variant;
    const int group = groupOf(def, define);
    for (const std::string& d : m.variant)
        if (d != define && (!on || group < 0 || groupOf(def, d) != group)) // switching one on switches its group's others off
            variant.push_back(d);
    if (on)
        variant.push_back(define);
    run(std::make_unique<SetVariant>(node, std::move(variant)));
}

void MaterialEdit::chooseVariant(NodeId node, const MaterialWidget& choice, int option)
{
    if (choice.kind != WidgetKind::VariantChoice || option < 0 || option >= static_cast<int>(choice.options.size()))
        throw Error("variant choice '" + choice.label + "': option " + std::to_string(option) + " does not exist");
    const MaterialComponent& m = materialOf(document_, node);
    std::vector<std::string> variant;
    for (const std::string& d : m.variant)
        if (std::find(choice.options.begin() + 1, choice.options.end(), d) == choice.options.end())
            variant.push_back(d);
    if (option > 0)
        variant.push_back(choice.options[static_cast<std::size_t>(option)]);
    run(std::make_unique<SetVariant>(node, std::move(variant)));
}

void MaterialEdit::setMaterialName(NodeId node, const std::string& material)
{
    definitionOf(document_, material, who(document_, node));
    MaterialComponent m;
    m.name = material;
    run(std::make_unique<SetMaterial>(node, std::move(m)));
}

void MaterialEdit::setTexture(NodeId node, const std::string& slot, const std::string& file)
{
    namespace fs = std::filesystem;
    const std::string name = who(document_, node);
    MaterialComponent m = materialOf(document_, node);
    const MaterialDefinition& def = definitionOf(document_, m.name, name);
    if (!def.findTexture(slot))
        throw Error(name + ": material '" + def.name + "' has no texture slot '" + slot + "'");
    std::error_code ec;
    if (!fs::is_regular_file(file, ec))
        throw Error(name + ": cannot use the image " + file + " for '" + slot + "': " +
                    (fs::exists(file, ec) ? "not a regular file" : "no such file"));
    const fs::path folder = fs::absolute(documentFolder(document_)).lexically_normal();
    const fs::path absolute = fs::absolute(file).lexically_normal();
    const fs::path relative = absolute.lexically_relative(folder);
    if (!relative.empty() && *relative.begin() != "..")
        m.textures[slot] = relative.generic_string();
    else if (document_.assetsOutsideFolderAllowed())
        m.textures[slot] = absolute.string();
    else
        throw Error(name + ": cannot use the image " + file + " for '" + slot + "': it is outside the scene's folder " +
                    folder.string() + " (copy it into that folder first)");
    run(std::make_unique<SetMaterial>(node, std::move(m)));
}

void MaterialEdit::clearTexture(NodeId node, const std::string& slot)
{
    const std::string name = who(document_, node);
    MaterialComponent m = materialOf(document_, node);
    if (!definitionOf(document_, m.name, name).findTexture(slot))
        throw Error(name + ": material '" + m.name + "' has no texture slot '" + slot + "'");
    if (m.textures.erase(slot) > 0)
        run(std::make_unique<SetMaterial>(node, std::move(m)));
}

std::string documentFolder(const SceneDocument& document)
{
    const std::filesystem::path folder = std::filesystem::path(document.file()).parent_path();
    return folder.empty() ? std::string(".") : folder.string();
}

void applyMaterial(CommandStack& stack, NodeId node, const MaterialComponent& material)
{
    stack.execute(std::make_unique<SetMaterial>(node, material));
}

void MaterialClipboard::copy(const SceneDocument& document, NodeId node) { material_ = materialOf(document, node); }

void MaterialClipboard::paste(CommandStack& stack, const std::vector<NodeId>& targets) const
{
    if (!material_)
        throw Error("paste material: no material was copied");
    detail::asOneStep(stack, [&] {
        for (NodeId id : targets)
            stack.execute(std::make_unique<SetMaterial>(id, *material_));
    });
}

} // namespace lumis::editor
