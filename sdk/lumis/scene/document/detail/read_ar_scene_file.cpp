// The AR scene files lumis read before the document (samples/ar_room/scene.json): a camera, a
// frame, a panorama, a catcher, a flat list of objects and, as a document's settings have them,
// the panorama's position and the estimate's settings (light pins). Each object becomes a root node (ids
// 1, 2, … in file order, named after its model's file). The same keys, limits, asset rules and
// errors as loadArScene.
#include <lumis/scene/document/detail/document_checks.hpp>
#include <lumis/scene/document/detail/scene_json.hpp>

#include <filesystem>

namespace lumis::document_detail {
namespace {

constexpr std::string_view kSceneKeys[] = {"description", "camera",    "frame",    "panorama",         "catcher",
                                           "objects",     "materials", "estimate", "panorama_position"};
constexpr std::string_view kObjectKeys[] = {"description", "model", "position", "rotation_deg", "scale",
                                            "material", "parameters", "variant"};

Node readObject(const SceneJson& in, const std::string& p, const json& o, NodeId id, const LoadedScene& scene)
{
    in.checkKeys(o, p, kObjectKeys);
    Node n;
    n.id = id;
    n.model = ModelComponent{in.assetFile(p + ".model", in.field(o, p, "model"), "model")};
    n.name = std::filesystem::path(n.model->path).stem().string();
    if (const json* v = in.optional(o, "description"))
        n.description = in.text(p + ".description", *v);
    if (const json* v = in.optional(o, "position"))
        n.transform.position = in.vec3(p + ".position", *v);
    if (const json* v = in.optional(o, "rotation_deg"))
        n.transform.rotation_deg = in.vec3(p + ".rotation_deg", *v);
    if (const json* v = in.optional(o, "scale")) {
        const double scale = in.number(p + ".scale", *v);
        if (scale <= 0.0)
            in.fail(p + ".scale", "must be positive");
        n.transform.scale = glm::dvec3(scale);
    }
    MaterialComponent material;
    if (const json* v = in.optional(o, "material")) {
        if (!v->is_string())
            in.fail(p + ".material", "expected a material name");
        material.name = v->get<std::string>();
    }
    if (const json* parameters = in.optional(o, "parameters")) {
        if (!parameters->is_object())
            in.fail(p + ".parameters", "expected an object of name: value");
        for (const auto& [name, value] : parameters->items())
            material.parameters[name] = in.numbers(p + ".parameters." + name, value);
    }
    if (const json* variant = in.optional(o, "variant")) {
        if (!variant->is_array())
            in.fail(p + ".variant", "expected an array of switch names");
        for (std::size_t i = 0; i < variant->size(); ++i) {
            if (!(*variant)[i].is_string())
                in.fail(p + ".variant[" + std::to_string(i) + "]", "expected a switch name");
            material.variant.push_back((*variant)[i].get<std::string>());
        }
    }
    checkMaterial(material, scene.library, scene.library_folder, in.where(p), in.where(p + ".material"));
    n.material = std::move(material);
    return n;
}

} // namespace

LoadedScene readArSceneFile(const SceneJson& in, const json& j)
{
    in.checkKeys(j, "$", kSceneKeys);
    LoadedScene scene;
    SceneSettings& s = scene.settings;
    if (const json* v = in.optional(j, "description"))
        s.description = in.text("$.description", *v);
    if (const json* materials = in.optional(j, "materials"))
        s.materials = in.assetFolder("$.materials", *materials);
    s.camera = in.camera("$.camera", in.field(j, "$", "camera"));
    s.frame = in.assetFile("$.frame", in.field(j, "$", "frame"), "AR camera frame");
    s.panorama = in.assetFile("$.panorama", in.field(j, "$", "panorama"), "panorama");
    if (const json* c = in.optional(j, "catcher"))
        in.catcher("$.catcher", *c, s);
    // The same keys as a document's settings (docs/scene_document.md), at the top level.
    if (const json* v = in.optional(j, "panorama_position"))
        s.panorama_position = in.vec3("$.panorama_position", *v);
    if (const json* e = in.optional(j, "estimate"))
        in.estimate("$.estimate", *e, s.estimate);
    checkSettings(s, in.allowOutside(), in.where("$"));
    const json& objects = in.field(j, "$", "objects");
    if (!objects.is_array())
        in.fail("$.objects", "expected an array");
    if (objects.size() > static_cast<std::size_t>(kMaxSceneDocumentModels))
        in.fail("$.objects", std::to_string(objects.size()) + " objects, more than " + std::to_string(kMaxSceneDocumentModels) +
                                 " (kMaxSceneDocumentModels)");
    in.loadLibrary(scene);
    for (std::size_t k = 0; k < objects.size(); ++k) {
        const std::string path = "$.objects[" + std::to_string(k) + "]";
        scene.nodes.push_back(readObject(in, path, objects[k], k + 1, scene));
        scene.node_paths.push_back(path);
    }
    scene.next_id = objects.size() + 1;
    return scene;
}

} // namespace lumis::document_detail
