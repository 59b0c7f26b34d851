#include <lumis/scene/document/detail/scene_json.hpp>

#include <lumis/core/error.hpp>
#include <lumis/core/io/file_io.hpp>
#include <lumis/scene/ar/detail/json_checks.hpp>
#include <lumis/scene/document/detail/document_checks.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace lumis::document_detail {

SceneJson::SceneJson(std::string file, std::string default_materials, const SceneDocumentLoadOptions& options)
    : file_(std::move(file)), folder_(std::filesystem::path(file_).parent_path().string()),
      default_materials_(std::move(default_materials)), options_(options)
{
}

void SceneJson::fail(const std::string& path, const std::string& what) const { throw Error(file_ + ": " + path + ": " + what); }

const json* SceneJson::optional(const json& j, const char* key) const
{
    const auto it = j.find(key);
    return it == j.end() ? nullptr : &*it;
}

const json& SceneJson::field(const json& j, const std::string& path, const char* key) const
{
    requireObject(j, path);
    const json* value = optional(j, key);
    if (!value)
        fail(path + "." + key, "missing");
    return *value;
}

void SceneJson::requireObject(const json& j, const std::string& path) const
{
    if (!j.is_object())
        fail(path, "expected an object");
}

namespace {

std::string knownList(std::span<const std::string_view> known)
{
    std::string list;
    for (const std::string_view k : known) {
        if (!list.empty())
            list += ", ";
        list += k;
    }
    return list;
}

bool isKnown(const std::string& key, std::span<const std::string_view> known)
{
    return std::find(known.begin(), known.end(), key) != known.end();
}

} // namespace

void SceneJson::checkKeys(const json& j, const std::string& path, std::span<const std::string_view> known) const
{
    requireObject(j, path);
    for (const auto& item : j.items()) {
        if (isKnown(item.key(), known))
            continue;
        const std::string nearest = nearestKnownKey(item.key(), known);
        fail(path + "." + item.key(), "unknown key '" + item.key() + "'" + (nearest.empty() ? "" : " (did you mean '" + nearest + "'?)") +
                                          "; known keys: " + knownList(known));
    }
}

UnknownKeys SceneJson::keepUnknownKeys(const json& j, const std::string& path, std::span<const std::string_view> known) const
{
    requireObject(j, path);
    UnknownKeys kept;
    for (const auto& item : j.items()) {
        if (isKnown(item.key(), known))
            continue;
        const std::string nearest = nearestKnownKey(item.key(), known);
        if (!nearest.empty())
            fail(path + "." + item.key(), "unknown key '" + item.key() + "' (did you mean '" + nearest + "'?)");
        document_detail::checkText(item.key(), where(path + "." + item.key()));
        kept[item.key()] = item.value().dump();
    }
    return kept;
}

double SceneJson::number(const std::string& path, const json& j) const
{
    if (!j.is_number())
        fail(path, std::string("expected a number, not ") + j.type_name());
    const double v = j.get<double>();
    if (!std::isfinite(v))
        fail(path, "expected a finite number");
    return v;
}

long long SceneJson::wholeNumber(const std::string& path, const json& j, long long minimum, long long maximum) const
{
    const double v = number(path, j);
    if (v != std::floor(v) || v < static_cast<double>(minimum) || v > static_cast<double>(maximum))
        fail(path, "expected a whole number from " + std::to_string(minimum) + " to " + std::to_string(maximum) + ", not " + j.dump());
    return j.is_number_unsigned() ? static_cast<long long>(j.get<std::uint64_t>()) : static_cast<long long>(v);
}

bool SceneJson::boolean(const std::string& path, const json& j) const
{
    if (!j.is_boolean())
        fail(path, std::string("expected true or false, not ") + j.type_name());
    return j.get<bool>();
}

std::string SceneJson::text(const std::string& path, const json& j) const
{
    if (!j.is_string())
        fail(path, std::string("expected a string, not ") + j.type_name());
    std::string s = j.get<std::string>();
    checkText(s, where(path));
    return s;
}

glm::dvec3 SceneJson::vec3(const std::string& path, const json& j) const
{
    if (!j.is_array() || j.size() != 3)
        fail(path, "expected [x, y, z]");
    return {number(path + "[0]", j[0]), number(path + "[1]", j[1]), number(path + "[2]", j[2])};
}

std::vector<double> SceneJson::numbers(const std::string& path, const json& j) const
{
    std::vector<double> v;
    if (j.is_array()) {
        for (std::size_t i = 0; i < j.size(); ++i)
            v.push_back(number(path + "[" + std::to_string(i) + "]", j[i]));
    } else if (j.is_boolean()) {
        v.push_back(j.get<bool>() ? 1.0 : 0.0);
    } else {
        v.push_back(number(path, j));
    }
    return v;
}

std::string SceneJson::resolve(const std::string& asset) const
{
    const std::filesystem::path name = asset;
    return name.is_absolute() || folder_.empty() ? asset : (std::filesystem::path(folder_) / name).string();
}

