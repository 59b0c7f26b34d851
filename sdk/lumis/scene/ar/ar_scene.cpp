#include <lumis/scene/ar/ar_scene.hpp>

#include <lumis/core/error.hpp>
#include <lumis/core/image/image_io.hpp>
#include <lumis/core/io/file_io.hpp>
#include <lumis/scene/ar/detail/json_checks.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <span>
#include <string_view>

namespace lumis {
namespace {

using nlohmann::json;

[[noreturn]] void fail(const std::string& file, const std::string& path, const std::string& what)
{
    throw Error(file + ": " + path + ": " + what);
}

// The keys each object of a scene file may hold; anything else is a mistake (a misspelt
// "positon" would otherwise be ignored and the object left at the origin).
constexpr std::string_view kSceneKeys[] = {"description", "camera", "frame", "panorama", "catcher", "objects", "materials"};
constexpr std::string_view kCameraKeys[] = {"width", "height", "fx", "fy", "cx", "cy", "R", "t"};
constexpr std::string_view kCatcherKeys[] = {"z", "size", "albedo"};
constexpr std::string_view kObjectKeys[] = {"description", "model", "position", "rotation_deg", "scale",
                                            "material", "parameters", "variant"};

void checkKeys(const std::string& file, const std::string& path, const json& j, std::span<const std::string_view> known)
{
    if (!j.is_object())
        fail(file, path, "expected an object");
    for (const auto& item : j.items()) {
        const std::string& key = item.key();
        if (std::find(known.begin(), known.end(), key) != known.end())
            continue;
        const std::string nearest = nearestKnownKey(key, known);
        std::string list;
        for (const std::string_view k : known) {
            if (!list.empty())
                list += ", ";
            list += k;
        }
        fail(file, path + "." + key,
             "unknown key '" + key + "'" + (nearest.empty() ? "" : " (did you mean '" + nearest + "'?)") + "; known keys: " + list);
    }
}

const json* optional(const json& j, const char* key)
{
    const auto it = j.find(key);
    return it == j.end() ? nullptr : &*it;
}

double number(const std::string& file, const std::string& path, const json& j)
{
    if (!j.is_number())
        fail(file, path, std::string("expected a number, not ") + j.type_name());
    const double v = j.get<double>();
    if (!std::isfinite(v))
        fail(file, path, "expected a finite number");
    return v;
}

int sizeInPixels(const std::string& file, const std::string& path, const json& j)
{
    const double v = number(file, path, j);
    if (v != std::floor(v) || v < 1.0 || v > kMaxArCameraSide)
        fail(file, path, "expected a whole number of pixels from 1 to " + std::to_string(kMaxArCameraSide) + " (kMaxArCameraSide), not " +
                             j.dump());
    return static_cast<int>(v);
}

glm::dvec3 vec3(const std::string& file, const std::string& path, const json& j)
{
    if (!j.is_array() || j.size() != 3)
        fail(file, path, "expected [x, y, z]");
    return {number(file, path + "[0]", j[0]), number(file, path + "[1]", j[1]), number(file, path + "[2]", j[2])};
}

// Where a scene's assets may be: inside its folder, unless the options allow more.
class AssetResolver {
public:
    AssetResolver(const std::string& file, const ArSceneLoadOptions& options)
        : file_(file), folder_(std::filesystem::path(file).parent_path()), options_(options)
    {
    }

    std::filesystem::path resolve(const std::string& path, const json& j, const char* expected) const
    {
        if (!j.is_string() || j.get<std::string>().empty())
            fail(file_, path, std::string("expected ") + expected + " (a path relative to the scene file)");
        const std::filesystem::path name = j.get<std::string>();
        if (!options_.allow_assets_outside_scene_folder) {
            const std::filesystem::path relative = name.lexically_normal();
            if (name.is_absolute() || name.has_root_name() || (!relative.empty() && *relative.begin() == "..")) {
                std::string message = "'";
                message += name.string();
                message += "' is outside the scene's folder '";
                message += folder_.empty() ? std::string(".") : folder_.string();
                message += "' (assets must lie inside it unless ArSceneLoadOptions::allow_assets_outside_scene_folder is set)";
                fail(file_, path, message);
            }
        }
        return name.is_absolute() ? name : folder_ / name;
    }

