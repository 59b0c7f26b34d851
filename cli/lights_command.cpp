// `lumis lights PANO`: prints the detected lights as a table or as JSON (docs/lights.md).
#include "cli_args.hpp"
#include "command.hpp"
#include "json_output.hpp"
#include "sh_json.hpp"

#include <lumis/core/error.hpp>
#include <lumis/core/image/image_io.hpp>
#include <lumis/core/lights/detect_incident_lights.hpp>
#include <lumis/core/polarization/false_light.hpp>
#include <lumis/core/polarization/mosaic.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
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
    "  --json                 print JSON instead of a table\n"
    "polarization (docs/polarization.md):\n"
    "  --pol A:FILE,B:FILE,…  captures through a polarizer at A, B, … degrees (3 or more; e.g.\n"
    "                         0:a.exr,45:b.exr,90:c.exr,135:d.exr): lights are found in their S0 and\n"
    "                         clear reflections are rejected; PANO is then not given\n"
    "  --mosaic FILE          a polarization-mosaic sensor image (2x2: 90 45 / 135 0), instead of --pol\n"
    "  --filter-chain A,B,…   PANO was shot through polarizing films at these angles (e.g. 0,45,90)\n"
    "  --min-dolp X           never call a region polarized below this DoLP (default 0.05)\n"
    "  --reject-uncertain     also reject lights whose polarization could not be judged (saturated)\n";

int usage(const std::string& message) { return usageError("lights", message, kLightsUsage); }

nlohmann::json lightJson(const Light& l)
{
    nlohmann::json j = {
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
    };
    if (l.polarization.measured)
        j["polarization"] = {{"dolp", l.polarization.dolp},
                             {"aolp_deg", l.polarization.aolp_deg},
                             {"dolp_threshold", l.polarization.dolp_threshold},
                             {"uncertain", l.polarization.uncertain}};
    return j;
}

nlohmann::json toJson(const Panorama& pano, const LightEstimate& est, double load_ms)
{
    nlohmann::json lights = nlohmann::json::array();
    for (const Light& l : est.lights)
        lights.push_back(lightJson(l));
    nlohmann::json rejected = nlohmann::json::array();
    for (const RejectedLight& r : est.rejected) {
        nlohmann::json j = lightJson(r.light);
        j["reason"] = toString(r.reason);
        j["detail"] = r.detail;
        rejected.push_back(j);
    }
    return {
        {"image", {{"width", pano.width()}, {"height", pano.height()}, {"hdr", !pano.isLowDynamicRange()}}},
        {"lights", lights},
        {"rejected", rejected},
        {"detection",
         {{"working_width", est.working_width},
          {"background_luminance", est.background_luminance},
          {"threshold", est.threshold},
          {"total_irradiance", est.total_irradiance},
          {"candidates", est.candidates},
          {"nonfinite_pixels", est.nonfinite_pixels},
          {"negative_pixels", est.negative_pixels},
          {"saturated_values", est.saturated_values}}},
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
    if (est.negative_pixels > 0)
        std::printf("  %lld pixels with a negative channel (clamped at 0)\n", est.negative_pixels);
    if (est.saturated_values > 0)
        std::printf("  %lld values beyond the float range stored as FLT_MAX\n", est.saturated_values);
    if (est.lights.empty())
        return;
    std::printf("  #   azimuth  elevation  radius   intensity  irradiance  colour (r g b)      softness  DoLP\n");
    int n = 0;
    const auto row = [](const char* label, const Light& l) {
        char dolp[48] = "";
        if (l.polarization.measured)
            std::snprintf(dolp, sizeof dolp, "%.3f%s", l.polarization.dolp, l.polarization.uncertain ? " (uncertain)" : "");
        std::printf("  %-3s%8.2f° %9.2f° %6.2f° %11.4g%s %11.4g  %.3f %.3f %.3f   %.2f      %s\n", label, l.azimuth_deg,
                    l.elevation_deg, l.angular_radius_deg, l.intensity, l.saturated ? "*" : " ", l.irradiance, l.color.r,
                    l.color.g, l.color.b, l.shadow_softness, dolp);
    };
    for (const Light& l : est.lights)
        row(std::to_string(++n).c_str(), l);
    if (std::any_of(est.lights.begin(), est.lights.end(), [](const Light& l) { return l.saturated; }))
        std::printf("  * saturated: the source clipped, intensity is a lower bound\n");
    if (!est.rejected.empty())
        std::printf("  rejected (not lights):\n");
    for (const RejectedLight& r : est.rejected)
        std::printf("  -  %8.2f° %9.2f° %6.2f°  %-10s %s\n", r.light.azimuth_deg, r.light.elevation_deg, r.light.angular_radius_deg,
                    toString(r.reason), r.detail.c_str());
}

// "0:a.exr,45:b.exr,…" → captures. Throws lumis::Error naming the item that is wrong.
std::vector<PolarizedCapture> readPolarizedCaptures(const std::string& list)
{
    std::vector<PolarizedCapture> captures;
    std::stringstream in(list);
    std::string item;
    while (std::getline(in, item, ',')) {
        const auto colon = item.find(':');
        double angle = 0.0;
        if (colon == std::string::npos || !parseNumber(item.substr(0, colon), angle) || colon + 1 >= item.size())
            throw Error("--pol: '" + item + "' is not ANGLE:FILE (e.g. 45:b.exr)");
        PolarizedCapture c;
        c.analyser_deg = angle;
        c.image = loadPanorama(item.substr(colon + 1));
        captures.push_back(std::move(c));
    }
    return captures;
}

std::vector<PolarizedCapture> readMosaic(const std::string& path)
{
    cv::Mat raw = cv::imread(path, cv::IMREAD_UNCHANGED);
    if (raw.empty())
        throw Error(path + ": cannot read the mosaic image");
    if (raw.depth() == CV_32F || raw.depth() == CV_16U) {
        raw = readLinearImage(path).rgb; // HDR, or 16-bit decoded to linear
        return demosaicToCaptures(raw, DemosaicMode::HalfResolution, path);
    }
    if (raw.channels() == 3)
        cv::cvtColor(raw, raw, cv::COLOR_BGR2RGB);
    else if (raw.channels() == 4)
        cv::cvtColor(raw, raw, cv::COLOR_BGRA2RGB);
    return demosaicToCaptures(raw, DemosaicMode::HalfResolution, path, 1.0f);
}

} // namespace

