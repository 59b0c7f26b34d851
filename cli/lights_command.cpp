// `lumis lights PANO`: prints the detected lights as a table or as JSON (docs/lights.md).
#include "command.hpp"
#include "elapsed.hpp"
#include "json_output.hpp"
#include "light_json.hpp"
#include "outputs.hpp"
#include "sh_json.hpp"

#include <lumis/core/error.hpp>
#include <lumis/core/image/image_io.hpp>
#include <lumis/core/lights/detect_incident_lights.hpp>
#include <lumis/core/polarization/false_light.hpp>
#include <lumis/core/polarization/mosaic.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace lumis::cli {
namespace {

struct LightsArguments {
    std::string path, pol, mosaic, chain_text;
    bool json = false;
    LightDetectionOptions options;
    FalseLightOptions false_light;
};

nlohmann::json toJson(const Panorama& pano, const LightEstimate& est, double load_ms)
{
    nlohmann::json lights = nlohmann::json::array();
    for (const Light& l : est.lights)
        lights.push_back(lightJson(l));
    nlohmann::json rejected = nlohmann::json::array();
    for (const RejectedLight& r : est.rejected)
        rejected.push_back(rejectedLightJson(r));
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

// "0:a.exr,45:b.exr,…" → captures. Every item is checked before any file is read: one that is
// not ANGLE:FILE is a UsageError naming it.
std::vector<PolarizedCapture> readPolarizedCaptures(const std::string& list)
{
    std::vector<std::pair<double, std::string>> items;
    std::stringstream in(list);
    std::string item;
    while (std::getline(in, item, ',')) {
        const auto colon = item.find(':');
        double angle = 0.0;
        if (colon == std::string::npos || !parseNumber(item.substr(0, colon), angle) || colon + 1 >= item.size())
            throw UsageError("--pol: '" + item + "' is not ANGLE:FILE (e.g. 45:b.exr)");
        items.emplace_back(angle, item.substr(colon + 1));
    }
    std::vector<PolarizedCapture> captures;
    for (const auto& [angle, file] : items) {
        PolarizedCapture c;
        c.analyser_deg = angle;
        c.image = loadPanorama(file);
        captures.push_back(std::move(c));
    }
    return captures;
}

// A mosaic sensor image, read as every image is (readLinearImage: HDR as stored, 8/16-bit
// decoded from sRGB) and clipped at 1 unless HDR, as loadPanorama does.
std::vector<PolarizedCapture> readMosaic(const std::string& path)
{
    const LinearImage image = readLinearImage(path);
    return demosaicToCaptures(image.rgb, DemosaicMode::HalfResolution, path,
                              image.high_dynamic_range ? std::numeric_limits<float>::infinity() : 1.0f);
}

// The SDK checks the detection options; on the command line a bad one is a usage error.
template <typename Options>
void validateAsUsage(const Options& options)
{
    try {
        validate(options);
    } catch (const Error& e) {
        throw UsageError(e.what());
    }
}

int runLights(const LightsArguments& a)
{
    const bool polarized = !a.pol.empty() || !a.mosaic.empty();
    if (!a.pol.empty() && !a.mosaic.empty())
        throw UsageError("give --pol or --mosaic, not both");
    if (polarized && !a.path.empty())
        throw UsageError("with --pol or --mosaic the panorama is their S0: do not also give '" + a.path + "'");
    if (polarized && !a.chain_text.empty())
        throw UsageError("--filter-chain describes a single panorama shot through films, not polarized captures");
    if (!polarized && a.path.empty())
        throw UsageError("missing the panorama file");
    validateAsUsage(a.options);
    validateAsUsage(a.false_light);

    const auto start = std::chrono::steady_clock::now();
    Panorama pano;
    StokesImage stokes;
    if (polarized) {
        stokes = computeStokes(!a.pol.empty() ? readPolarizedCaptures(a.pol) : readMosaic(a.mosaic));
        pano = stokes.intensity(!a.pol.empty() ? "S0 of " + a.pol : "S0 of " + a.mosaic);
    } else {
        pano = loadPanorama(a.path);
    }
    const double load_ms = msSince(start);
    LightEstimate est;
    if (!a.chain_text.empty()) {
        const FilterChain chain = parseFilterChain(a.chain_text);
        const FilterChainDetection d = adaptToFilterChain(a.options, chain, pano.clip_level);
        if (!a.json)
            std::printf("through films at %s: unpolarized transmission %.4g, polarized %.4g … %.4g; static threshold %s\n",
                        a.chain_text.c_str(), d.transmission, chain.transmissionRange().min, d.max_transmission,
                        d.static_threshold > 0.0 ? std::to_string(d.static_threshold).c_str() : "none (HDR)");
        est = detectThroughFilterChain(pano, chain, a.options);
    } else {
        est = detectIncidentLights(pano, a.options);
    }
    if (polarized)
        rejectFalseLights(est, stokes, a.false_light);
    if (a.json)
        std::cout << dumpFiniteJson(toJson(pano, est, load_ms), 2, "lumis lights --json") << '\n';
    else
        printTable(pano, est, load_ms);
    return 0;
}

} // namespace

RunCommand declareLights(CommandOptions& o)
{
    auto a = std::make_shared<LightsArguments>();
    LightDetectionOptions& options = a->options;
    o.positional("PANO", a->path, "the equirectangular panorama (2:1; EXR, HDR, PNG, JPEG)", Given::Optional);
    o.value("--mode", "sphere|thesis", "detection pipeline (default sphere)", [&options](const std::string& text) -> std::string {
        if (text == "sphere")
            options.mode = LightDetectionMode::Sphere;
        else if (text == "thesis")
            options.mode = LightDetectionMode::Thesis;
        else
            return "must be 'sphere' or 'thesis'";
        return {};
    });
    o.value("--max-res", "W", "working resolution: detect regions at most W pixels wide (default 1024, 0 = full)",
            readWhole(options.working_width, 0, std::numeric_limits<int>::max(), "needs a whole number of pixels (0 = full resolution)"));
    o.value("--min-power", "F", "drop lights below this fraction of the map's irradiance (default 0.005)",
            readNumber(options.min_power_fraction));
    o.value("--merge-angle", "DEG", "lights closer than this become one (default 1)", readNumber(options.merge_angle_deg));
    o.value("--max-lights", "N", "keep at most N lights (default 16)",
            readWhole(options.max_lights, 0, std::numeric_limits<int>::max(), "needs a whole number"));
    o.flag("--json", a->json, "print JSON instead of a table");
    o.group("polarization (docs/polarization.md)");
    o.text("--pol", a->pol, "A:FILE,B:FILE,...",
           "captures through a polarizer at A, B, … degrees (3 or more; e.g.\n"
           "0:a.exr,45:b.exr,90:c.exr,135:d.exr): lights are found in their S0\n"
           "and clear reflections are rejected; PANO is then not given");
    o.text("--mosaic", a->mosaic, "FILE", "a polarization-mosaic sensor image (2x2: 90 45 / 135 0), instead of --pol");
    o.text("--filter-chain", a->chain_text, "A,B,...", "PANO was shot through polarizing films at these angles (e.g. 0,45,90)");
    o.value("--min-dolp", "X", "never call a region polarized below this DoLP (default 0.05)", readNumber(a->false_light.min_dolp));
    o.flag("--reject-uncertain", a->false_light.reject_uncertain,
           "also reject lights whose polarization could not be judged (saturated)");
    return [a] { return runLights(*a); };
}

} // namespace lumis::cli
