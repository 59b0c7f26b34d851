#include <lumis/scene/materials/material_definition.hpp>

#include <lumis/core/error.hpp>
#include <lumis/core/io/file_io.hpp>
#include <lumis/scene/gltf/detail/gltf_input_checks.hpp>
#include <lumis/scene/materials/shader_interface.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace lumis {
namespace {

using nlohmann::json;

[[noreturn]] void fail(const std::string& file, const std::string& path, const std::string& what)
{
    throw Error(file + ": " + path + ": " + what);
}

int arity(ParameterType t)
{
    switch (t) {
    case ParameterType::Color:
    case ParameterType::Vec3: return 3;
    default: return 1;
    }
}

ParameterType parseType(const std::string& file, const std::string& path, const std::string& t)
{
    if (t == "float")
        return ParameterType::Float;
    if (t == "int")
        return ParameterType::Int;
    if (t == "bool")
        return ParameterType::Bool;
    if (t == "color")
        return ParameterType::Color;
    if (t == "vec3")
        return ParameterType::Vec3;
    fail(file, path, "unknown type '" + t + "' (expected float, int, bool, color or vec3)");
}

std::string number(double v)
{
    std::ostringstream s;
    s << v;
    return s.str();
}

// Reads a value of the parameter's type from JSON (a number, a bool, or an array of 3 numbers).
ParameterValue parseValue(const std::string& file, const std::string& path, const MaterialParameter& p, const json& j)
{
    ParameterValue v;
    if (p.type == ParameterType::Bool) {
        if (!j.is_boolean())
            fail(file, path, "expected true or false");
        v.value.x = j.get<bool>() ? 1.0 : 0.0;
        return v;
    }
    if (arity(p.type) == 3) {
        if (!j.is_array() || j.size() != 3 || !std::all_of(j.begin(), j.end(), [](const json& e) { return e.is_number(); }))
            fail(file, path, "expected an array of 3 numbers");
        for (int k = 0; k < 3; ++k)
            v.value[k] = j[static_cast<std::size_t>(k)].get<double>();
        return v;
    }
    if (!j.is_number())
        fail(file, path, "expected a number");
    v.value.x = j.get<double>();
    if (p.type == ParameterType::Int && v.value.x != std::floor(v.value.x))
        fail(file, path, "expected a whole number, got " + number(v.value.x));
    return v;
}

void checkRange(const std::string& file, const std::string& path, const MaterialParameter& p, const ParameterValue& v)
{
    if (p.type == ParameterType::Bool)
        return;
    for (int k = 0; k < arity(p.type); ++k) {
        const double x = v.value[k];
        if (!std::isfinite(x) || x < p.minimum || x > p.maximum)
            fail(file, path, number(x) + " is outside [" + number(p.minimum) + ", " + number(p.maximum) + "]");
    }
}

std::set<std::string> readInputs(const std::string& file, const std::string& path, const json& list)
{
    if (!list.is_array())
        fail(file, path, "expected an array of input names");
    std::set<std::string> inputs;
    for (std::size_t k = 0; k < list.size(); ++k) {
        const std::string where = path + "[" + std::to_string(k) + "]";
        if (!list[k].is_string() || !kMaterialInputs.count(list[k].get<std::string>()))
            fail(file, where, "unknown input (expected lights, ambient_sh, environment, glossy_environment or local_sample)");
        inputs.insert(list[k].get<std::string>());
    }
    return inputs;
}

void requireKeys(const std::string& file, const std::string& path, const json& j, const std::set<std::string>& allowed)
{
    for (const auto& [key, value] : j.items())
        if (!allowed.count(key))
            fail(file, path + "." + key, "unknown key");
}

// A texture slot name: a key of the scene's "textures" object, and a Lua identifier as the
// document checks it (letters, digits and _, not starting with a digit, at most 64).
bool isSlotName(const std::string& name)
{
    const auto letter = [](char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_'; };
    return !name.empty() && name.size() <= 64 && letter(name[0]) &&
           std::all_of(name.begin(), name.end(), [&](char c) { return letter(c) || (c >= '0' && c <= '9'); });
}

std::string samplerNames()
{
    std::string names;
    for (const char* s : kMaterialTextureSamplers)
        names += (names.empty() ? "" : ", ") + std::string(s);
    return names;
}

MaterialTextureSlot readTextureSlot(const std::string& file, const std::string& path, const json& sj,
                                    const std::vector<std::string>& defines)
{
    if (!sj.is_object())
        fail(file, path, "expected an object");
    requireKeys(file, path, sj, {"name", "label", "group", "sampler", "colour_space", "define"});
    for (const char* key : {"name", "sampler", "colour_space"})
        if (!sj.contains(key) || !sj[key].is_string())
            fail(file, path + "." + key, "missing (a string)");
    for (const char* key : {"label", "group", "define"})
        if (sj.contains(key) && !sj[key].is_string())
            fail(file, path + "." + key, "expected a string");
    MaterialTextureSlot slot;
    slot.name = sj["name"].get<std::string>();
    if (!isSlotName(slot.name))
        fail(file, path + ".name", "'" + slot.name.substr(0, 80) + "' is not a slot name (letters, digits and _, not "
                                   "starting with a digit, at most 64 characters)");
    slot.sampler = sj["sampler"].get<std::string>();
    const auto known = std::find(std::begin(kMaterialTextureSamplers), std::end(kMaterialTextureSamplers), slot.sampler);
    if (known == std::end(kMaterialTextureSamplers))
        fail(file, path + ".sampler", "'" + slot.sampler.substr(0, 80) + "' is not a material texture sampler (expected " +
                                      samplerNames() + ")");
    for (const ShaderSampler& s : kShaderSamplers)
        if (slot.sampler == s.name)
            slot.unit = s.unit;
    const std::string space = sj["colour_space"].get<std::string>();
    if (space != "srgb" && space != "linear")
        fail(file, path + ".colour_space", "'" + space.substr(0, 80) + "' is not a colour space (expected srgb or linear)");
    slot.color_space = space == "srgb" ? TextureColorSpace::Srgb : TextureColorSpace::Linear;
    slot.label = sj.value("label", slot.name);
    slot.group = sj.value("group", std::string("Textures"));
    slot.define = sj.value("define", std::string());
    if (!slot.define.empty() && std::find(defines.begin(), defines.end(), slot.define) == defines.end())
        fail(file, path + ".define", "'" + slot.define.substr(0, 80) + "' is not one of the material's defines");
    return slot;
}

} // namespace

const MaterialTextureSlot* MaterialDefinition::findTexture(const std::string& slot) const
{
    for (const MaterialTextureSlot& t : textures)
        if (t.name == slot)
            return &t;
    return nullptr;
}

const MaterialParameter* MaterialDefinition::find(const std::string& parameter) const
{
    for (const MaterialParameter& p : parameters)
        if (p.name == parameter)
            return &p;
    return nullptr;
}

bool isDefineName(const std::string& name)
{
    const auto letter = [](char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_'; };
    const auto digit = [](char c) { return c >= '0' && c <= '9'; };
    if (name.empty() || name.size() > kMaxDefineNameLength || !letter(name[0]))
        return false;
    if (!std::all_of(name.begin(), name.end(), [&](char c) { return letter(c) || digit(c); }))
        return false;
    return name.rfind("GL_", 0) != 0 && name.rfind("LUMIS_", 0) != 0 && name.find("__") == std::string::npos;
}

namespace {

// Everything inside the JSON, once it parsed: type errors and the like from nlohmann become
// errors naming the file (the checks above name the key; this is the net under them).
MaterialDefinition readDefinition(const std::string& json_path, const json& j);

} // namespace

MaterialDefinition loadMaterialDefinition(const std::string& json_path)
{
    const std::string text = readFileBytes(json_path, kMaxMaterialFileBytes, "material definition");
    if (jsonNestingDepth(text, kMaxMaterialJsonDepth) > kMaxMaterialJsonDepth)
        throw Error(json_path + ": nests arrays and objects deeper than the limit of " +
                    std::to_string(kMaxMaterialJsonDepth) + " levels");
    json j;
    try {
        j = json::parse(text);
    } catch (const json::exception& e) { // syntax, and numbers beyond double (1e400): out_of_range
        throw Error(json_path + ": not valid JSON: " + e.what());
    }
    try {
        return readDefinition(json_path, j);
    } catch (const json::exception& e) {
        throw Error(json_path + ": " + e.what());
    }
}

namespace {

MaterialDefinition readDefinition(const std::string& json_path, const json& j)
{
    if (!j.is_object())
        fail(json_path, "$", "expected an object");
    requireKeys(json_path, "$", j, {"name", "description", "vertex", "fragment", "defines", "exclusive", "inputs", "define_inputs", "parameters", "textures"});
    MaterialDefinition m;
    m.file = json_path;
    const std::filesystem::path folder = std::filesystem::path(json_path).parent_path();
    for (const char* key : {"name", "vertex", "fragment"})
        if (!j.contains(key) || !j[key].is_string())
            fail(json_path, std::string("$.") + key, "missing (a string)");
    m.name = j["name"].get<std::string>();
    m.vertex_shader = (folder / j["vertex"].get<std::string>()).string();
    m.fragment_shader = (folder / j["fragment"].get<std::string>()).string();
    for (const auto& [key, shader] : {std::pair{"vertex", m.vertex_shader}, std::pair{"fragment", m.fragment_shader}})
        if (!std::filesystem::is_regular_file(shader))
            fail(json_path, std::string("$.") + key, "shader file '" + shader + "' does not exist");
    if (j.contains("defines")) {
        if (!j["defines"].is_array())
            fail(json_path, "$.defines", "expected an array of names");
        for (std::size_t k = 0; k < j["defines"].size(); ++k) {
            const std::string where = "$.defines[" + std::to_string(k) + "]";
            if (!j["defines"][k].is_string())
                fail(json_path, where, "expected a name");
            const std::string name = j["defines"][k].get<std::string>();
            if (!isDefineName(name))
                fail(json_path, where, "'" + name.substr(0, 80) + "' is not a define name (letters, digits and _, not "
                                       "starting with a digit, GL_, LUMIS_ or __, at most " +
                                       std::to_string(kMaxDefineNameLength) + " characters)");
            if (std::find(m.defines.begin(), m.defines.end(), name) != m.defines.end())
                fail(json_path, where, "duplicate define '" + name + "'");
            m.defines.push_back(name);
        }
    }
    if (j.contains("exclusive")) {
        if (!j["exclusive"].is_array())
            fail(json_path, "$.exclusive", "expected an array of arrays of define names");
        for (std::size_t g = 0; g < j["exclusive"].size(); ++g) {
            const json& group = j["exclusive"][g];
            const std::string path = "$.exclusive[" + std::to_string(g) + "]";
            if (!group.is_array())
                fail(json_path, path, "expected an array of define names");
            std::vector<std::string> names;
            for (std::size_t k = 0; k < group.size(); ++k) {
                if (!group[k].is_string() ||
                    std::find(m.defines.begin(), m.defines.end(), group[k].get<std::string>()) == m.defines.end())
                    fail(json_path, path + "[" + std::to_string(k) + "]", "not one of the material's defines");
                names.push_back(group[k].get<std::string>());
            }
            m.exclusive.push_back(names);
        }
    }
    m.inputs = readInputs(json_path, "$.inputs", j.contains("inputs") ? j["inputs"] : json::array());
    if (j.contains("define_inputs")) {
        if (!j["define_inputs"].is_object())
            fail(json_path, "$.define_inputs", "expected an object: define name → array of inputs");
        for (const auto& [define, list] : j["define_inputs"].items()) {
            if (std::find(m.defines.begin(), m.defines.end(), define) == m.defines.end())
                fail(json_path, "$.define_inputs." + define, "not one of the material's defines");
            m.define_inputs[define] = readInputs(json_path, "$.define_inputs." + define, list);
        }
    }
    if (!j.contains("parameters") || !j["parameters"].is_array())
        fail(json_path, "$.parameters", "missing (an array)");
    std::set<std::string> names;
    for (std::size_t k = 0; k < j["parameters"].size(); ++k) {
        const std::string path = "$.parameters[" + std::to_string(k) + "]";
        const json& pj = j["parameters"][k];
        if (!pj.is_object())
            fail(json_path, path, "expected an object");
        requireKeys(json_path, path, pj, {"name", "type", "default", "range", "label", "group"});
        MaterialParameter p;
        if (!pj.contains("name") || !pj["name"].is_string())
            fail(json_path, path + ".name", "missing (a string)");
        p.name = pj["name"].get<std::string>();
        if (!names.insert(p.name).second)
            fail(json_path, path + ".name", "duplicate parameter '" + p.name + "'");
        if (!pj.contains("type") || !pj["type"].is_string())
            fail(json_path, path + ".type", "missing (a string)");
        p.type = parseType(json_path, path + ".type", pj["type"].get<std::string>());
        for (const char* key : {"label", "group"})
            if (pj.contains(key) && !pj[key].is_string())
                fail(json_path, path + "." + key, "expected a string");
        p.label = pj.value("label", p.name);
        p.group = pj.value("group", std::string("General"));
        if (p.type != ParameterType::Bool) {
            if (!pj.contains("range") || !pj["range"].is_array() || pj["range"].size() != 2 || !pj["range"][0].is_number() ||
                !pj["range"][1].is_number())
                fail(json_path, path + ".range", "missing (an array [min, max])");
            p.minimum = pj["range"][0].get<double>();
            p.maximum = pj["range"][1].get<double>();
            if (!(p.minimum <= p.maximum))
                fail(json_path, path + ".range", "min is greater than max");
        }
        if (!pj.contains("default"))
            fail(json_path, path + ".default", "missing");
        p.default_value = parseValue(json_path, path + ".default", p, pj["default"]);
        checkRange(json_path, path + ".default", p, p.default_value);
        m.parameters.push_back(p);
    }
    if (j.contains("textures")) {
        if (!j["textures"].is_array())
            fail(json_path, "$.textures", "expected an array of texture slots");
        for (std::size_t k = 0; k < j["textures"].size(); ++k) {
            const std::string path = "$.textures[" + std::to_string(k) + "]";
            MaterialTextureSlot slot = readTextureSlot(json_path, path, j["textures"][k], m.defines);
            for (const MaterialTextureSlot& other : m.textures) {
                if (other.name == slot.name)
                    fail(json_path, path + ".name", "duplicate texture slot '" + slot.name + "'");
                if (other.sampler == slot.sampler) // one texture per unit
                    fail(json_path, path + ".sampler", "slot '" + other.name + "' already uses " + slot.sampler);
            }
            m.textures.push_back(std::move(slot));
        }
    }
    return m;
}

} // namespace

std::map<std::string, MaterialDefinition> loadMaterialLibrary(const std::string& folder)
{
    std::map<std::string, MaterialDefinition> library;
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
        if (entry.path().extension() != ".json")
            continue;
        MaterialDefinition m = loadMaterialDefinition(entry.path().string());
        if (library.count(m.name))
            throw Error(entry.path().string() + ": material '" + m.name + "' is also defined in " + library[m.name].file);
        library.emplace(m.name, std::move(m));
    }
    if (ec)
        throw Error("cannot list the material folder '" + folder + "': " + ec.message());
    return library;
}

std::map<std::string, ParameterValue> resolveParameters(const MaterialDefinition& material,
                                                        const std::map<std::string, std::vector<double>>& values,
                                                        const std::string& where)
{
    std::map<std::string, ParameterValue> resolved;
    for (const MaterialParameter& p : material.parameters)
        resolved[p.name] = p.default_value;
    for (const auto& [name, numbers] : values) {
        const MaterialParameter* p = material.find(name);
        const std::string path = where + "." + name;
        if (!p)
            throw Error(path + ": material '" + material.name + "' (" + material.file + ") has no parameter '" + name + "'");
        if (static_cast<int>(numbers.size()) != arity(p->type))
            throw Error(path + ": parameter '" + name + "' of material '" + material.name + "' takes " +
                        std::to_string(arity(p->type)) + " number(s), got " + std::to_string(numbers.size()));
        ParameterValue v;
        for (std::size_t k = 0; k < numbers.size(); ++k)
            v.value[static_cast<int>(k)] = numbers[k];
        if (p->type == ParameterType::Bool)
            v.value.x = v.value.x != 0.0 ? 1.0 : 0.0;
        else
            checkRange(material.file, path, *p, v);
        resolved[name] = v;
    }
    return resolved;
}

std::set<std::string> checkTextureSlots(const MaterialDefinition& material,
                                        const std::map<std::string, std::string>& textures, const std::string& where)
{
    std::set<std::string> defines;
    for (const auto& [slot, path] : textures) {
        const MaterialTextureSlot* found = material.findTexture(slot);
        if (!found) {
            std::string slots;
            for (const MaterialTextureSlot& t : material.textures)
                slots += (slots.empty() ? "" : ", ") + t.name;
            throw Error(where + "." + slot.substr(0, 80) + ": material '" + material.name + "' (" + material.file +
                        ") has no texture slot '" + slot.substr(0, 80) + "' (" +
                        (slots.empty() ? std::string("it has none") : "it has " + slots) + ")");
        }
        if (!found->define.empty())
            defines.insert(found->define);
    }
    return defines;
}

std::set<std::string> materialInputs(const MaterialDefinition& material, const std::set<std::string>& variant)
{
    std::set<std::string> inputs = material.inputs;
    for (const std::string& define : variant) {
        const auto it = material.define_inputs.find(define);
        if (it != material.define_inputs.end())
            inputs.insert(it->second.begin(), it->second.end());
    }
    if (variant.count("IBL_LOCAL") && (inputs.erase("environment") + inputs.erase("glossy_environment")) > 0)
        inputs.insert("local_sample");
    return inputs;
}

} // namespace lumis
