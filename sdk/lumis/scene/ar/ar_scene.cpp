// loadArScene: an AR scene file read as a scene document (document_file.hpp reads both formats
// with one set of checks) and given back as the flat ArScene, which has no hierarchy.
#include <lumis/scene/ar/ar_scene.hpp>

#include <lumis/core/error.hpp>
#include <lumis/scene/document/document_file.hpp>

#include <string_view>
#include <utility>

namespace lumis {
namespace {

// The document reader's errors name its limits and options; an ArScene's caller knows the same
// limits (equal values, asserted below) by the names of ar_scene.hpp.
constexpr std::pair<std::string_view, std::string_view> kArSceneNames[] = {
    {"kMaxSceneDocumentFileBytes", "kMaxArSceneFileBytes"},   {"kMaxSceneDocumentJsonDepth", "kMaxArSceneJsonDepth"},
    {"kMaxSceneDocumentModels", "kMaxArSceneObjects"},        {"kMaxSceneDocumentCameraSide", "kMaxArCameraSide"},
    {"kMaxSceneDocumentCameraPixels", "kMaxArCameraPixels"}, {"SceneDocumentLoadOptions", "ArSceneLoadOptions"},
};

std::string inArSceneNames(std::string message)
{
    for (const auto& [document_name, scene_name] : kArSceneNames)
        for (std::size_t at = message.find(document_name); at != std::string::npos; at = message.find(document_name, at))
            message.replace(at, document_name.size(), scene_name);
    return message;
}

static_assert(kMaxArSceneFileBytes == kMaxSceneDocumentFileBytes && kMaxArSceneJsonDepth == kMaxSceneDocumentJsonDepth &&
              kMaxArSceneObjects == kMaxSceneDocumentModels && kMaxArCameraSide == kMaxSceneDocumentCameraSide &&
              kMaxArCameraPixels == kMaxSceneDocumentCameraPixels);

// What an ArScene cannot hold: a document with more than a flat list of uniformly scaled models.
void checkFlat(const SceneDocument& document, const Node& n, const std::string& where)
{
    std::string what;
    if (n.parent != kNoNode || !n.children.empty())
        what = "is part of a hierarchy";
    else if (!n.model)
        what = "has no model";
    else if (n.transform.scale.x != n.transform.scale.y || n.transform.scale.x != n.transform.scale.z)
        what = "is scaled unevenly";
    else if (n.light || n.script)
        what = n.light ? "is a virtual light" : "has a script";
    else if (n.material && !n.material->textures.empty())
        what = "has texture slots";
    if (!what.empty())
        throw Error(document.file() + ": " + where + " (node " + std::to_string(n.id) + ") " + what +
                    ", which an ArScene cannot hold: read the scene with loadSceneDocument");
}

} // namespace

ArScene loadArScene(const std::string& path, const std::string& default_materials, const ArSceneLoadOptions& options)
{
    SceneDocumentLoadOptions document_options;
    document_options.allow_assets_outside_scene_folder = options.allow_assets_outside_scene_folder;
    SceneDocument document;
    try {
        document = loadSceneDocument(path, default_materials, document_options);
    } catch (const Error& e) {
        throw Error(inArSceneNames(e.what()));
    }
    const SceneSettings& settings = document.settings();
    ArScene scene;
    scene.file = path;
    scene.camera = settings.camera;
    scene.frame = document.resolvePath(settings.frame);
    scene.panorama = document.resolvePath(settings.panorama);
    scene.catcher_z = settings.catcher_z;
    scene.catcher_size = settings.catcher_size;
    scene.catcher_albedo = settings.catcher_albedo.rgb;
    scene.catcher_composite = settings.catcher_composite;
    scene.catcher_shadow_lights = settings.catcher_shadow_lights;
    scene.materials = document.materialsFolder();
    scene.panorama_position = settings.panorama_position;
    scene.estimate = settings.estimate;
    for (const NodeId id : document.roots()) {
        const Node& n = *document.node(id);
        SceneObject object;
        object.json_path = "$.objects[" + std::to_string(scene.objects.size()) + "]";
        checkFlat(document, n, object.json_path);
        object.model = document.resolvePath(n.model->path);
        object.position = n.transform.position;
        object.rotation_deg = n.transform.rotation_deg;
        object.scale = n.transform.scale.x;
        if (n.material) {
            object.material = n.material->name;
            object.parameters = n.material->parameters;
            object.variant = n.material->variant;
        }
        scene.objects.push_back(std::move(object));
    }
    return scene;
}

} // namespace lumis
