#include <lumis/scene/document/detail/document_checks.hpp>

#include <lumis/core/error.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

namespace lumis::document_detail {
namespace {

[[noreturn]] void fail(const std::string& where, const std::string& what) { throw Error(where + ": " + what); }

std::string number(double v)
{
    std::string s = std::to_string(v);
    s.erase(s.find_last_not_of('0') + 1);
    if (!s.empty() && s.back() == '.')
        s.pop_back();
    return s;
}

void checkVec3(const glm::dvec3& v, const std::string& where)
{
    for (int k = 0; k < 3; ++k)
        checkFinite(v[k], where + "[" + std::to_string(k) + "]");
}

// Well-formed UTF-8 (no overlong forms, surrogates or code points above U+10FFFF): what JSON
// text holds, so every name the document keeps can be saved.
bool isUtf8(const std::string& text)
{
    for (std::size_t i = 0; i < text.size();) {
        const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
        const unsigned c = byte(i);
        std::size_t length = 0;
        unsigned low = 0x80, high = 0xBF; // the allowed range of the second byte
        if (c < 0x80)
            length = 1;
        else if (c >= 0xC2 && c <= 0xDF)
            length = 2;
        else if (c >= 0xE0 && c <= 0xEF) {
            length = 3;
            low = c == 0xE0 ? 0xA0 : 0x80;
            high = c == 0xED ? 0x9F : 0xBF;
        } else if (c >= 0xF0 && c <= 0xF4) {
            length = 4;
            low = c == 0xF0 ? 0x90 : 0x80;
            high = c == 0xF4 ? 0x8F : 0xBF;
        } else
            return false;
        if (i + length > text.size())
            return false;
        for (std::size_t k = 1; k < length; ++k) {
            const unsigned b = byte(i + k);
            if (b < (k == 1 ? low : 0x80u) || b > (k == 1 ? high : 0xBFu))
                return false;
        }
        i += length;
    }
    return true;
}

} // namespace

std::string describe(const Node& node)
{
    std::string s = "node " + std::to_string(node.id);
    if (!node.name.empty())
        s += " ('" + node.name.substr(0, 80) + "')";
    return s;
}

void checkText(const std::string& text, const std::string& where)
{
    if (text.size() > kMaxSceneDocumentText)
        fail(where, std::to_string(text.size()) + " bytes, more than " + std::to_string(kMaxSceneDocumentText) +
                        " (kMaxSceneDocumentText)");
    if (text.find('\0') != std::string::npos)
        fail(where, "contains a NUL character");
    if (!isUtf8(text))
        fail(where, "is not valid UTF-8 text");
}

void checkFinite(double value, const std::string& where)
{
    if (!std::isfinite(value))
        fail(where, "expected a finite number");
}

void checkAssetPath(const std::string& path, bool allow_outside, const std::string& where)
{
    if (path.empty())
        fail(where, "expected a path relative to the scene file, not an empty one");
    checkText(path, where);
    if (allow_outside)
        return;
    const std::filesystem::path name = path;
    const std::filesystem::path relative = name.lexically_normal();
    if (name.is_absolute() || name.has_root_name() || (!relative.empty() && *relative.begin() == ".."))
        fail(where, "'" + path + "' is outside the scene's folder (assets must lie inside it unless "
                    "SceneDocumentLoadOptions::allow_assets_outside_scene_folder is set)");
}

bool isCameraDevice(const std::string& location)
{
    constexpr std::string_view prefix = "/dev/video";
    if (location.size() <= prefix.size() || location.size() > prefix.size() + 3 || location.compare(0, prefix.size(), prefix) != 0)
        return false;
    return std::all_of(location.begin() + static_cast<std::ptrdiff_t>(prefix.size()), location.end(),
                       [](char c) { return c >= '0' && c <= '9'; });
}

void checkSourceLocation(const std::string& location, bool allow_outside, const std::string& where)
{
    if (!isCameraDevice(location))
        checkAssetPath(location, allow_outside, where);
}

void checkTransform(const Transform& transform, const std::string& where)
{
    checkVec3(transform.position, where + ".position");
    checkVec3(transform.rotation_deg, where + ".rotation_deg");
    checkVec3(transform.scale, where + ".scale");
    for (int k = 0; k < 3; ++k)
        if (transform.scale[k] <= 0.0)
            fail(where + ".scale[" + std::to_string(k) + "]", "must be positive, not " + number(transform.scale[k]));
}

void checkColour(const Colour& colour, const std::string& where)
{
    checkVec3(colour.rgb, where);
    for (int k = 0; k < 3; ++k)
        if (colour.rgb[k] < 0.0)
            fail(where + "[" + std::to_string(k) + "]", "a colour is not negative, not " + number(colour.rgb[k]));
}

void checkMaterial(const MaterialComponent& material, const MaterialLibrary& library, const std::string& library_folder,
                   const std::string& where, const std::string& name_where)
{
    const auto found = library.find(material.name);
    if (found == library.end())
        fail(name_where.empty() ? where + ".name" : name_where, "no material '" + material.name.substr(0, 80) + "' in " +
                                  (library_folder.empty() ? std::string("the material library") : library_folder));
    const MaterialDefinition& m = found->second;
    std::set<std::string> switched;
    for (std::size_t i = 0; i < material.variant.size(); ++i) {
        const std::string& d = material.variant[i];
        const std::string at = where + ".variant[" + std::to_string(i) + "]";
        if (std::find(m.defines.begin(), m.defines.end(), d) == m.defines.end())
            fail(at, "material '" + m.name + "' (" + m.file + ") has no variant switch '" + d.substr(0, 80) + "'");
        if (!switched.insert(d).second)
            fail(at, "'" + d + "' is switched on twice");
    }
    for (const std::vector<std::string>& group : m.exclusive) {
        std::string chosen;
        for (const std::string& d : group)
            if (switched.count(d)) {
                if (!chosen.empty())
                    fail(where + ".variant", "material '" + m.name + "' takes at most one of its exclusive switches " +
                                                 chosen + " and " + d);
                chosen = d;
            }
    }
    resolveParameters(m, material.parameters, where + ".parameters");
    checkTextureSlots(m, material.textures, where + ".textures");
}

void checkPropertyName(const std::string& name, const std::string& where)
{
    const auto letter = [](char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_'; };
    const bool ok = !name.empty() && name.size() <= 64 && letter(name[0]) &&
                    std::all_of(name.begin(), name.end(), [&](char c) { return letter(c) || (c >= '0' && c <= '9'); });
    if (!ok) {
        std::string message = "'";
        message += name.substr(0, 80); // (one + chain here trips GCC 12's -Wrestrict)
        message += "' is not a property name (a Lua identifier: letters, digits and _, not starting with a digit, at "
                   "most 64 characters)";
        fail(where, message);
    }
}

void checkPropertyValue(const PropertyValue& value, const std::function<bool(NodeId)>& known_id, const std::string& where)
{
    if (const double* d = std::get_if<double>(&value))
        checkFinite(*d, where);
    else if (const Colour* c = std::get_if<Colour>(&value))
        checkColour(*c, where);
    else if (const NodeRef* r = std::get_if<NodeRef>(&value))
        if (r->id != kNoNode && !known_id(r->id))
            fail(where, "refers to node " + std::to_string(r->id) + ", an id the document never had");
}

void checkScript(const ScriptComponent& script, bool allow_outside, const std::function<bool(NodeId)>& known_id,
                 const std::string& where)
{
    checkAssetPath(script.path, allow_outside, where + ".path");
    if (script.properties.size() > static_cast<std::size_t>(kMaxSceneDocumentProperties))
        fail(where + ".properties", std::to_string(script.properties.size()) + " properties, more than " +
                                        std::to_string(kMaxSceneDocumentProperties) + " (kMaxSceneDocumentProperties)");
    for (const auto& [name, value] : script.properties) {
        checkPropertyName(name, where + ".properties");
        checkPropertyValue(value, known_id, where + ".properties." + name);
    }
}

void checkMaterialTextures(const MaterialComponent& material, bool allow_outside, const std::string& where)
{
    if (material.textures.size() > static_cast<std::size_t>(kMaxSceneDocumentTextures))
        fail(where + ".textures", std::to_string(material.textures.size()) + " texture slots, more than " +
                                      std::to_string(kMaxSceneDocumentTextures) + " (kMaxSceneDocumentTextures)");
    for (const auto& [slot, path] : material.textures) {
        checkPropertyName(slot, where + ".textures"); // slot names are identifiers too
        checkAssetPath(path, allow_outside, where + ".textures." + slot);
    }
}

void checkLight(const VirtualLightComponent& light, const std::string& where)
{
    checkColour(light.colour, where + ".colour");
    checkFinite(light.intensity, where + ".intensity");
    if (light.intensity < 0.0)
        fail(where + ".intensity", "must not be negative, not " + number(light.intensity));
    checkFinite(light.range, where + ".range");
    if (light.range <= 0.0)
        fail(where + ".range", "must be positive, not " + number(light.range));
    checkFinite(light.spot_angle_deg, where + ".spot_angle_deg");
    if (light.spot_angle_deg <= 0.0 || light.spot_angle_deg > 90.0)
        fail(where + ".spot_angle_deg", "expected a half-angle in (0, 90] degrees, not " + number(light.spot_angle_deg));
}

void checkSettings(const SceneSettings& s, bool allow_outside, const std::string& where)
{
    checkText(s.description, where + ".description");
    const PinholeCamera& c = s.camera;
    const bool unset = c.width == 0 && c.height == 0; // a new document: no camera yet
    for (const auto& [side, name] : {std::pair{c.width, "width"}, std::pair{c.height, "height"}})
        if (!unset && (side < 1 || side > kMaxSceneDocumentCameraSide))
            fail(where + ".camera." + name, "expected a whole number of pixels from 1 to " +
                                                std::to_string(kMaxSceneDocumentCameraSide) + " (kMaxSceneDocumentCameraSide), not " +
                                                std::to_string(side));
    if (static_cast<long long>(c.width) * c.height > kMaxSceneDocumentCameraPixels)
        fail(where + ".camera", std::to_string(c.width) + " × " + std::to_string(c.height) + " pixels is more than " +
                                    std::to_string(kMaxSceneDocumentCameraPixels) + " (kMaxSceneDocumentCameraPixels)");
    for (const auto& [v, name] : {std::pair{c.fx, "fx"}, std::pair{c.fy, "fy"}, std::pair{c.cx, "cx"}, std::pair{c.cy, "cy"}})
        checkFinite(v, where + ".camera." + name);
    if (!unset && (c.fx <= 0 || c.fy <= 0))
        fail(where + ".camera", "fx and fy must be positive");
    for (int row = 0; row < 3; ++row)
        checkVec3(glm::dvec3(c.rotation[0][row], c.rotation[1][row], c.rotation[2][row]), where + ".camera.R[" + std::to_string(row) + "]");
    checkVec3(c.translation, where + ".camera.t");
    for (const auto& [path, name] : {std::pair{&s.frame, "frame"}, std::pair{&s.panorama, "panorama"}})
        if (!path->empty())
            checkSourceLocation(*path, allow_outside, where + "." + name);
    for (const auto& [path, name] : {std::pair{&s.panorama_calibration, "panorama_calibration"},
                                     std::pair{&s.real_mesh, "real_mesh"}, std::pair{&s.materials, "materials"}})
        if (!path->empty())
            checkAssetPath(*path, allow_outside, where + "." + name);
    if (!s.panorama_calibration.empty() && s.panorama.empty())
        fail(where + ".panorama_calibration", "names a dual-fisheye calibration but the scene has no 360° source (settings.panorama)");
    checkFinite(s.catcher_z, where + ".catcher.z");
    if (s.catcher_shadow_lights < 0 || s.catcher_shadow_lights > kMaxShadowLights)
        fail(where + ".catcher.shadow_lights",
             "must be 0 to " + std::to_string(kMaxShadowLights) + " lights, not " + std::to_string(s.catcher_shadow_lights));
    checkFinite(s.catcher_size, where + ".catcher.size");
    if (s.catcher_size <= 0.0)
        fail(where + ".catcher.size", "must be positive, not " + number(s.catcher_size));
    checkColour(s.catcher_albedo, where + ".catcher.albedo");
    if (s.panorama_position)
        checkVec3(*s.panorama_position, where + ".panorama_position");
    if (s.estimate.detection_width != 0 && (s.estimate.detection_width < 16 || s.estimate.detection_width > 8192))
        fail(where + ".estimate.detection_width", "expected 0 (the default) or 16 to 8192 pixels, not " +
                                                      std::to_string(s.estimate.detection_width));
    if (s.estimate.cube_face_size != 0 && (s.estimate.cube_face_size < 8 || s.estimate.cube_face_size > 2048))
        fail(where + ".estimate.cube_face_size", "expected 0 (the default) or 8 to 2048 pixels, not " +
                                                     std::to_string(s.estimate.cube_face_size));
    if (const std::optional<double>& r = s.estimate.detection_ratio) {
        checkFinite(*r, where + ".estimate.detection_ratio");
        if (*r <= 1.0 || *r > 1000.0)
            fail(where + ".estimate.detection_ratio", "expected a ratio to the background in (1, 1000], not " + number(*r));
    }
    if (const std::optional<double>& f = s.estimate.min_power_fraction) {
        checkFinite(*f, where + ".estimate.min_power_fraction");
        if (*f < 0.0 || *f >= 1.0)
            fail(where + ".estimate.min_power_fraction", "expected a fraction of the map's irradiance in [0, 1), not " + number(*f));
    }
    if (s.estimate.light_pins.size() > static_cast<std::size_t>(kMaxSceneDocumentLightPins))
        fail(where + ".estimate.light_pins", std::to_string(s.estimate.light_pins.size()) + " pins, more than " +
                                                 std::to_string(kMaxSceneDocumentLightPins) + " (kMaxSceneDocumentLightPins)");
    for (std::size_t i = 0; i < s.estimate.light_pins.size(); ++i)
        validate(s.estimate.light_pins[i], where + ".estimate.light_pins[" + std::to_string(i) + "]");
}

} // namespace lumis::document_detail
