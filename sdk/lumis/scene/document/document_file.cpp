// Scene files in and out. Reading: either format through its reader (detail/), then one
// document. Writing: format 1 as one nlohmann::json (objects are std::maps, so keys come out
// sorted; doubles print in their shortest exact form), so equal documents give equal bytes.
#include <lumis/scene/document/document_file.hpp>

#include <lumis/core/error.hpp>
#include <lumis/core/io/file_io.hpp>
#include <lumis/scene/document/detail/scene_json.hpp>

#include <filesystem>

namespace lumis {

using document_detail::json;

SceneDocument loadSceneDocument(const std::string& path, const std::string& default_materials, const SceneDocumentLoadOptions& options)
{
    const json j = document_detail::parseSceneFile(path);
    const document_detail::SceneJson in(path, default_materials, options);
    document_detail::LoadedScene scene;
    try {
        in.requireObject(j, "$");
        scene = j.contains("lumis_scene") ? document_detail::readSceneFormat1(in, j) : document_detail::readArSceneFile(in, j);
    } catch (const json::exception& e) { // a check above missed a type: still name the file
        throw Error(path + ": " + e.what());
    }
    SceneDocument doc({}, default_materials);
    doc.setFile(path);
    doc.setAssetsOutsideFolderAllowed(options.allow_assets_outside_scene_folder);
    doc.setMaterialLibrary(std::move(scene.library), scene.library_folder);
    doc.setUnknownKeys(std::move(scene.unknown_keys));
    try {
        doc.assign(std::move(scene.settings), std::move(scene.nodes), scene.next_id);
    } catch (const Error& e) {
        throw Error(path + ": " + e.what());
    }
    return doc;
}

namespace {

json vec3(const glm::dvec3& v) { return json::array({v.x, v.y, v.z}); }

// Kept keys go back as they came (their JSON text), beside the known ones.
void addUnknown(json& j, const UnknownKeys& keys)
{
    for (const auto& [key, text] : keys) {
        if (j.contains(key))
            continue;
        try {
            j[key] = json::parse(text);
        } catch (const json::exception&) { // set in code, not read from a file
            throw Error("cannot save the kept key '" + key.substr(0, 80) + "': its value is not JSON text");
        }
    }
}

class Writer {
public:
    Writer(const SceneDocument& doc, const std::string& folder)
    {
        namespace fs = std::filesystem;
        const auto absoluteFolder = [](const fs::path& p) { return fs::absolute(p.empty() ? fs::path(".") : p).lexically_normal(); };
        from_ = absoluteFolder(fs::path(doc.file()).parent_path());
        to_ = folder.empty() ? from_ : absoluteFolder(folder);
        std::error_code from_error, to_error;
        rebase_ = fs::weakly_canonical(from_, from_error) != fs::weakly_canonical(to_, to_error);
    }

