#pragma once
// AR scene files (JSON) and rendering one AR frame from them: the light estimate of the
// panorama, the environment probe, the virtual objects with their materials, the catcher floor,
// shadows, and the differential composite over the AR camera frame (docs/rendering.md).
#include <lumis/core/spatial/pinhole_camera.hpp>
#include <lumis/core/lights/light_estimate.hpp>

#include <glm/vec3.hpp>
#include <opencv2/core/mat.hpp>

#include <cstddef>
#include <cstdint>
#include <map>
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
    std::vector<SceneObject> objects;
    std::string materials;              // material folder (default: the SDK's materials/)
};

struct ArSceneLoadOptions {
    // Asset paths (models, frame, panorama, materials folder) must lie inside the scene file's
    // folder: absolute paths and paths that climb out of it with ".." are refused, so a scene
    // from elsewhere reads nothing else on the machine. True accepts any path.
    bool allow_assets_outside_scene_folder = false;
};

// Reads and checks a scene file. Throws lumis::Error naming the file and the JSON path for
// anything wrong: not a regular file, over the limits above, invalid JSON, a missing or
// mistyped value, an unknown key (with the nearest known one), an asset that is missing, not a
// regular file, or outside the scene's folder.
ArScene loadArScene(const std::string& path, const std::string& default_materials, const ArSceneLoadOptions& options = {});

struct ArRenderTiming {
    double estimate_ms = 0, environment_ms = 0, upload_ms = 0, draw_ms = 0, readback_ms = 0, composite_ms = 0;
};

struct ArRenderResult {
    LightEstimate estimate;
    cv::Mat composite;                  // CV_32FC3 linear, the AR frame
    cv::Mat with_virtual, real_only, mask;
    ArRenderTiming timing;
};

// Renders the scene at its camera's size (or `width` × `height`, scaling the intrinsics). The
// frame must have the camera's size, or its aspect ratio within kMaxFrameAspectMismatch (it is
// then scaled to the camera's size, which the intrinsics refer to); any other frame is refused
// with an Error naming both sizes rather than drawn squeezed.
inline constexpr double kMaxFrameAspectMismatch = 0.01; // relative
ArRenderResult renderArScene(const ArScene& scene, int width = 0, int height = 0);

} // namespace lumis