int lightsCommand(std::span<char* const> args)
{
    std::string path, pol, mosaic, chain_text;
    bool json = false;
    LightDetectionOptions options;
    FalseLightOptions false_light;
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
        } else if (a == "--pol" || a == "--mosaic" || a == "--filter-chain") {
            if (k + 1 >= args.size())
                return usage(a + " needs a value");
            (a == "--pol" ? pol : a == "--mosaic" ? mosaic : chain_text) = args[++k];
        } else if (a == "--min-dolp") {
            if (!value(number))
                return usage("--min-dolp needs a number");
            false_light.min_dolp = number;
        } else if (a == "--reject-uncertain") {
            false_light.reject_uncertain = true;
        } else if (!a.empty() && a[0] == '-') {
            return usage("unknown option '" + a + "'");
        } else if (path.empty()) {
            path = a;
        } else {
            return usage("only one panorama, got '" + path + "' and '" + a + "'");
        }
    }
    const bool polarized = !pol.empty() || !mosaic.empty();
    if (!pol.empty() && !mosaic.empty())
        return usage("give --pol or --mosaic, not both");
    if (polarized && !path.empty())
        return usage("with --pol or --mosaic the panorama is their S0: do not also give '" + path + "'");
    if (polarized && !chain_text.empty())
        return usage("--filter-chain describes a single panorama shot through films, not polarized captures");
    if (!polarized && path.empty())
        return usage("missing the panorama file");
    validate(options);
    validate(false_light);

    const auto start = std::chrono::steady_clock::now();
    Panorama pano;
    StokesImage stokes;
    if (polarized) {
        stokes = computeStokes(!pol.empty() ? readPolarizedCaptures(pol) : readMosaic(mosaic));
        pano = stokes.intensity(!pol.empty() ? "S0 of " + pol : "S0 of " + mosaic);
    } else {
        pano = loadPanorama(path);
    }
    const double load_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    LightEstimate est;
    if (!chain_text.empty()) {
        const FilterChain chain = parseFilterChain(chain_text);
        const FilterChainDetection d = adaptToFilterChain(options, chain, pano.clip_level);
        if (!json)
            std::printf("through films at %s: unpolarized transmission %.4g, polarized %.4g … %.4g; static threshold %s\n",
                        chain_text.c_str(), d.transmission, chain.transmissionRange().min, d.max_transmission,
                        d.static_threshold > 0.0 ? std::to_string(d.static_threshold).c_str() : "none (HDR)");
        est = detectThroughFilterChain(pano, chain, options);
    } else {
        est = detectIncidentLights(pano, options);
    }
    if (polarized)
        rejectFalseLights(est, stokes, false_light);
    if (json)
        std::cout << dumpFiniteJson(toJson(pano, est, load_ms), 2, "lumis lights --json") << '\n';
    else
        printTable(pano, est, load_ms);
    return 0;
}

} // namespace lumis::cli
