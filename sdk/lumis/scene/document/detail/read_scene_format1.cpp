// The versioned scene format ("lumis_scene": 1, docs/scene_document.md): settings and a flat
// list of nodes with ids and parents. Unknown keys at the top, in "settings" and in a node are
// kept for saving (a newer component, another tool's data); inside a known object they are errors.
#include <lumis/scene/document/detail/document_checks.hpp>
#include <lumis/scene/document/detail/scene_json.hpp>

#include <algorithm>
#include <map>
#include <set>

namespace lumis::document_detail {
namespace {

constexpr std::string_view kTopKeys[] = {"lumis_scene", "next_id", "settings", "nodes"};
constexpr std::string_view kSettingsKeys[] = {"description", "camera", "frame", "panorama", "panorama_calibration",
                                              "panorama_position", "catcher", "real_mesh", "materials", "estimate"};
constexpr std::string_view kNodeKeys[] = {"id", "name", "description", "parent", "visible", "transform",
                                          "model", "material", "script", "light"};
constexpr std::string_view kTransformKeys[] = {"position", "rotation_deg", "scale"};
constexpr std::string_view kModelKeys[] = {"path"};
constexpr std::string_view kMaterialKeys[] = {"name", "variant", "parameters", "textures"};
constexpr std::string_view kScriptKeys[] = {"path", "properties"};
constexpr std::string_view kLightKeys[] = {"kind", "colour", "intensity", "range", "spot_angle_deg", "enabled"};

constexpr long long kMaxId = 1ll << 53; // ids are JSON numbers: exact as doubles below 2^53

SceneSettings readSettings(const SceneJson& in, const json& j)
{
    const std::string p = "$.settings";
    SceneSettings s;
    s.unknown_keys = in.keepUnknownKeys(j, p, kSettingsKeys);
    if (const json* v = in.optional(j, "description"))
        s.description = in.text(p + ".description", *v);
    if (const json* v = in.optional(j, "camera"))
        s.camera = in.camera(p + ".camera", *v);
    if (const json* v = in.optional(j, "frame"))
        s.frame = in.sourceLocation(p + ".frame", *v, "AR camera frame");
    if (const json* v = in.optional(j, "panorama"))
        s.panorama = in.sourceLocation(p + ".panorama", *v, "panorama");
    if (const json* v = in.optional(j, "panorama_calibration"))
        s.panorama_calibration = in.assetFile(p + ".panorama_calibration", *v, "dual-fisheye calibration");
    if (const json* v = in.optional(j, "real_mesh"))
        s.real_mesh = in.assetFile(p + ".real_mesh", *v, "real-scene mesh");
    if (const json* v = in.optional(j, "materials"))
        s.materials = in.assetFolder(p + ".materials", *v);
    if (const json* c = in.optional(j, "catcher"))
        in.catcher(p + ".catcher", *c, s);
    if (const json* v = in.optional(j, "panorama_position"))
        s.panorama_position = in.vec3(p + ".panorama_position", *v);
    if (const json* e = in.optional(j, "estimate"))
        in.estimate(p + ".estimate", *e, s.estimate);
    checkSettings(s, in.allowOutside(), in.where(p));
    return s;
}

PropertyValue readProperty(const SceneJson& in, const std::string& p, const json& v)
{
    if (v.is_boolean())
        return v.get<bool>();
    if (v.is_number())
        return in.number(p, v);
    if (v.is_object() && v.size() == 1 && v.contains("colour"))
        return Colour{in.vec3(p + ".colour", v["colour"])};
    if (v.is_object() && v.size() == 1 && v.contains("node"))
        return NodeRef{static_cast<NodeId>(in.wholeNumber(p + ".node", v["node"], 0, kMaxId))};
    in.fail(p, "expected a number, true/false, {\"colour\": [r, g, b]} or {\"node\": id}");
}

VirtualLightComponent readLight(const SceneJson& in, const std::string& p, const json& j)
{
    in.checkKeys(j, p, kLightKeys);
    VirtualLightComponent light;
    const std::string kind = in.text(p + ".kind", in.field(j, p, "kind"));
    if (kind == "directional")
        light.kind = VirtualLightKind::Directional;
    else if (kind == "point")
        light.kind = VirtualLightKind::Point;
    else if (kind == "spot")
        light.kind = VirtualLightKind::Spot;
    else
        in.fail(p + ".kind", "expected directional, point or spot, not '" + kind.substr(0, 80) + "'");
    if (const json* v = in.optional(j, "colour"))
        light.colour.rgb = in.vec3(p + ".colour", *v);
    if (const json* v = in.optional(j, "intensity"))
        light.intensity = in.number(p + ".intensity", *v);
    if (const json* v = in.optional(j, "range"))
        light.range = in.number(p + ".range", *v);
    if (const json* v = in.optional(j, "spot_angle_deg"))
        light.spot_angle_deg = in.number(p + ".spot_angle_deg", *v);
    if (const json* v = in.optional(j, "enabled"))
        light.enabled = in.boolean(p + ".enabled", *v);
    checkLight(light, in.where(p));
    return light;
}

Node readNode(const SceneJson& in, const std::string& p, const json& j, const LoadedScene& scene)
{
    Node n;
    n.unknown_keys = in.keepUnknownKeys(j, p, kNodeKeys);
    n.id = static_cast<NodeId>(in.wholeNumber(p + ".id", in.field(j, p, "id"), 1, kMaxId));
    if (const json* v = in.optional(j, "parent"))
        n.parent = static_cast<NodeId>(in.wholeNumber(p + ".parent", *v, 0, kMaxId));
    if (const json* v = in.optional(j, "name"))
        n.name = in.text(p + ".name", *v);
    if (const json* v = in.optional(j, "description"))
        n.description = in.text(p + ".description", *v);
    if (const json* v = in.optional(j, "visible"))
        n.visible = in.boolean(p + ".visible", *v);
    if (const json* t = in.optional(j, "transform")) {
        in.checkKeys(*t, p + ".transform", kTransformKeys);
        if (const json* v = in.optional(*t, "position"))
            n.transform.position = in.vec3(p + ".transform.position", *v);
        if (const json* v = in.optional(*t, "rotation_deg"))
            n.transform.rotation_deg = in.vec3(p + ".transform.rotation_deg", *v);
        if (const json* v = in.optional(*t, "scale"))
            n.transform.scale = in.vec3(p + ".transform.scale", *v);
        checkTransform(n.transform, in.where(p + ".transform"));
    }
    if (const json* m = in.optional(j, "model")) {
        in.checkKeys(*m, p + ".model", kModelKeys);
        n.model = ModelComponent{in.assetFile(p + ".model.path", in.field(*m, p + ".model", "path"), "model")};
    }
    if (const json* m = in.optional(j, "material")) {
        const std::string at = p + ".material";
        in.checkKeys(*m, at, kMaterialKeys);
        MaterialComponent material;
        material.name = in.text(at + ".name", in.field(*m, at, "name"));
        if (const json* variant = in.optional(*m, "variant")) {
            if (!variant->is_array())
                in.fail(at + ".variant", "expected an array of switch names");
            for (std::size_t i = 0; i < variant->size(); ++i)
                material.variant.push_back(in.text(at + ".variant[" + std::to_string(i) + "]", (*variant)[i]));
        }
        if (const json* parameters = in.optional(*m, "parameters")) {
            if (!parameters->is_object())
                in.fail(at + ".parameters", "expected an object of name: value");
            for (const auto& [name, value] : parameters->items())
                material.parameters[name] = in.numbers(at + ".parameters." + name, value);
        }
        if (const json* textures = in.optional(*m, "textures")) {
            if (!textures->is_object())
                in.fail(at + ".textures", "expected an object of slot: image file");
            for (const auto& [slot, file] : textures->items())
                material.textures[slot] = in.assetFile(at + ".textures." + slot, file, "texture");
        }
        checkMaterial(material, scene.library, scene.library_folder, in.where(at));
        checkMaterialTextures(material, in.allowOutside(), in.where(at));
        n.material = std::move(material);
    }
    if (const json* s = in.optional(j, "script")) {
        const std::string at = p + ".script";
        in.checkKeys(*s, at, kScriptKeys);
        ScriptComponent script;
        script.path = in.assetFile(at + ".path", in.field(*s, at, "path"), "script");
        if (const json* properties = in.optional(*s, "properties")) {
            if (!properties->is_object())
                in.fail(at + ".properties", "expected an object of name: value");
            for (const auto& [name, value] : properties->items())
                script.properties[name] = readProperty(in, at + ".properties." + name, value);
        }
        checkScript(script, in.allowOutside(), [&](NodeId id) { return id < scene.next_id; }, in.where(at));
        n.script = std::move(script);
    }
    if (const json* l = in.optional(j, "light"))
        n.light = readLight(in, p + ".light", *l);
    return n;
}

// Orders the nodes parents first, each listing its children in file order; refuses unknown
// parents, cycles and trees deeper than the limit.
void buildTree(const SceneJson& in, LoadedScene& scene)
{
    std::map<NodeId, std::size_t> index;
    for (std::size_t k = 0; k < scene.nodes.size(); ++k)
        if (!index.emplace(scene.nodes[k].id, k).second)
            in.fail(scene.node_paths[k] + ".id", "id " + std::to_string(scene.nodes[k].id) + " is also the id of " +
                                                     scene.node_paths[index[scene.nodes[k].id]]);
    std::vector<std::size_t> roots;
    for (std::size_t k = 0; k < scene.nodes.size(); ++k) {
        Node& n = scene.nodes[k];
        if (n.parent == kNoNode) {
            roots.push_back(k);
            continue;
        }
        const auto parent = index.find(n.parent);
        if (parent == index.end())
            in.fail(scene.node_paths[k] + ".parent", "no node has id " + std::to_string(n.parent));
        scene.nodes[parent->second].children.push_back(n.id);
    }
    // Depth-first from the roots: a node never reached is on a cycle.
    std::vector<Node> ordered;
    std::vector<std::string> paths;
    std::vector<std::pair<std::size_t, int>> stack;
    for (auto it = roots.rbegin(); it != roots.rend(); ++it)
        stack.emplace_back(*it, 1);
    while (!stack.empty()) {
        const auto [k, depth] = stack.back();
        stack.pop_back();
        if (depth > kMaxSceneDocumentTreeDepth)
            in.fail(scene.node_paths[k], "the tree is more than " + std::to_string(kMaxSceneDocumentTreeDepth) +
                                             " levels deep (kMaxSceneDocumentTreeDepth)");
        const Node& n = scene.nodes[k];
        for (auto c = n.children.rbegin(); c != n.children.rend(); ++c)
            stack.emplace_back(index[*c], depth + 1);
        ordered.push_back(n);
        paths.push_back(scene.node_paths[k]);
    }
    if (ordered.size() != scene.nodes.size())
        for (std::size_t k = 0; k < scene.nodes.size(); ++k)
            if (std::find(paths.begin(), paths.end(), scene.node_paths[k]) == paths.end())
                in.fail(scene.node_paths[k] + ".parent", "node " + std::to_string(scene.nodes[k].id) +
                                                             " is its own ancestor (the parents form a cycle)");
    scene.nodes = std::move(ordered);
    scene.node_paths = std::move(paths);
}

} // namespace

LoadedScene readSceneFormat1(const SceneJson& in, const json& j)
{
    LoadedScene scene;
    scene.unknown_keys = in.keepUnknownKeys(j, "$", kTopKeys);
    const long long format = in.wholeNumber("$.lumis_scene", in.field(j, "$", "lumis_scene"), 1, 1ll << 30);
    if (format > kSceneDocumentFormat)
        in.fail("$.lumis_scene", "format " + std::to_string(format) + " was written by a newer lumis; this version reads format " +
                                     std::to_string(kSceneDocumentFormat) + " and the AR scene files before it");
    scene.settings = readSettings(in, in.field(j, "$", "settings"));
    in.loadLibrary(scene);
    const json& nodes = in.field(j, "$", "nodes");
    if (!nodes.is_array())
        in.fail("$.nodes", "expected an array");
    if (nodes.size() > static_cast<std::size_t>(kMaxSceneDocumentNodes))
        in.fail("$.nodes", std::to_string(nodes.size()) + " nodes, more than " + std::to_string(kMaxSceneDocumentNodes) +
                               " (kMaxSceneDocumentNodes)");
    // next_id first: script properties may refer to ids handed out before (removed nodes).
    NodeId max_id = 0;
    for (const json& n : nodes)
        if (n.is_object() && n.contains("id") && n["id"].is_number()) {
            const double id = n["id"].get<double>(); // 3.0 is id 3 too; bad ids fail in readNode
            if (id >= 1.0 && id <= static_cast<double>(kMaxId))
                max_id = std::max(max_id, static_cast<NodeId>(id));
        }
    scene.next_id = max_id + 1;
    if (const json* v = in.optional(j, "next_id")) {
        const NodeId next = static_cast<NodeId>(in.wholeNumber("$.next_id", *v, 1, kMaxId));
        if (next <= std::min<NodeId>(max_id, kMaxId))
            in.fail("$.next_id", std::to_string(next) + " is not above every node's id (the largest is " + std::to_string(max_id) + ")");
        scene.next_id = next;
    }
    int models = 0;
    for (std::size_t k = 0; k < nodes.size(); ++k) {
        const std::string path = "$.nodes[" + std::to_string(k) + "]";
        scene.nodes.push_back(readNode(in, path, nodes[k], scene));
        scene.node_paths.push_back(path);
        if (scene.nodes.back().model && ++models > kMaxSceneDocumentModels)
            in.fail(path + ".model", std::to_string(models) + " nodes with a model, more than " +
                                         std::to_string(kMaxSceneDocumentModels) + " (kMaxSceneDocumentModels)");
    }
    buildTree(in, scene);
    return scene;
}

} // namespace lumis::document_detail
