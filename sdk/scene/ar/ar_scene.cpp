#include "scene/ar/ar_scene.hpp"

#include "core/environment/cube_map_builder.hpp"
#include "core/environment/specular_prefilter.hpp"
#include "core/error.hpp"
#include "core/image/image_io.hpp"
#include "core/lights/detect_incident_lights.hpp"
#include "scene/composite/ar_compositor.hpp"
#include "scene/gltf/gltf_loader.hpp"
#include "scene/materials/material_program.hpp"
#include "scene/nodes/environment_probe.hpp"
#include "scene/nodes/horizontal_plane.hpp"
#include "scene/nodes/light_rig.hpp"
#include "scene/nodes/shadowed_scene.hpp"

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <osg/Geode>
#include <osg/Geometry>
#include <osg/MatrixTransform>
#include <osgShadow/ShadowedScene>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>

namespace lumis {
namespace {

using nlohmann::json;

[[noreturn]] void fail(const std::string& file, const std::string& path, const std::string& what)
{
    throw Error(file + ": " + path + ": " + what);
}

double number(const std::string& file, const std::string& path, const json& j)
{
    if (!j.is_number() || !std::isfinite(j.get<double>()))
        fail(file, path, "expected a number");
    return j.get<double>();
}

glm::dvec3 vec3(const std::string& file, const std::string& path, const json& j)
{
    if (!j.is_array() || j.size() != 3)
        fail(file, path, "expected [x, y, z]");
    return {number(file, path + "[0]", j[0]), number(file, path + "[1]", j[1]), number(file, path + "[2]", j[2])};
}

std::string resolve(const std::string& file, const std::string& path, const json& j, bool must_exist = true)
{
    if (!j.is_string())
        fail(file, path, "expected a file name");
    const std::filesystem::path p = std::filesystem::path(file).parent_path() / j.get<std::string>();
    if (must_exist && !std::filesystem::is_regular_file(p))
        fail(file, path, "file '" + p.string() + "' does not exist");
    return p.string();
}

const json& field(const std::string& file, const json& j, const std::string& path, const char* key)
{
    if (!j.is_object() || !j.contains(key))
        fail(file, path + "." + key, "missing");
    return j[key];
}

double msSince(std::chrono::steady_clock::time_point t)
{
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

// OpenCV pose and intrinsics → OSG view and projection (row-vector matrices). OpenCV's camera
// looks along +Z with +Y down; OSG's eye space looks along −Z with +Y up.
void cameraMatrices(const PinholeCamera& c, int width, int height, osg::Matrixd& view, osg::Matrixd& projection)
{
    const double flip[3] = {1.0, -1.0, -1.0};
    view.makeIdentity();
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j)
            view(j, i) = flip[i] * c.rotation[j][i]; // glm is column-major: rotation[col][row]
        view(3, i) = flip[i] * c.translation[i];
    }
    const double sx = static_cast<double>(width) / c.width, sy = static_cast<double>(height) / c.height;
    const double fx = c.fx * sx, fy = c.fy * sy, cx = (c.cx + 0.5) * sx, cy = (c.cy + 0.5) * sy;
    const double n = 0.02, f = 100.0;
    const double p[4][4] = {{2 * fx / width, 0, 1 - 2 * cx / width, 0},
                            {0, 2 * fy / height, 2 * cy / height - 1, 0},
                            {0, 0, -(f + n) / (f - n), -2 * f * n / (f - n)},
                            {0, 0, -1, 0}};
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
            projection(j, i) = p[i][j];
}

} // namespace

