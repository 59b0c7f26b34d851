#pragma once
// An ArScene (ar_scene.hpp: what loadArScene read, or one made in code) as a scene document: each
// object a root node with its model, transform and material, the camera, frame, panorama,
// catcher, materials folder, panorama position and estimate settings as the settings. LiveArScene and renderArScene draw an ArScene
// through it, so both kinds of scene are drawn by one code path (SceneView).
#include <lumis/scene/ar/ar_scene.hpp>
#include <lumis/scene/document/scene_document.hpp>

namespace lumis {

// The document of `scene`: its file is scene.file and its asset paths are the scene's, relative
// to the scene's folder (ArScene holds them resolved). The paths were checked by loadArScene, so
// they may lie anywhere (assetsOutsideFolderAllowed). Throws lumis::Error naming the file and
// the object for what the document refuses (a material, variant or parameter the library does
// not have, a scale that is not positive, more than kMaxSceneDocumentModels objects).
SceneDocument sceneDocumentOf(const ArScene& scene);

} // namespace lumis