std::string SceneJson::assetFile(const std::string& path, const json& j, const char* what) const
{
    if (!j.is_string() || j.get<std::string>().empty())
        fail(path, "expected a file name (a path relative to the scene file)");
    const std::string name = j.get<std::string>();
    checkAssetPath(name, allowOutside(), where(path));
    try {
        regularFileSize(resolve(name), what);
    } catch (const Error& e) {
        fail(path, e.what());
    }
    return name;
}

std::string SceneJson::sourceLocation(const std::string& path, const json& j, const char* what) const
{
    if (!j.is_string() || j.get<std::string>().empty())
        fail(path, "expected a file, a folder, a pattern such as frames/%04d.exr, or a camera /dev/videoN");
    const std::string name = j.get<std::string>();
    checkSourceLocation(name, allowOutside(), where(path));
    std::error_code ec;
    if (isCameraDevice(name) || name.find('%') != std::string::npos || std::filesystem::is_directory(resolve(name), ec))
        return name;
    return assetFile(path, j, what);
}

std::string SceneJson::assetFolder(const std::string& path, const json& j) const
{
    if (!j.is_string() || j.get<std::string>().empty())
        fail(path, "expected a folder name (a path relative to the scene file)");
    const std::string name = j.get<std::string>();
    checkAssetPath(name, allowOutside(), where(path));
    std::error_code ec;
    if (!std::filesystem::is_directory(resolve(name), ec))
        fail(path, "'" + resolve(name) + "' is not a folder");
    return name;
}

PinholeCamera SceneJson::camera(const std::string& path, const json& cam) const
{
    constexpr std::string_view kCameraKeys[] = {"width", "height", "fx", "fy", "cx", "cy", "R", "t"};
    checkKeys(cam, path, kCameraKeys);
    PinholeCamera c;
    const auto side = [&](const char* key) {
        const std::string at = path + "." + key;
        const json& v = field(cam, path, key);
        const double d = number(at, v);
        if (d != std::floor(d) || d < 1.0 || d > kMaxSceneDocumentCameraSide)
            fail(at, "expected a whole number of pixels from 1 to " + std::to_string(kMaxSceneDocumentCameraSide) +
                         " (kMaxSceneDocumentCameraSide), not " + v.dump());
        return static_cast<int>(d);
    };
    c.width = side("width");
    c.height = side("height");
    if (static_cast<long long>(c.width) * c.height > kMaxSceneDocumentCameraPixels)
        fail(path, std::to_string(c.width) + " × " + std::to_string(c.height) + " pixels is more than " +
                       std::to_string(kMaxSceneDocumentCameraPixels) + " (kMaxSceneDocumentCameraPixels)");
    c.fx = number(path + ".fx", field(cam, path, "fx"));
    c.fy = number(path + ".fy", field(cam, path, "fy"));
    c.cx = number(path + ".cx", field(cam, path, "cx"));
    c.cy = number(path + ".cy", field(cam, path, "cy"));
    if (c.fx <= 0 || c.fy <= 0)
        fail(path, "fx and fy must be positive");
    const json& r = field(cam, path, "R");
    if (!r.is_array() || r.size() != 3)
        fail(path + ".R", "expected a 3×3 rotation (rows), world → camera (OpenCV)");
    for (int row = 0; row < 3; ++row) {
        const glm::dvec3 v = vec3(path + ".R[" + std::to_string(row) + "]", r[static_cast<std::size_t>(row)]);
        for (int col = 0; col < 3; ++col)
            c.rotation[col][row] = v[col];
    }
    c.translation = vec3(path + ".t", field(cam, path, "t"));
    return c;
}

void SceneJson::catcher(const std::string& path, const json& j, SceneSettings& s) const
{
    constexpr std::string_view kCatcherKeys[] = {"z", "size", "albedo", "composite", "shadow_lights"};
    checkKeys(j, path, kCatcherKeys);
    if (const json* v = optional(j, "z"))
        s.catcher_z = number(path + ".z", *v);
    if (const json* v = optional(j, "size"))
        s.catcher_size = number(path + ".size", *v);
    if (const json* v = optional(j, "albedo"))
        s.catcher_albedo.rgb = vec3(path + ".albedo", *v);
    if (const json* v = optional(j, "composite")) {
        const std::string form = v->is_string() ? v->get<std::string>() : std::string();
        if (form == "ratio")
            s.catcher_composite = CompositeForm::Ratio;
        else if (form == "differential")
            s.catcher_composite = CompositeForm::Differential;
        else
            fail(path + ".composite", "expected \"ratio\" or \"differential\", not " + v->dump());
    }
    if (const json* v = optional(j, "shadow_lights")) {
        if (!v->is_number_integer() || v->get<long long>() < 0 || v->get<long long>() > kMaxShadowLights)
            fail(path + ".shadow_lights", "expected a whole number of lights 0 to " + std::to_string(kMaxShadowLights) +
                                              ", not " + v->dump());
        s.catcher_shadow_lights = v->get<int>();
    }
}

