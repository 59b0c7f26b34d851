// Material presets (material_panel.hpp): a material's name, variant and parameter values as JSON.
#include <editor/core/material_panel.hpp>

#include <lumis/core/error.hpp>
#include <lumis/core/io/detail/json_nesting.hpp>
#include <lumis/core/io/file_io.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>

namespace lumis::editor {

namespace {

using json = nlohmann::json;

std::string known(const MaterialLibrary& library)
{
    std::string names;
    for (const auto& [name, def] : library)
        names += (names.empty() ? "" : ", ") + name;
    return names;
}

} // namespace

std::string materialPresetJson(const MaterialComponent& material)
{
    json j;
    j["lumis_material_preset"] = kMaterialPresetFormat;
    j["material"] = material.name;
    j["variant"] = material.variant;
    json parameters = json::object();
    for (const auto& [name, value] : material.parameters)
        parameters[name] = value;
    j["parameters"] = std::move(parameters);
    if (!material.textures.empty())
        j["textures"] = material.textures;
    return j.dump(2) + "\n";
}

MaterialComponent rebaseTexturePaths(MaterialComponent material, const std::string& from_folder, const std::string& to_folder)
{
    namespace fs = std::filesystem;
    const auto folder = [](const std::string& f) { return fs::absolute(f.empty() ? fs::path(".") : fs::path(f)).lexically_normal(); };
    const fs::path from = folder(from_folder), to = folder(to_folder);
    for (auto& [slot, path] : material.textures)
        if (fs::path(path).is_relative()) {
            const fs::path rebased = (from / path).lexically_normal().lexically_relative(to);
            path = rebased.empty() ? (from / path).lexically_normal().string() : rebased.generic_string();
        }
    return material;
}

void saveMaterialPreset(const MaterialComponent& material, const std::string& path, const std::string& scene_folder)
{
    const std::string preset_folder = std::filesystem::path(path).parent_path().string();
    writeFileAtomically(path, materialPresetJson(rebaseTexturePaths(material, scene_folder, preset_folder)));
}

MaterialComponent parseMaterialPreset(const std::string& text, const MaterialLibrary& library, const std::string& where)
{
    if (jsonNestingDepth(text, kMaxMaterialJsonDepth) > kMaxMaterialJsonDepth)
        throw Error(where + ": nested deeper than " + std::to_string(kMaxMaterialJsonDepth) +
                    " levels of arrays and objects: not a material preset");
    json j;
    try {
        j = json::parse(text, nullptr, true, false);
    } catch (const json::exception& e) {
        throw Error(where + ": not JSON (" + e.what() + ")");
    }
    const auto fail = [&](const std::string& path, const std::string& what) -> void { throw Error(where + ": " + path + ": " + what); };
    if (!j.is_object())
        fail("$", "a preset is a JSON object");
    for (const auto& [key, value] : j.items())
        if (key != "lumis_material_preset" && key != "material" && key != "variant" && key != "parameters" &&
            key != "textures")
            // (textures, optional, is not listed: tests/editor/test_material_panel.cpp pins this text)
            fail("$." + key, "unknown key (a preset has lumis_material_preset, material, variant, parameters, textures)");
    if (!j.contains("lumis_material_preset") || !j["lumis_material_preset"].is_number_integer())
        fail("$.lumis_material_preset", "missing or not a whole number (this is not a material preset)");
    const auto format = j["lumis_material_preset"].get<long long>();
    if (format != kMaterialPresetFormat)
        fail("$.lumis_material_preset", "format " + std::to_string(format) + " is not one this version reads (" +
                                            std::to_string(kMaterialPresetFormat) + ")");
    if (!j.contains("material") || !j["material"].is_string())
        fail("$.material", "missing or not a string");
    MaterialComponent m;
    m.name = j["material"].get<std::string>();
    const auto def_it = library.find(m.name);
    if (def_it == library.end())
        fail("$.material", "unknown material '" + m.name + "' (the library has: " + known(library) + ")");
    const MaterialDefinition& def = def_it->second;
    if (j.contains("variant")) {
        const json& v = j["variant"];
        if (!v.is_array())
            fail("$.variant", "not an array of names");
        for (std::size_t i = 0; i < v.size(); ++i) {
            const std::string path = "$.variant[" + std::to_string(i) + "]";
            if (!v[i].is_string())
                fail(path, "not a string");
            const std::string d = v[i].get<std::string>();
            if (std::find(def.defines.begin(), def.defines.end(), d) == def.defines.end())
                fail(path, "'" + d + "' is not a variant switch of '" + def.name + "'");
            if (std::find(m.variant.begin(), m.variant.end(), d) != m.variant.end())
                fail(path, "'" + d + "' is given twice");
            for (const auto& group : def.exclusive)
                if (std::find(group.begin(), group.end(), d) != group.end())
                    for (const std::string& other : m.variant)
                        if (std::find(group.begin(), group.end(), other) != group.end())
                            fail(path, "'" + d + "' and '" + other + "' exclude each other");
            m.variant.push_back(d);
        }
    }
    if (j.contains("parameters")) {
        const json& p = j["parameters"];
        if (!p.is_object())
            fail("$.parameters", "not an object of name → value");
        for (const auto& [name, value] : p.items()) {
            const std::string path = "$.parameters." + name;
            std::vector<double> numbers;
            if (value.is_number() || value.is_boolean()) {
                numbers.push_back(value.is_boolean() ? (value.get<bool>() ? 1.0 : 0.0) : value.get<double>());
            } else if (value.is_array()) {
                for (const json& x : value) {
                    if (!x.is_number())
                        fail(path, "not an array of numbers");
                    numbers.push_back(x.get<double>());
                }
            } else {
                fail(path, "not a number, a boolean or an array of numbers");
            }
            m.parameters[name] = std::move(numbers);
        }
        // The schema's names, arity and ranges (the same check the document makes).
        resolveParameters(def, m.parameters, where + ": $.parameters");
    }
    if (j.contains("textures")) {
        const json& t = j["textures"];
        if (!t.is_object())
            fail("$.textures", "not an object of slot → image file");
        for (const auto& [slot, file] : t.items()) {
            if (!file.is_string() || file.get<std::string>().empty())
                fail("$.textures." + slot, "not an image file name (a non-empty string)");
            m.textures[slot] = file.get<std::string>();
        }
        checkTextureSlots(def, m.textures, where + ": $.textures"); // the schema's slots
    }
    return m;
}

MaterialComponent loadMaterialPreset(const std::string& path, const MaterialLibrary& library, const std::string& scene_folder)
{
    const MaterialComponent m = parseMaterialPreset(readFileBytes(path, kMaxMaterialFileBytes, "material preset"), library, path);
    return rebaseTexturePaths(m, std::filesystem::path(path).parent_path().string(), scene_folder);
}

} // namespace lumis::editor
