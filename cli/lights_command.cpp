// `lumis lights PANO`: prints the detected lights as a table or as JSON (docs/lights.md).
#include "cli_args.hpp"
#include "command.hpp"
#include "sh_json.hpp"

#include "core/error.hpp"
#include "core/image/image_io.hpp"
#include "core/lights/detect_incident_lights.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>

namespace lumis::cli {
namespace {

constexpr const char* kLightsUsage =
    "usage: lumis lights PANO [options]\n"
    "  --mode sphere|thesis   detection pipeline (default sphere)\n"
    "  --max-res W            working resolution: detect regions at most W pixels wide (default 1024, 0 = full)\n"
    "  --min-power F          drop lights below this fraction of the map's irradiance (default 0.005)\n"
    "  --merge-angle DEG      lights closer than this become one (default 1)\n"
    "  --max-lights N         keep at most N lights (default 16)\n"
    "  --json                 print JSON instead of a table\n";

int usage(const std::string& message) { return usageError("lights", message, kLightsUsage); }

nlohmann::json toJson(const Panorama& pano, const LightEstimate& est, double load_ms)
{
    nlohmann::json lights = nlohmann::json::array();
    for (const Light& l : est.lights) {
        lights.push_back({
            {"direction", {l.direction.x, l.direction.y, l.direction.z}},
            {"azimuth_deg", l.azimuth_deg},
            {"elevation_deg", l.elevation_deg},
            {"color", {l.color.r, l.color.g, l.color.b}},
            {"intensity", l.intensity},
            {"relative_intensity", l.relative_intensity},
            {"irradiance", l.irradiance},
            {"irradiance_rgb", {l.irradiance_rgb.r, l.irradiance_rgb.g, l.irradiance_rgb.b}},
            {"solid_angle_sr", l.solid_angle_sr},
            {"angular_radius_deg", l.angular_radius_deg},
            {"shadow_softness", l.shadow_softness},
            {"saturated", l.saturated},
        });
    }
    return {
        {"image", {{"width", pano.width()}, {"height", pano.height()}, {"hdr", !pano.isLowDynamicRange()}}},
        {"lights", lights},
        {"detection",
         {{"working_width", est.working_width},
          {"background_luminance", est.background_luminance},
          {"threshold", est.threshold},
          {"total_irradiance", est.total_irradiance},
          {"candidates", est.candidates},
          {"nonfinite_pixels", est.nonfinite_pixels}}},
        {"sh", shToJson(est.sh)},
        {"ambient_sh", shToJson(est.ambient_sh)},
        {"timing_ms", {{"total", est.time_ms}, {"load", load_ms}}},
    };
}

void printTable(const Panorama& pano, const LightEstimate& est, double load_ms)
{
    std::printf("%s: %dx%d %s, %zu light(s), detection %.2f ms (load %.0f ms)\n", pano.source.c_str(),
                pano.width(), pano.height(), pano.isLowDynamicRange() ? "LDR" : "HDR", est.lights.size(),
                est.time_ms, load_ms);
    if (est.nonfinite_pixels > 0)
        std::printf("  %lld NaN/Inf pixels ignored\n", est.nonfinite_pixels);
    if (est.lights.empty())
        return;
    std::printf("  #   azimuth  elevation  radius   intensity  irradiance  colour (r g b)      softness\n");
    int n = 0;
    for (const Light& l : est.lights) {
        std::printf("  %-2d %8.2f° %9.2f° %6.2f° %11.4g%s %11.4g  %.3f %.3f %.3f   %.2f\n", ++n, l.azimuth_deg,
                    l.elevation_deg, l.angular_radius_deg, l.intensity, l.saturated ? "*" : " ", l.irradiance,
                    l.color.r, l.color.g, l.color.b, l.shadow_softness);
    }
    if (std::any_of(est.lights.begin(), est.lights.end(), [](const Light& l) { return l.saturated; }))
        std::printf("  * saturated: the source clipped, intensity is a lower bound\n");
}

} // namespace

int lightsCommand(std::span<char* const> args)
{
    std::string path;
    bool json = false;
    LightDetectionOptions options;
    for (std::size_t k = 0; k < args.size(); ++k) {
        const std::string a = args[k];
        auto value = [&](double& out) {
            if (k + 1 >= args.size())
                return false;
            return parseNumber(args[++k], out);
        };
        double number = 0.0;
        if (a == "--help" || a == "-h") {
            std::fputs(kLightsUsage, stdout);
            return 0;
        } else if (a == "--json") {
            json = true;
        } else if (a == "--mode") {
            const std::string m = k + 1 < args.size() ? args[++k] : "";
            if (m == "sphere")
                options.mode = LightDetectionMode::Sphere;
            else if (m == "thesis")
                options.mode = LightDetectionMode::Thesis;
            else
                return usage("--mode must be 'sphere' or 'thesis', got '" + m + "'");
        } else if (a == "--max-res") {
            if (!value(number) || number < 0 || number != static_cast<int>(number))
                return usage("--max-res needs a whole number of pixels (0 = full resolution)");
            options.working_width = static_cast<int>(number);
        } else if (a == "--min-power") {
            if (!value(number))
                return usage("--min-power needs a number");
            options.min_power_fraction = number;
        } else if (a == "--merge-angle") {
            if (!value(number))
                return usage("--merge-angle needs a number of degrees");
            options.merge_angle_deg = number;
        } else if (a == "--max-lights") {
            if (!value(number) || number < 0 || number != static_cast<int>(number))
                return usage("--max-lights needs a whole number");
            options.max_lights = static_cast<int>(number);
        } else if (!a.empty() && a[0] == '-') {
            return usage("unknown option '" + a + "'");
        } else if (path.empty()) {
            path = a;
        } else {
            return usage("only one panorama, got '" + path + "' and '" + a + "'");
        }
    }
    if (path.empty())
        return usage("missing the panorama file");
    validate(options);

    const auto start = std::chrono::steady_clock::now();
    const Panorama pano = loadPanorama(path);
    const double load_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    const LightEstimate est = detectIncidentLights(pano, options);
    if (json)
        std::cout << toJson(pano, est, load_ms).dump(2) << '\n';
    else
        printTable(pano, est, load_ms);
    return 0;
}

} // namespace lumis::cli
