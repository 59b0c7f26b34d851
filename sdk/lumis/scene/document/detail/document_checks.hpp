#pragma once
// The checks every change to a scene document passes, shared by the edit operations
// (DocumentEdit) and the file loader. Each throws lumis::Error whose message starts with `where`
// (e.g. "node 3 ('lamp') light.range" or "scene.json: $.nodes[2].light.range").
#include <lumis/scene/document/scene_document.hpp>

#include <functional>
#include <string>

namespace lumis::document_detail {

// "node 3 ('lamp')", or "node 3" when it has no name: how errors name a node.
std::string describe(const Node& node);

void checkText(const std::string& text, const std::string& where);
void checkFinite(double value, const std::string& where);
// An asset path: not empty, and (unless allowed) neither absolute nor climbing out of the
// scene's folder with "..".
void checkAssetPath(const std::string& path, bool allow_outside, const std::string& where);

// Where a camera's frames come from (settings.frame, settings.panorama): a V4L2 device
// "/dev/videoN" (always allowed: it is a camera, not an asset), else an asset path (a file, a
// folder of images or a printf pattern such as "frames/%04d.exr").
bool isCameraDevice(const std::string& location);
void checkSourceLocation(const std::string& location, bool allow_outside, const std::string& where);

void checkTransform(const Transform& transform, const std::string& where);
void checkColour(const Colour& colour, const std::string& where);
// The name in the library, the variant's switches among its defines (at most one of each
// exclusive group), the parameters against its schema (resolveParameters), the texture slots
// among its slots (checkTextureSlots). Errors name where.name (or `name_where`), where.variant[i],
// where.parameters.NAME and where.textures.SLOT.
void checkMaterial(const MaterialComponent& material, const MaterialLibrary& library, const std::string& library_folder,
                   const std::string& where, const std::string& name_where = {});
// The texture slots' names (identifiers) and image paths (checkAssetPath); at most
// kMaxSceneDocumentTextures.
void checkMaterialTextures(const MaterialComponent& material, bool allow_outside, const std::string& where);
// A property name: a Lua identifier of at most 64 characters.
void checkPropertyName(const std::string& name, const std::string& where);
// `known_id` answers for NodeRef values: whether the document has handed that id out (a
// reference to a removed node stays valid data; a script finds the node gone). kNoNode is fine.
void checkPropertyValue(const PropertyValue& value, const std::function<bool(NodeId)>& known_id, const std::string& where);
void checkScript(const ScriptComponent& script, bool allow_outside, const std::function<bool(NodeId)>& known_id,
                 const std::string& where);
void checkLight(const VirtualLightComponent& light, const std::string& where);
// Everything but the material library (setSettings checks that by loading it).
void checkSettings(const SceneSettings& settings, bool allow_outside, const std::string& where);

} // namespace lumis::document_detail
