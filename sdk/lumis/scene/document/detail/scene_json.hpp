#pragma once
// Reading a scene file's JSON with errors that name the file, the JSON path and what was wrong
// (and, for a misspelt key, the nearest known one). Shared by the two formats' readers.
#include <lumis/scene/document/document_file.hpp>

#include <nlohmann/json.hpp>

#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace lumis::document_detail {

using nlohmann::json;

// What a reader hands the loader: checked settings and nodes (parents before children, each
// listing its children), with the file's JSON path of each node for errors.
struct LoadedScene {
    SceneSettings settings;
    std::vector<Node> nodes;
    std::vector<std::string> node_paths;
    NodeId next_id = 1;
    UnknownKeys unknown_keys; // of the top level
    MaterialLibrary library;
    std::string library_folder;
};

class SceneJson {
public:
    SceneJson(std::string file, std::string default_materials, const SceneDocumentLoadOptions& options);

    const std::string& file() const { return file_; }
    bool allowOutside() const { return options_.allow_assets_outside_scene_folder; }
    [[noreturn]] void fail(const std::string& path, const std::string& what) const;
    std::string where(const std::string& path) const { return file_ + ": " + path; }

    const json* optional(const json& j, const char* key) const;
    const json& field(const json& j, const std::string& path, const char* key) const; // missing: an error
    void requireObject(const json& j, const std::string& path) const;
    // Every key must be known; an unknown one is an error naming the nearest known key.
    void checkKeys(const json& j, const std::string& path, std::span<const std::string_view> known) const;
    // Unknown keys are returned as JSON text to keep, except those close to a known key (a
    // misspelling, which would otherwise be kept and the value it meant silently lost).
    UnknownKeys keepUnknownKeys(const json& j, const std::string& path, std::span<const std::string_view> known) const;

    double number(const std::string& path, const json& j) const;
    long long wholeNumber(const std::string& path, const json& j, long long minimum, long long maximum) const;
    bool boolean(const std::string& path, const json& j) const;
    std::string text(const std::string& path, const json& j) const;
    glm::dvec3 vec3(const std::string& path, const json& j) const;
    std::vector<double> numbers(const std::string& path, const json& j) const; // a parameter: number, bool or array

    // An asset as written (checked: inside the scene's folder unless allowed, a regular file or a
    // folder), and the same resolved against the scene's folder.
    std::string assetFile(const std::string& path, const json& j, const char* what) const;
    std::string assetFolder(const std::string& path, const json& j) const;
    // A camera's frames (checkSourceLocation): a V4L2 device, a file, a folder of images, or a
    // printf pattern (its frames are checked when the source opens).
    std::string sourceLocation(const std::string& path, const json& j, const char* what) const;
    std::string resolve(const std::string& asset) const;

    PinholeCamera camera(const std::string& path, const json& j) const;
    // {"z", "size", "albedo"}, each optional, into the settings.
    void catcher(const std::string& path, const json& j, SceneSettings& settings) const;
    // settings.estimate's keys (filter_lights, detection_width, …, light_pins) into `settings`;
    // the values are checked by checkSettings.
    void estimate(const std::string& path, const json& j, EstimateSettings& settings) const;
    // The material library of the scene (its "materials" folder, else the default), loaded once.
    void loadLibrary(LoadedScene& scene) const;

private:
    std::string file_, folder_, default_materials_;
    SceneDocumentLoadOptions options_;
};

json parseSceneFile(const std::string& path);

// The two formats; each checks what it reads, materials included.
LoadedScene readArSceneFile(const SceneJson& in, const json& j);
LoadedScene readSceneFormat1(const SceneJson& in, const json& j);

} // namespace lumis::document_detail