    // An asset path relative to the document's folder, relative to the new file's folder.
    std::string path(const std::string& asset) const
    {
        const std::filesystem::path p = asset;
        if (!rebase_ || p.is_absolute())
            return asset;
        const std::filesystem::path relative = (from_ / p).lexically_normal().lexically_relative(to_);
        return relative.empty() ? (from_ / p).lexically_normal().string() : relative.generic_string();
    }

private:
    bool rebase_ = false;
    std::filesystem::path from_, to_;
};

json settingsJson(const SceneSettings& s, const Writer& w)
{
    json j;
    const PinholeCamera& c = s.camera;
    json rows = json::array();
    for (int row = 0; row < 3; ++row)
        rows.push_back(json::array({c.rotation[0][row], c.rotation[1][row], c.rotation[2][row]}));
    if (c.width != 0 || c.height != 0)
        j["camera"] = {{"width", c.width}, {"height", c.height}, {"fx", c.fx}, {"fy", c.fy}, {"cx", c.cx}, {"cy", c.cy},
                       {"R", rows}, {"t", vec3(c.translation)}};
    j["catcher"] = {{"z", s.catcher_z}, {"size", s.catcher_size}, {"albedo", vec3(s.catcher_albedo.rgb)}};
    if (s.catcher_composite != CompositeForm::Ratio) // the default is left out
        j["catcher"]["composite"] = toString(s.catcher_composite);
    if (s.catcher_shadow_lights != kDefaultShadowLights)
        j["catcher"]["shadow_lights"] = s.catcher_shadow_lights;
    const EstimateSettings& e = s.estimate;
    j["estimate"] = {{"filter_lights", e.filter_lights}, {"detection_width", e.detection_width}, {"cube_face_size", e.cube_face_size}};
    if (e.detection_ratio)
        j["estimate"]["detection_ratio"] = *e.detection_ratio;
    if (e.min_power_fraction)
        j["estimate"]["min_power_fraction"] = *e.min_power_fraction;
    if (!e.light_pins.empty()) {
        json pins = json::array();
        for (const LightPin& pin : e.light_pins) {
            json pj = {{"match", {pin.match_azimuth_deg, pin.match_elevation_deg}}, {"suppress", pin.suppress}};
            if (!pin.suppress)
                pj.update({{"azimuth_deg", pin.azimuth_deg}, {"elevation_deg", pin.elevation_deg}, {"colour", vec3(pin.colour)},
                           {"irradiance", pin.irradiance}, {"angular_radius_deg", pin.angular_radius_deg}});
            if (!pin.suppress && pin.distance_m) // absent: the pin is a direction only
                pj["distance_m"] = *pin.distance_m;
            pins.push_back(std::move(pj));
        }
        j["estimate"]["light_pins"] = std::move(pins);
    }
    if (s.panorama_position)
        j["panorama_position"] = vec3(*s.panorama_position);
    if (!s.description.empty())
        j["description"] = s.description;
    for (const auto& [value, key] : {std::pair{&s.frame, "frame"}, std::pair{&s.panorama, "panorama"},
                                     std::pair{&s.panorama_calibration, "panorama_calibration"},
                                     std::pair{&s.real_mesh, "real_mesh"}, std::pair{&s.materials, "materials"}})
        if (!value->empty())
            j[key] = w.path(*value);
    addUnknown(j, s.unknown_keys);
    return j;
}

json propertyJson(const PropertyValue& value)
{
    if (const double* d = std::get_if<double>(&value))
        return *d;
    if (const bool* b = std::get_if<bool>(&value))
        return *b;
    if (const Colour* c = std::get_if<Colour>(&value))
        return {{"colour", vec3(c->rgb)}};
    return {{"node", std::get<NodeRef>(value).id}};
}

const char* lightKind(VirtualLightKind kind)
{
    switch (kind) {
    case VirtualLightKind::Directional: return "directional";
    case VirtualLightKind::Spot: return "spot";
    case VirtualLightKind::Point: break;
    }
    return "point";
}

json nodeJson(const Node& n, const Writer& w)
{
    json j;
    j["id"] = n.id;
    j["name"] = n.name;
    if (!n.description.empty())
        j["description"] = n.description;
    if (n.parent != kNoNode)
        j["parent"] = n.parent;
    j["visible"] = n.visible;
    j["transform"] = {{"position", vec3(n.transform.position)}, {"rotation_deg", vec3(n.transform.rotation_deg)},
                      {"scale", vec3(n.transform.scale)}};
    if (n.model)
        j["model"] = {{"path", w.path(n.model->path)}};
    if (n.material) {
        json parameters = json::object();
        for (const auto& [name, values] : n.material->parameters)
            parameters[name] = values;
        j["material"] = {{"name", n.material->name}, {"variant", n.material->variant}, {"parameters", parameters}};
        if (!n.material->textures.empty()) {
            json textures = json::object();
            for (const auto& [slot, file] : n.material->textures)
                textures[slot] = w.path(file);
            j["material"]["textures"] = std::move(textures);
        }
    }
    if (n.script) {
        json properties = json::object();
        for (const auto& [name, value] : n.script->properties)
            properties[name] = propertyJson(value);
        j["script"] = {{"path", w.path(n.script->path)}, {"properties", properties}};
    }
    if (n.light) {
        const VirtualLightComponent& l = *n.light;
        j["light"] = {{"kind", lightKind(l.kind)}, {"colour", vec3(l.colour.rgb)}, {"intensity", l.intensity},
                      {"range", l.range}, {"spot_angle_deg", l.spot_angle_deg}, {"enabled", l.enabled}};
    }
    addUnknown(j, n.unknown_keys);
    return j;
}

} // namespace

std::string sceneDocumentJson(const SceneDocument& document, const std::string& folder)
{
    const Writer w(document, folder);
    json j;
    j["lumis_scene"] = kSceneDocumentFormat;
    j["next_id"] = document.nextId();
    j["settings"] = settingsJson(document.settings(), w);
    json nodes = json::array();
    document.forEachNode([&](const Node& n) { nodes.push_back(nodeJson(n, w)); });
    j["nodes"] = std::move(nodes);
    addUnknown(j, document.unknownKeys());
    return j.dump(2) + "\n";
}

void saveSceneDocument(const SceneDocument& document, const std::string& path)
{
    const std::string folder = std::filesystem::path(path).parent_path().string();
    writeFileAtomically(path, sceneDocumentJson(document, folder.empty() ? "." : folder));
}

} // namespace lumis