    // A file: must be a regular file (not a folder, device or FIFO).
    std::string file(const std::string& path, const json& j, const char* what) const
    {
        const std::filesystem::path p = resolve(path, j, "a file name");
        try {
            regularFileSize(p.string(), what);
        } catch (const Error& e) {
            fail(file_, path, e.what());
        }
        return p.string();
    }

    std::string folder(const std::string& path, const json& j) const
    {
        const std::filesystem::path p = resolve(path, j, "a folder name");
        std::error_code ec;
        if (!std::filesystem::is_directory(p, ec))
            fail(file_, path, "'" + p.string() + "' is not a folder");
        return p.string();
    }

private:
    std::string file_;
    std::filesystem::path folder_;
    ArSceneLoadOptions options_;
};

const json& field(const std::string& file, const json& j, const std::string& path, const char* key)
{
    if (!j.is_object())
        fail(file, path, "expected an object");
    const json* value = optional(j, key);
    if (!value)
        fail(file, path + "." + key, "missing");
    return *value;
}

json parseScene(const std::string& path)
{
    const std::string text = readFileBytes(path, kMaxArSceneFileBytes, "scene file");
    if (jsonNestingDepth(text, kMaxArSceneJsonDepth) > kMaxArSceneJsonDepth)
        throw Error(path + ": nested deeper than " + std::to_string(kMaxArSceneJsonDepth) +
                    " levels of arrays and objects (kMaxArSceneJsonDepth): not a scene file");
    try {
        return json::parse(text);
    } catch (const json::exception& e) { // syntax errors, and numbers too large for a double
        throw Error(path + ": not valid JSON: " + e.what());
    }
}

SceneObject readObject(const std::string& file, const std::string& p, const json& o, const AssetResolver& assets)
{
    checkKeys(file, p, o, kObjectKeys);
    SceneObject obj;
    obj.json_path = p;
    obj.model = assets.file(p + ".model", field(file, o, p, "model"), "model");
    if (const json* v = optional(o, "position"))
        obj.position = vec3(file, p + ".position", *v);
    if (const json* v = optional(o, "rotation_deg"))
        obj.rotation_deg = vec3(file, p + ".rotation_deg", *v);
    if (const json* v = optional(o, "scale")) {
        obj.scale = number(file, p + ".scale", *v);
        if (obj.scale <= 0.0)
            fail(file, p + ".scale", "must be positive");
    }
    if (const json* v = optional(o, "material")) {
        if (!v->is_string())
            fail(file, p + ".material", "expected a material name");
        obj.material = v->get<std::string>();
    }
    if (const json* parameters = optional(o, "parameters")) {
        if (!parameters->is_object())
            fail(file, p + ".parameters", "expected an object of name: value");
        for (const auto& [name, value] : parameters->items()) {
            const std::string where = p + ".parameters." + name;
            std::vector<double> v;
            if (value.is_array())
                for (std::size_t i = 0; i < value.size(); ++i)
                    v.push_back(number(file, where + "[" + std::to_string(i) + "]", value[i]));
            else if (value.is_boolean())
                v.push_back(value.get<bool>() ? 1.0 : 0.0);
            else
                v.push_back(number(file, where, value));
            obj.parameters[name] = v;
        }
    }
    if (const json* variant = optional(o, "variant")) {
        if (!variant->is_array())
            fail(file, p + ".variant", "expected an array of switch names");
        for (std::size_t i = 0; i < variant->size(); ++i) {
            if (!(*variant)[i].is_string())
                fail(file, p + ".variant[" + std::to_string(i) + "]", "expected a switch name");
            obj.variant.push_back((*variant)[i].get<std::string>());
        }
    }
    return obj;
}

ArScene readScene(const std::string& path, const json& j, const std::string& default_materials, const ArSceneLoadOptions& options)
{
    checkKeys(path, "$", j, kSceneKeys);
    const AssetResolver assets(path, options);
    ArScene s;
    s.file = path;
    const json* materials = optional(j, "materials");
    s.materials = materials ? assets.folder("$.materials", *materials) : default_materials;

    const json& cam = field(path, j, "$", "camera");
    checkKeys(path, "$.camera", cam, kCameraKeys);
    s.camera.width = sizeInPixels(path, "$.camera.width", field(path, cam, "$.camera", "width"));
    s.camera.height = sizeInPixels(path, "$.camera.height", field(path, cam, "$.camera", "height"));
    if (static_cast<long long>(s.camera.width) * s.camera.height > kMaxArCameraPixels)
        fail(path, "$.camera", std::to_string(s.camera.width) + " × " + std::to_string(s.camera.height) + " pixels is more than " +
                                   std::to_string(kMaxArCameraPixels) + " (kMaxArCameraPixels)");
    s.camera.fx = number(path, "$.camera.fx", field(path, cam, "$.camera", "fx"));
    s.camera.fy = number(path, "$.camera.fy", field(path, cam, "$.camera", "fy"));
    s.camera.cx = number(path, "$.camera.cx", field(path, cam, "$.camera", "cx"));
    s.camera.cy = number(path, "$.camera.cy", field(path, cam, "$.camera", "cy"));
    if (s.camera.fx <= 0 || s.camera.fy <= 0)
        fail(path, "$.camera", "fx and fy must be positive");
    const json& r = field(path, cam, "$.camera", "R");
    if (!r.is_array() || r.size() != 3)
        fail(path, "$.camera.R", "expected a 3×3 rotation (rows), world → camera (OpenCV)");
    for (int row = 0; row < 3; ++row) {
        const glm::dvec3 v = vec3(path, "$.camera.R[" + std::to_string(row) + "]", r[static_cast<std::size_t>(row)]);
        for (int col = 0; col < 3; ++col)
            s.camera.rotation[col][row] = v[col];
    }
    s.camera.translation = vec3(path, "$.camera.t", field(path, cam, "$.camera", "t"));

    s.frame = assets.file("$.frame", field(path, j, "$", "frame"), "AR camera frame");
    s.panorama = assets.file("$.panorama", field(path, j, "$", "panorama"), "panorama");
    if (const json* c = optional(j, "catcher")) {
        checkKeys(path, "$.catcher", *c, kCatcherKeys);
        if (const json* v = optional(*c, "z"))
            s.catcher_z = number(path, "$.catcher.z", *v);
        if (const json* v = optional(*c, "size"))
            s.catcher_size = number(path, "$.catcher.size", *v);
        if (const json* v = optional(*c, "albedo"))
            s.catcher_albedo = vec3(path, "$.catcher.albedo", *v);
    }
    const json& objects = field(path, j, "$", "objects");
    if (!objects.is_array())
        fail(path, "$.objects", "expected an array");
    if (objects.size() > static_cast<std::size_t>(kMaxArSceneObjects))
        fail(path, "$.objects", std::to_string(objects.size()) + " objects, more than " + std::to_string(kMaxArSceneObjects) +
                                    " (kMaxArSceneObjects)");
    for (std::size_t k = 0; k < objects.size(); ++k)
        s.objects.push_back(readObject(path, "$.objects[" + std::to_string(k) + "]", objects[k], assets));
    return s;
}

} // namespace

ArScene loadArScene(const std::string& path, const std::string& default_materials, const ArSceneLoadOptions& options)
{
    const json j = parseScene(path);
    try {
        return readScene(path, j, default_materials, options);
    } catch (const json::exception& e) { // a check above missed a type: still name the file
        throw Error(path + ": " + e.what());
    }
}

} // namespace lumis