namespace {

// {"match": [azimuth, elevation], "suppress": false, "azimuth_deg", "elevation_deg", "colour",
// "irradiance", "angular_radius_deg", "distance_m"}: match is required, the values are checked by
// validate() (checkSettings, with the document's wording); an absent distance_m leaves the pin a
// direction only.
LightPin readLightPin(const SceneJson& in, const std::string& p, const json& j)
{
    constexpr std::string_view kLightPinKeys[] = {"match", "suppress", "azimuth_deg", "elevation_deg", "colour",
                                                  "irradiance", "angular_radius_deg", "distance_m"};
    in.checkKeys(j, p, kLightPinKeys);
    LightPin pin;
    const json& match = in.field(j, p, "match");
    if (!match.is_array() || match.size() != 2)
        in.fail(p + ".match", "expected [azimuth_deg, elevation_deg] of the detected light the pin stands for");
    pin.match_azimuth_deg = in.number(p + ".match[0]", match[0]);
    pin.match_elevation_deg = in.number(p + ".match[1]", match[1]);
    pin.azimuth_deg = pin.match_azimuth_deg;
    pin.elevation_deg = pin.match_elevation_deg;
    if (const json* v = in.optional(j, "suppress"))
        pin.suppress = in.boolean(p + ".suppress", *v);
    if (const json* v = in.optional(j, "azimuth_deg"))
        pin.azimuth_deg = in.number(p + ".azimuth_deg", *v);
    if (const json* v = in.optional(j, "elevation_deg"))
        pin.elevation_deg = in.number(p + ".elevation_deg", *v);
    if (const json* v = in.optional(j, "colour"))
        pin.colour = in.vec3(p + ".colour", *v);
    if (const json* v = in.optional(j, "irradiance"))
        pin.irradiance = in.number(p + ".irradiance", *v);
    if (const json* v = in.optional(j, "angular_radius_deg"))
        pin.angular_radius_deg = in.number(p + ".angular_radius_deg", *v);
    if (const json* v = in.optional(j, "distance_m"))
        pin.distance_m = in.number(p + ".distance_m", *v);
    return pin;
}

} // namespace

void SceneJson::estimate(const std::string& p, const json& e, EstimateSettings& settings) const
{
    constexpr std::string_view kEstimateKeys[] = {"filter_lights", "detection_width", "cube_face_size",
                                                  "detection_ratio", "min_power_fraction", "light_pins"};
    checkKeys(e, p, kEstimateKeys);
    if (const json* v = optional(e, "filter_lights"))
        settings.filter_lights = boolean(p + ".filter_lights", *v);
    if (const json* v = optional(e, "detection_width"))
        settings.detection_width = static_cast<int>(wholeNumber(p + ".detection_width", *v, 0, 8192));
    if (const json* v = optional(e, "cube_face_size"))
        settings.cube_face_size = static_cast<int>(wholeNumber(p + ".cube_face_size", *v, 0, 2048));
    if (const json* v = optional(e, "detection_ratio"))
        settings.detection_ratio = number(p + ".detection_ratio", *v);
    if (const json* v = optional(e, "min_power_fraction"))
        settings.min_power_fraction = number(p + ".min_power_fraction", *v);
    if (const json* pins = optional(e, "light_pins")) {
        const std::string at = p + ".light_pins";
        if (!pins->is_array())
            fail(at, "expected an array of pins");
        if (pins->size() > static_cast<std::size_t>(kMaxSceneDocumentLightPins))
            fail(at, std::to_string(pins->size()) + " pins, more than " + std::to_string(kMaxSceneDocumentLightPins) +
                         " (kMaxSceneDocumentLightPins)");
        for (std::size_t i = 0; i < pins->size(); ++i)
            settings.light_pins.push_back(readLightPin(*this, at + "[" + std::to_string(i) + "]", (*pins)[i]));
    }
}

void SceneJson::loadLibrary(LoadedScene& scene) const
{
    scene.library_folder = scene.settings.materials.empty() ? default_materials_ : resolve(scene.settings.materials);
    try {
        scene.library = loadMaterialLibrary(scene.library_folder);
    } catch (const Error& e) {
        throw Error(file_ + ": the material library: " + e.what());
    }
}

json parseSceneFile(const std::string& path)
{
    const std::string text = readFileBytes(path, kMaxSceneDocumentFileBytes, "scene file");
    if (jsonNestingDepth(text, kMaxSceneDocumentJsonDepth) > kMaxSceneDocumentJsonDepth)
        throw Error(path + ": nested deeper than " + std::to_string(kMaxSceneDocumentJsonDepth) +
                    " levels of arrays and objects (kMaxSceneDocumentJsonDepth): not a scene file");
    try {
        return json::parse(text);
    } catch (const json::exception& e) { // syntax errors, and numbers too large for a double
        throw Error(path + ": not valid JSON: " + e.what());
    }
}

} // namespace lumis::document_detail
