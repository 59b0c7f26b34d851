#include "scene/ar/ar_scene.hpp"

#include "core/environment/cube_map_builder.hpp"
#include "core/environment/specular_prefilter.hpp"
#include "core/error.hpp"
#include "core/image/image_io.hpp"
#include "core/lights/detect_incident_lights.hpp"
#include "scene/live/live_ar_scene.hpp"

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>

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
    LiveArScene live(scene, width, height);
    live.setLights(result.estimate, result.estimate.ambient_sh);
    live.setEnvironment(cube, &chain);
    live.setCamera(scene.camera);
    cv::Mat camera = readLinearImage(scene.frame).rgb;
    // Objects lit by the image around them get their local sample from the frame (taken at the
    // camera's own resolution, which the intrinsics refer to).
    cv::Mat at_camera_size = camera;
    if (camera.cols != scene.camera.width || camera.rows != scene.camera.height)
        cv::resize(camera, at_camera_size, cv::Size(scene.camera.width, scene.camera.height), 0, 0, cv::INTER_AREA);
    for (const LocalSampleRequest& request : live.demand(false).local_samples) {
        const auto sample = sampleAroundObject(at_camera_size, scene.camera, request.bounds);
        live.setLocalSample(request.object_id, sample ? &*sample : nullptr);
    }
    result.timing.upload_ms = msSince(t);

    live.render(camera); // first frame: programs compile, the shadow map settles
    const ArFrame frame = live.render(camera);
    result.timing.draw_ms = frame.render_ms;
    result.timing.readback_ms = live.lastRenderTiming().readback_ms * 3.0; // three passes
    result.timing.composite_ms = frame.composite_ms;
    result.composite = frame.composite;
    result.with_virtual = frame.with_virtual;
    result.real_only = frame.real_only;
    result.mask = frame.mask;
    return result;
}

} // namespace lumis