ArScene loadArScene(const std::string& path, const std::string& default_materials)
{
    std::ifstream in(path);
    if (!in)
        throw Error("cannot read scene file '" + path + "'");
    json j;
    try {
        in >> j;
    } catch (const json::parse_error& e) {
        throw Error(path + ": not valid JSON: " + e.what());
    }
    ArScene s;
    s.file = path;
    s.materials = j.contains("materials") ? resolve(path, "$.materials", j["materials"], false) : default_materials;
    const json& cam = field(path, j, "$", "camera");
    s.camera.width = static_cast<int>(number(path, "$.camera.width", field(path, cam, "$.camera", "width")));
    s.camera.height = static_cast<int>(number(path, "$.camera.height", field(path, cam, "$.camera", "height")));
    s.camera.fx = number(path, "$.camera.fx", field(path, cam, "$.camera", "fx"));
    s.camera.fy = number(path, "$.camera.fy", field(path, cam, "$.camera", "fy"));
    s.camera.cx = number(path, "$.camera.cx", field(path, cam, "$.camera", "cx"));
    s.camera.cy = number(path, "$.camera.cy", field(path, cam, "$.camera", "cy"));
    if (s.camera.width < 1 || s.camera.height < 1 || s.camera.fx <= 0 || s.camera.fy <= 0)
        fail(path, "$.camera", "width, height, fx and fy must be positive");
    const json& r = field(path, cam, "$.camera", "R");
    if (!r.is_array() || r.size() != 3)
        fail(path, "$.camera.R", "expected a 3×3 rotation (rows), world → camera (OpenCV)");
    for (int row = 0; row < 3; ++row) {
        const glm::dvec3 v = vec3(path, "$.camera.R[" + std::to_string(row) + "]", r[static_cast<std::size_t>(row)]);
        for (int col = 0; col < 3; ++col)
            s.camera.rotation[col][row] = v[col];
    }
    s.camera.translation = vec3(path, "$.camera.t", field(path, cam, "$.camera", "t"));
    s.frame = resolve(path, "$.frame", field(path, j, "$", "frame"));
    s.panorama = resolve(path, "$.panorama", field(path, j, "$", "panorama"));
    if (j.contains("catcher")) {
        const json& c = j["catcher"];
        if (c.contains("z"))
            s.catcher_z = number(path, "$.catcher.z", c["z"]);
        if (c.contains("size"))
            s.catcher_size = number(path, "$.catcher.size", c["size"]);
        if (c.contains("albedo"))
            s.catcher_albedo = vec3(path, "$.catcher.albedo", c["albedo"]);
    }
    const json& objects = field(path, j, "$", "objects");
    if (!objects.is_array())
        fail(path, "$.objects", "expected an array");
    for (std::size_t k = 0; k < objects.size(); ++k) {
        const std::string p = "$.objects[" + std::to_string(k) + "]";
        const json& o = objects[k];
        SceneObject obj;
        obj.json_path = p;
        obj.model = resolve(path, p + ".model", field(path, o, p, "model"));
        if (o.contains("position"))
            obj.position = vec3(path, p + ".position", o["position"]);
        if (o.contains("rotation_deg"))
            obj.rotation_deg = vec3(path, p + ".rotation_deg", o["rotation_deg"]);
        if (o.contains("scale"))
            obj.scale = number(path, p + ".scale", o["scale"]);
        if (o.contains("material")) {
            if (!o["material"].is_string())
                fail(path, p + ".material", "expected a material name");
            obj.material = o["material"].get<std::string>();
        }
        if (o.contains("parameters")) {
            if (!o["parameters"].is_object())
                fail(path, p + ".parameters", "expected an object of name: value");
            for (const auto& [name, value] : o["parameters"].items()) {
                std::vector<double> v;
                if (value.is_array())
                    for (std::size_t i = 0; i < value.size(); ++i)
                        v.push_back(number(path, p + ".parameters." + name + "[" + std::to_string(i) + "]", value[i]));
                else if (value.is_boolean())
                    v.push_back(value.get<bool>() ? 1.0 : 0.0);
                else
                    v.push_back(number(path, p + ".parameters." + name, value));
                obj.parameters[name] = v;
            }
        }
        if (o.contains("variant")) {
            if (!o["variant"].is_array())
                fail(path, p + ".variant", "expected an array of switch names");
            for (const json& d : o["variant"])
                obj.variant.push_back(d.is_string() ? d.get<std::string>() : "");
        }
        s.objects.push_back(obj);
    }
    return s;
}

