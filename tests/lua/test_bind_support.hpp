#pragma once
// A scene document built in code for the binding and behaviour tests: a temporary folder that
// holds the scene's scripts (written by the test, or copied from the shipped scripts/), a
// material library of one definition, and helpers to add nodes and read what scripts printed.
#include <lumis/lua/behaviour_host.hpp>
#include <lumis/scene/document/commands.hpp>

#include <glm/geometric.hpp>

#include "support/temp_dir.hpp"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

namespace lumis::test {

// The repository (this file is tests/lua/test_bind_support.hpp) and its scripts/ folder.
inline std::filesystem::path repository()
{
    return std::filesystem::path(__FILE__).parent_path().parent_path().parent_path();
}
inline std::filesystem::path shippedScripts() { return repository() / "scripts"; }

// "paint": albedo (colour in [0, 1]), roughness (float in [0.05, 1]), glow (bool), offset (vec3 in [-10, 10]).
inline MaterialLibrary paintLibrary()
{
    MaterialDefinition paint;
    paint.name = "paint";
    paint.file = "paint.json";
    const auto parameter = [](const char* name, ParameterType type, glm::dvec4 value, double lo, double hi) {
        MaterialParameter p;
        p.name = name;
        p.type = type;
        p.default_value.value = value;
        p.minimum = lo;
        p.maximum = hi;
        return p;
    };
    paint.parameters = {parameter("albedo", ParameterType::Color, {0.5, 0.5, 0.5, 0}, 0.0, 1.0),
                        parameter("roughness", ParameterType::Float, {0.5, 0, 0, 0}, 0.05, 1.0),
                        parameter("glow", ParameterType::Bool, {0, 0, 0, 0}, 0.0, 1.0),
                        parameter("offset", ParameterType::Vec3, {0, 0, 0, 0}, -10.0, 10.0)};
    return {{"paint", paint}};
}

class ScriptScene {
public:
    ScriptScene() : doc(paintLibrary(), "materials") { doc.setFile(dir.file("scene.json")); }

    // Writes a script into the scene's folder; returns its path relative to it. A rewrite gets a
    // modification time one second later than the last, so the runtime's poll sees it whatever
    // the file system's time resolution.
    std::string write(const std::string& name, const std::string& text)
    {
        const std::filesystem::path path = dir.path() / name;
        const bool existed = std::filesystem::exists(path);
        const auto before = existed ? std::filesystem::last_write_time(path) : std::filesystem::file_time_type{};
        {
            std::ofstream out(path, std::ios::binary | std::ios::trunc);
            out << text;
        }
        if (existed)
            std::filesystem::last_write_time(path, before + std::chrono::seconds(1));
        return name;
    }

    // Copies a script of scripts/ into the scene's folder.
    std::string copyShipped(const std::string& name)
    {
        std::filesystem::copy_file(shippedScripts() / name, dir.path() / name,
                                   std::filesystem::copy_options::overwrite_existing);
        return name;
    }

    NodeId add(const std::string& name, const std::optional<std::string>& script = std::nullopt,
               std::map<std::string, PropertyValue> properties = {}, NodeId parent = kNoNode, Transform transform = {})
    {
        Node n;
        n.name = name;
        n.transform = transform;
        if (script)
            n.script = ScriptComponent{*script, std::move(properties)};
        AddNode command(std::move(n), parent);
        doc.apply(command);
        return command.id();
    }

    void setMaterial(NodeId node, MaterialComponent material = {"paint", {}, {}, {}})
    {
        SetMaterial command(node, std::move(material));
        doc.apply(command);
    }

    void setLight(NodeId node, VirtualLightComponent light)
    {
        SetLight command(node, light);
        doc.apply(command);
    }

    const Node& node(NodeId id) const { return *doc.node(id); }

    TempDir dir{"lumis_bind_"};
    SceneDocument doc;
};

// A rectangle of half-size hx × hy about `centre`, spanned by the unit axes ax, ay (normal ax × ay).
inline TrackedPlane rectangle(int id, glm::dvec3 centre, glm::dvec3 ax, glm::dvec3 ay, double hx, double hy,
                              PlaneRole role, PlaneType type)
{
    TrackedPlane t;
    t.id = id;
    Plane& p = t.plane;
    p.normal = glm::cross(ax, ay);
    p.offset = glm::dot(p.normal, centre);
    p.centre = centre;
    p.orientation = glm::dmat3(ax, ay, p.normal);
    p.extent = {2 * hx, 2 * hy};
    p.polygon = {{-hx, -hy}, {hx, -hy}, {hx, hy}, {-hx, hy}};
    for (const glm::dvec2& q : p.polygon)
        p.polygon_world.push_back(centre + q.x * ax + q.y * ay);
    p.role = role;
    p.type = type;
    return t;
}

// A 4 m floor at z = 0, a 0.8 m table top at z = 0.75 around (1.5, 1.5), a wall at x = −2.
inline std::vector<TrackedPlane> room()
{
    return {rectangle(1, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 2, 2, PlaneRole::Floor, PlaneType::HorizontalUp),
            rectangle(4, {1.5, 1.5, 0.75}, {1, 0, 0}, {0, 1, 0}, 0.4, 0.4, PlaneRole::Table, PlaneType::HorizontalUp),
            rectangle(6, {-2, 0, 1.25}, {0, 1, 0}, {0, 0, 1}, 2, 1.25, PlaneRole::Wall, PlaneType::Vertical)};
}

// 640 × 480, f = 500, 3 m above (0.5, −0.25) looking straight down (image +x = world +X, image +y = world −Y).
inline PinholeCamera downwardCamera()
{
    PinholeCamera c;
    c.fx = c.fy = 500;
    c.cx = 319.5;
    c.cy = 239.5;
    c.width = 640;
    c.height = 480;
    c.rotation = glm::dmat3(glm::dvec3(1, 0, 0), glm::dvec3(0, -1, 0), glm::dvec3(0, 0, -1));
    c.translation = {-0.5, -0.25, 3}; // −R·C for C = (0.5, −0.25, 3)
    return c;
}

// The text of every info entry (print, log.info) the host logged, in order.
inline std::vector<std::string> printed(const BehaviourHost& host)
{
    std::vector<std::string> lines;
    for (const BehaviourLogEntry& e : host.log())
        if (e.level == BehaviourLogLevel::Info)
            lines.push_back(e.text);
    return lines;
}

inline std::string errorsOf(const BehaviourHost& host)
{
    std::string text;
    for (const BehaviourLogEntry& e : host.errors())
        text += e.describe() + "\n";
    return text;
}

} // namespace lumis::test
