// `lumis render SCENE.json --out frame.png [--size WxH]`: renders an AR scene offscreen (no
// display) and writes the composite and, next to it, the light estimate it used (docs/rendering.md).
#include "cli_args.hpp"
#include "command.hpp"
#include "sh_json.hpp"

#include "core/error.hpp"
#include "core/image/image_io.hpp"
#include "scene/ar/ar_scene.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace lumis::cli {
namespace {

constexpr const char* kRenderUsage =
    "usage: lumis render SCENE.json --out FRAME.png [--size WxH]\n"
    "  --out FILE    the AR frame (.png sRGB, or .exr linear); FILE's name with .json gets the light estimate\n"
    "  --size WxH    render at this size (default: the scene camera's)\n"
    "  materials are read from $LUMIS_MATERIALS, or the SDK's materials/ folder\n";

} // namespace

int renderCommand(std::span<char* const> args)
{
    std::string scene_path, out;
    int width = 0, height = 0;
    for (std::size_t k = 0; k < args.size(); ++k) {
        const std::string a = args[k];
        if (a == "--help" || a == "-h") {
            std::fputs(kRenderUsage, stdout);
            return 0;
        } else if (a == "--out") {
            if (k + 1 >= args.size())
                return usageError("render", "--out needs a file", kRenderUsage);
            out = args[++k];
        } else if (a == "--size") {
            const std::string v = k + 1 < args.size() ? args[++k] : "";
            const auto x = v.find('x');
            if (x == std::string::npos || !parseWholeNumber(v.substr(0, x), width) ||
                !parseWholeNumber(v.substr(x + 1), height) || width < 16 || height < 16 || width > 8192 || height > 8192)
                return usageError("render", "--size needs WxH (16 to 8192), got '" + v + "'", kRenderUsage);
        } else if (!a.empty() && a[0] == '-') {
            return usageError("render", "unknown option '" + a + "'", kRenderUsage);
        } else if (scene_path.empty()) {
            scene_path = a;
        } else {
            return usageError("render", "only one scene file, got '" + scene_path + "' and '" + a + "'", kRenderUsage);
        }
    }
    if (scene_path.empty())
        return usageError("render", "missing the scene file", kRenderUsage);
    if (out.empty())
        return usageError("render", "missing --out", kRenderUsage);

    const char* materials = std::getenv("LUMIS_MATERIALS");
    const ArScene scene = loadArScene(scene_path, materials ? materials : LUMIS_MATERIALS_DIR);
    const ArRenderResult result = renderArScene(scene, width, height);
    writeLinearImage(out, result.composite);

    const std::string estimate_file = std::filesystem::path(out).replace_extension(".json").string();
    nlohmann::json lights = nlohmann::json::array();
    for (const Light& l : result.estimate.lights)
        lights.push_back({{"direction", {l.direction.x, l.direction.y, l.direction.z}},
                          {"color", {l.color.r, l.color.g, l.color.b}},
                          {"irradiance_rgb", {l.irradiance_rgb.r, l.irradiance_rgb.g, l.irradiance_rgb.b}},
                          {"angular_radius_deg", l.angular_radius_deg},
                          {"shadow_softness", l.shadow_softness}});
    const ArRenderTiming& t = result.timing;
    const nlohmann::json report = {
        {"scene", scene_path},
        {"image", {{"file", out}, {"width", result.composite.cols}, {"height", result.composite.rows}}},
        {"lights", lights},
        {"ambient_sh", shToJson(result.estimate.ambient_sh)},
        {"timing_ms", {{"estimate", t.estimate_ms}, {"environment", t.environment_ms}, {"upload", t.upload_ms},
                       {"draw", t.draw_ms}, {"readback", t.readback_ms}, {"composite", t.composite_ms}}},
    };
    std::ofstream(estimate_file) << report.dump(2) << '\n';
    std::printf("%s (%dx%d), %zu light(s); estimate %.1f ms, environment %.1f ms, draw %.1f ms, composite %.1f ms\n%s\n",
                out.c_str(), result.composite.cols, result.composite.rows, result.estimate.lights.size(), t.estimate_ms,
                t.environment_ms, t.draw_ms, t.composite_ms, estimate_file.c_str());
    return 0;
}

} // namespace lumis::cli
