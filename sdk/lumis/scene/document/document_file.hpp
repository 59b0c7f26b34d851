#pragma once
// Scene files (docs/scene_document.md): the versioned format `"lumis_scene": 1` (nodes with ids,
// parents and components, and the scene-wide settings) and every AR scene file lumis read before
// it (samples/ar_room/scene.json: a camera, a frame, a panorama, a catcher and a flat list of
// objects), which loads as a document of root nodes and is saved in the versioned format.
#include <lumis/scene/document/scene_document.hpp>

#include <cstddef>
#include <cstdint>
#include <string>

namespace lumis {

// The format this version writes, and the newest it reads.
inline constexpr int kSceneDocumentFormat = 1;
// Limits on a scene file (docs/reliability.md), checked before parsing it.
inline constexpr std::uintmax_t kMaxSceneDocumentFileBytes = 4u << 20; // 4 MiB of JSON
inline constexpr std::size_t kMaxSceneDocumentJsonDepth = 32;          // nested arrays/objects

struct SceneDocumentLoadOptions {
    // Asset paths (models, scripts, frame, panorama, real mesh, materials folder) must lie inside
    // the scene file's folder: absolute paths and paths that climb out of it with ".." are
    // refused, so a scene from elsewhere reads nothing else on the machine. True accepts any path.
    bool allow_assets_outside_scene_folder = false;
};

// Reads and checks a scene file of either format; the materials come from `default_materials`
// unless the scene names its own folder. Throws lumis::Error naming the file and the JSON path of
// anything wrong: not a regular file, over the limits, invalid JSON, a newer "lumis_scene" than
// this version reads, a missing or mistyped value, an unknown key inside a known object (with
// the nearest known one), a material, variant or parameter the material library refuses, a bad
// id or parent, an asset that is missing, not a regular file, or outside the scene's folder.
// Unknown keys at the top level, in "settings" and in a node are kept (unknownKeys) and saved.
SceneDocument loadSceneDocument(const std::string& path, const std::string& default_materials,
                                const SceneDocumentLoadOptions& options = {});

// The document as format-1 JSON: keys sorted, numbers in their shortest exact form, nodes
// depth-first, so the same document always gives the same bytes. Relative asset paths are
// written relative to `folder` (the folder the file will be in; empty: the document's own).
std::string sceneDocumentJson(const SceneDocument& document, const std::string& folder = {});

// Writes sceneDocumentJson to `path` atomically (a temporary beside it, fsync, rename): on any
// failure it throws lumis::Error naming the path and the old file is left as it was.
void saveSceneDocument(const SceneDocument& document, const std::string& path);

} // namespace lumis