ArRenderResult renderArScene(const ArScene& scene, int width, int height)
{
    ArRenderResult result;
    const int w = width > 0 ? width : scene.camera.width;
    const int h = height > 0 ? height : scene.camera.height;
    const auto library = loadMaterialLibrary(scene.materials);
    const auto material = [&](const std::string& name, const std::string& where) -> const MaterialDefinition& {
        const auto it = library.find(name);
        if (it == library.end())
            throw Error(scene.file + ": " + where + ".material: no material '" + name + "' in " + scene.materials);
        return it->second;
    };

    auto t = std::chrono::steady_clock::now();
    const Panorama pano = loadPanorama(scene.panorama);
    result.estimate = detectIncidentLights(pano);
    result.timing.estimate_ms = msSince(t);

    t = std::chrono::steady_clock::now();
    CubeMapBuilder builder;
    CubeMap cube;
    builder.build(pano, 128, CubeMapFormat::Float, cube);
    SpecularPrefilter prefilter;
    PrefilteredCubeMap chain;
    prefilter.build(cube, SpecularPrefilterOptions{5, 16}, chain);
    result.timing.environment_ms = msSince(t);

    t = std::chrono::steady_clock::now();
    osg::ref_ptr<LightRig> rig = new LightRig;
    rig->setEstimate(result.estimate);
    EnvironmentProbe probe;
    probe.update(cube, &chain);
    osg::StateSet* root_state = rig->getOrCreateStateSet();
    probe.apply(*root_state);
    const glm::dvec3 centre = -glm::transpose(scene.camera.rotation) * scene.camera.translation;
    root_state->addUniform(new osg::Uniform("u_camera_position", osg::Vec3(static_cast<float>(centre.x), static_cast<float>(centre.y),
                                                                          static_cast<float>(centre.z))));
    root_state->addUniform(new osg::Uniform("u_linear_output", true));

    // The real floor, modelled for differential rendering: receives the objects' shadows.
    const MaterialDefinition& lambert = material("lambert", "$.catcher");
    osg::ref_ptr<osg::Geode> floor = makeHorizontalPlane(scene.catcher_z, scene.catcher_size);
    floor->getOrCreateStateSet()->setAttributeAndModes(buildProgram(lambert, {"SHADOWS"}));
    applyParameters(*floor->getOrCreateStateSet(), lambert,
                    resolveParameters(lambert, {{"albedo", {scene.catcher_albedo.x, scene.catcher_albedo.y, scene.catcher_albedo.z}}},
                                      scene.file + ": $.catcher"));
    floor->setNodeMask(kReceivesShadowMask);
    rig->addChild(floor);

    osg::ref_ptr<osg::Group> virtual_root = new osg::Group;
    virtual_root->setNodeMask(kCastsShadowMask | kReceivesShadowMask);
    for (const SceneObject& o : scene.objects) {
        const MaterialDefinition& m = material(o.material, o.json_path);
        std::set<std::string> variant(o.variant.begin(), o.variant.end());
        if (std::find(m.defines.begin(), m.defines.end(), "SHADOWS") != m.defines.end())
            variant.insert("SHADOWS");
        osg::ref_ptr<osg::MatrixTransform> placed = new osg::MatrixTransform;
        const glm::dvec3 r = o.rotation_deg * (osg::PI / 180.0);
        placed->setMatrix(osg::Matrixd::scale(o.scale, o.scale, o.scale) *
                          osg::Matrixd::rotate(r.x, osg::X_AXIS, r.y, osg::Y_AXIS, r.z, osg::Z_AXIS) *
                          osg::Matrixd::translate(o.position.x, o.position.y, o.position.z));
        osg::ref_ptr<osg::Node> model = loadGltf(o.model);
        placed->addChild(model);
        osg::StateSet* state = placed->getOrCreateStateSet();
        state->setAttributeAndModes(buildProgram(m, variant));
        applyParameters(*state, m, resolveParameters(m, o.parameters, scene.file + ": " + o.json_path + ".parameters"));
        virtual_root->addChild(placed);
    }
    rig->addChild(virtual_root);
    osg::ref_ptr<osgShadow::ShadowedScene> shadowed = makeShadowedScene(rig.get());

    OffscreenRenderer renderer(w, h);
    renderer.setScene(shadowed.get());
    osg::Matrixd view, projection;
    cameraMatrices(scene.camera, w, h, view, projection);
    renderer.setCamera(view, projection);
    cv::Mat camera = readLinearImage(scene.frame).rgb;
    if (camera.cols != w || camera.rows != h)
        cv::resize(camera, camera, cv::Size(w, h), 0, 0, cv::INTER_AREA);
    result.timing.upload_ms = msSince(t);

    ArCompositor compositor(renderer, floor.get(), virtual_root.get());
    compositor.render(camera); // first frame: programs compile, the shadow map settles
    const ArFrame frame = compositor.render(camera);
    result.timing.draw_ms = frame.render_ms;
    result.timing.readback_ms = renderer.lastTiming().readback_ms * 3.0; // three passes
    result.timing.composite_ms = frame.composite_ms;
    result.composite = frame.composite;
    result.with_virtual = frame.with_virtual;
    result.real_only = frame.real_only;
    result.mask = frame.mask;
    return result;
}

} // namespace lumis
