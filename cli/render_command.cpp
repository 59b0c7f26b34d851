// `lumis render SCENE.json --out frame.png [--size WxH]`: renders an AR scene offscreen (no
// display) and writes the composite and, next to it, the light estimate it used (docs/rendering.md).
#include "command.hpp"
#include "json_output.hpp"
#include "light_json.hpp"
#include "outputs.hpp"
#include "sh_json.hpp"

#include <lumis/core/error.hpp>
#include <lumis/core/image/image_io.hpp>
#include <lumis/core/io/file_io.hpp>
#include <lumis/scene/document/document_file.hpp>
#include <lumis/scene/live/still_frame.hpp>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <array>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <utility>

namespace lumis::cli {
namespace {

struct RenderArguments {
    std::string scene_path, out;
    int width = 0, height = 0; // 0: the scene camera's
};

constexpr std::array<std::string_view, 4> kImageExtensions = {".png", ".exr", ".jpg", ".hdr"};
// Entries of the material folder compared against the outputs (a folder that large is not a
// material library; the check then covers its first entries).
constexpr std::size_t kMaxMaterialEntriesChecked = 10000;

// Every file the render reads: none may be replaced by what it writes.
void addSceneInputs(OutputPlan& plan, const SceneDocument& scene)
{
    const SceneSettings& settings = scene.settings();
    plan.addInput(scene.file(), "the input scene");
    for (const auto& [asset, what] : {std::pair{&settings.frame, "the scene's camera frame"},
                                      std::pair{&settings.panorama, "the scene's panorama"},
                                      std::pair{&settings.real_mesh, "the scene's real geometry"}})
        if (!asset->empty())
            plan.addInput(scene.resolvePath(*asset), what);
    scene.forEachNode([&](const Node& node) {
        const std::string who = "node " + std::to_string(node.id) + (node.name.empty() ? "" : " ('" + node.name + "')");
        if (node.model)
            plan.addInput(scene.resolvePath(node.model->path), "the model of " + who);
        if (node.script)
            plan.addInput(scene.resolvePath(node.script->path), "the script of " + who);
    });
    // The material library (definitions and shaders).
    std::error_code ec;
    std::size_t seen = 0;
    for (auto it = std::filesystem::recursive_directory_iterator(scene.materialsFolder(), ec);
         !ec && it != std::filesystem::recursive_directory_iterator() && seen < kMaxMaterialEntriesChecked; it.increment(ec), ++seen)
        if (it->is_regular_file(ec))
            plan.addInput(it->path().string(), "the material file");
}

// "azimuth -98.13°, elevation 39.11°, pinned at 1.823 m, at (-1.100, 0.300, 1.300) m", or
// "…, directional" for a light without a position.
std::string placementText(const Light& l)
{
    char text[192];
    if (l.placement == LightPlacement::None)
        std::snprintf(text, sizeof text, "azimuth %.2f°, elevation %.2f°, directional", l.azimuth_deg, l.elevation_deg);
    else
        std::snprintf(text, sizeof text, "azimuth %.2f°, elevation %.2f°, %s at %.3f m, at (%.3f, %.3f, %.3f) m", l.azimuth_deg,
                      l.elevation_deg, toString(l.placement), l.distance_m, l.position.x, l.position.y, l.position.z);
    return text;
}

int runRender(const RenderArguments& a)
{
    const std::string& scene_path = a.scene_path;
    const std::string& out = a.out;
    // The outputs are checked before any work: a run that cannot write them stops here.
    const std::string estimate_file = std::filesystem::path(out).replace_extension(".json").string();
    checkOutputFile(out, kImageExtensions, "the AR frame");
    checkWritableOutput(estimate_file, {}, "the light estimate");
    (void)regularFileSize(scene_path, "scene file"); // a folder or a device gets a clear message, not a stream error
    {
        OutputPlan early; // the scene file itself, before it is even parsed
        early.addInput(scene_path, "the input scene");
        early.addOutput(out, "--out");
        early.addOutput(estimate_file, "the light estimate");
        early.checkCollisions();
    }

    const char* materials = std::getenv("LUMIS_MATERIALS");
    // Either format (a lumis_scene document or an AR scene file), as one document.
    const SceneDocument scene = loadSceneDocument(scene_path, materials ? materials : LUMIS_MATERIALS_DIR);
    OutputPlan plan;
    addSceneInputs(plan, scene);
    plan.addOutput(out, "--out");
    plan.addOutput(estimate_file, "the light estimate");
    plan.checkCollisions();

    const ArRenderResult result = renderArScene(scene, a.width, a.height);

    nlohmann::json lights = nlohmann::json::array();
    for (const Light& l : result.estimate.lights)
        lights.push_back(lightJson(l));
    const ArRenderTiming& t = result.timing;
    const nlohmann::json report = {
        {"scene", scene_path},
        {"image", {{"file", out}, {"width", result.composite.cols}, {"height", result.composite.rows}}},
        {"lights", lights},
        {"ambient_sh", shToJson(result.estimate.ambient_sh)},
        {"timing_ms", {{"estimate", t.estimate_ms}, {"environment", t.environment_ms}, {"upload", t.upload_ms},
                       {"draw", t.draw_ms}, {"readback", t.readback_ms}, {"composite", t.composite_ms}}},
    };
    // The frame and its estimate replace the old pair together (or not at all).
    AtomicFileSet files("render output");
    files.add(out, encodeLinearImage(out, result.composite));
    files.add(estimate_file, dumpFiniteJson(report, 2, "the light estimate of " + scene_path) + "\n");
    files.commit();
    std::printf("%s (%dx%d), %zu light(s); estimate %.1f ms, environment %.1f ms, draw %.1f ms, composite %.1f ms\n%s\n",
                out.c_str(), result.composite.cols, result.composite.rows, result.estimate.lights.size(), t.estimate_ms,
                t.environment_ms, t.draw_ms, t.composite_ms, estimate_file.c_str());
    for (std::size_t k = 0; k < result.estimate.lights.size(); ++k)
        std::printf("  light %zu: %s\n", k + 1, placementText(result.estimate.lights[k]).c_str());
    return 0;
}

} // namespace

RunCommand declareRender(CommandOptions& o)
{
    auto a = std::make_shared<RenderArguments>();
    o.positional("SCENE.json", a->scene_path, "the scene: a lumis_scene document or an AR scene file (docs/scene_document.md)");
    o.text("--out", a->out, "FILE", "the AR frame (.png sRGB, or .exr linear); FILE's name with .json gets the light estimate",
           Given::Required);
    o.value("--size", "WxH",
            "render at this size (default: the scene camera's); " + frameSizeLimit(),
            readFrameSize(a->width, a->height));
    o.notes("materials are read from $LUMIS_MATERIALS, or the SDK's materials/ folder\n"
            "both files replace their old versions together, and never an input (exit 2 if they would)");
    return [a] { return runRender(*a); };
}

} // namespace lumis::cli
