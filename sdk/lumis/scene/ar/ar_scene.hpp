#pragma once
// AR scene files (JSON): the AR camera, its frame and the 360° panorama, the real floor (the
// shadow catcher) and the virtual objects with their materials (docs/rendering.md). LiveArScene
// (live/live_ar_scene.hpp) builds the graph from one; renderArScene (live/still_frame.hpp)
// renders one frame of it.
#include <lumis/core/spatial/pinhole_camera.hpp>
#include <lumis/scene/document/scene_document.hpp>

#include <glm/vec3.hpp>

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace lumis {

// Limits on a scene file (docs/reliability.md): larger input is refused with an Error, never
// allocated. A scene file is a page of JSON; its camera is what the renderer allocates (three
// float RGB buffers and a depth buffer per pass: ~230 bytes a pixel in all).
inline constexpr std::uintmax_t kMaxArSceneFileBytes = 4u << 20; // 4 MiB of JSON
inline constexpr std::size_t kMaxArSceneJsonDepth = 32;                  // nested arrays/objects
inline constexpr int kMaxArSceneObjects = 256;                   // each loads a glTF model
inline constexpr int kMaxArCameraSide = 8192;                    // camera width and height, pixels
inline constexpr long long kMaxArCameraPixels = 32ll << 20;      // width × height (~7.5 GB at 16384²)

struct SceneObject {
    std::string model;                  // glTF path (resolved)
    glm::dvec3 position{0.0};           // metres, world (Z up)
    glm::dvec3 rotation_deg{0.0};       // about X, then Y, then Z
    double scale = 1.0;
    std::string material = "lambert";
    std::map<std::string, std::vector<double>> parameters;
    std::vector<std::string> variant;   // material switches, e.g. "IBL_FRESNEL"
    std::string json_path;              // "objects[0]", for error messages
};

struct ArScene {
    std::string file;                   // the scene file
    PinholeCamera camera;               // OpenCV K and pose (world → camera)
    std::string frame;                  // AR camera frame (image path)
    std::string panorama;               // 360° radiance map (image path)
    double catcher_z = 0.0;             // the real floor: a plane z = catcher_z
    double catcher_size = 8.0;
    glm::dvec3 catcher_albedo{0.5};     // its reflectance, for differential rendering
    CompositeForm catcher_composite = CompositeForm::Ratio; // $.catcher.composite
    int catcher_shadow_lights = kDefaultShadowLights;       // $.catcher.shadow_lights
    std::vector<SceneObject> objects;
    std::string materials;              // material folder (default: the SDK's materials/)
    // Where the 360° camera stood (world, metres); unset: kDefaultPanoramaPosition. As
    // SceneSettings::panorama_position.
    std::optional<glm::dvec3> panorama_position;
    EstimateSettings estimate;          // detection settings and the user's light pins
};

struct ArSceneLoadOptions {
    // Asset paths (models, frame, panorama, materials folder) must lie inside the scene file's
    // folder: absolute paths and paths that climb out of it with ".." are refused, so a scene
    // from elsewhere reads nothing else on the machine. True accepts any path.
    bool allow_assets_outside_scene_folder = false;
};

// Reads and checks a scene file, through loadSceneDocument (document/document_file.hpp: one
// reader of the format, whose limits are the ones above). Throws lumis::Error naming the file and
// the JSON path for anything wrong: not a regular file, over the limits above, invalid JSON, a
// missing or mistyped value, an unknown key (with the nearest known one), an asset that is
// missing, not a regular file, or outside the scene's folder, a material, variant or parameter
// the library does not have; and, for a "lumis_scene" document, anything this flat list cannot
// hold (a hierarchy, a node without a model, uneven scale, a light, a script).
ArScene loadArScene(const std::string& path, const std::string& default_materials, const ArSceneLoadOptions& options = {});

} // namespace lumis
