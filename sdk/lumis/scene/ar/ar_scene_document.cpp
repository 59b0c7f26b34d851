#include <lumis/scene/ar/ar_scene_document.hpp>

#include <lumis/core/error.hpp>
#include <lumis/scene/document/commands.hpp>

#include <filesystem>

namespace lumis {
namespace {

// ArScene holds `folder / name`; the document holds `name` and resolves it against its file.
std::string relativeToScene(const std::string& resolved, const std::filesystem::path& folder)
{
    const std::filesystem::path path = resolved;
    if (path.is_absolute() || folder.empty())
        return resolved;
    const std::filesystem::path relative = path.lexically_relative(folder);
    return relative.empty() ? resolved : relative.string();
}

} // namespace

SceneDocument sceneDocumentOf(const ArScene& scene)
{
    const std::filesystem::path folder = std::filesystem::path(scene.file).parent_path();
    SceneDocument document(loadMaterialLibrary(scene.materials), scene.materials);
    document.setFile(scene.file);
    document.setAssetsOutsideFolderAllowed(true);
    const std::string where = scene.file.empty() ? std::string("the AR scene") : scene.file;
    try {
        SceneSettings settings;
        settings.camera = scene.camera;
        settings.frame = relativeToScene(scene.frame, folder);
        settings.panorama = relativeToScene(scene.panorama, folder);
        settings.catcher_z = scene.catcher_z;
        settings.catcher_size = scene.catcher_size;
        settings.catcher_albedo.rgb = scene.catcher_albedo;
        settings.catcher_composite = scene.catcher_composite;
        settings.catcher_shadow_lights = scene.catcher_shadow_lights;
        settings.panorama_position = scene.panorama_position;
        settings.estimate = scene.estimate;
        SetSettings set_settings(settings);
        document.apply(set_settings);
    } catch (const Error& e) {
        throw Error(where + ": " + e.what());
    }
    for (const SceneObject& object : scene.objects) {
        Node node;
        node.name = std::filesystem::path(object.model).stem().string();
        node.transform.position = object.position;
        node.transform.rotation_deg = object.rotation_deg;
        node.transform.scale = glm::dvec3(object.scale);
        node.model = ModelComponent{relativeToScene(object.model, folder)};
        node.material = MaterialComponent{object.material, object.variant, object.parameters, {}};
        AddNode add(std::move(node));
        try {
            document.apply(add);
        } catch (const Error& e) {
            throw Error(where + ": " + object.json_path + ": " + e.what());
        }
    }
    return document;
}

} // namespace lumis
