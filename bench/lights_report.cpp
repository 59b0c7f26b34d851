// Prints the markdown tables of docs/lights.md: accuracy on the path-traced dataset, speed
// against error over working resolutions, and the two threshold rules on textured maps.
// Timing: wall clock, one thread, median of repeated runs with buffers reused (an honest
// harness; Google Benchmark figures come from bench_lights).
#include "bench_scenes.hpp"
#include <lumis/core/image/image_io.hpp>
#include <lumis/core/lights/detect_incident_lights.hpp>
#include "support/light_dataset.hpp"

#include <opencv2/core/utility.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

namespace {

using lumis::LightDetectionMode;
using lumis::LightDetectionOptions;
using lumis::LightEstimate;
using lumis::Panorama;

const char* modeName(LightDetectionMode m) { return m == LightDetectionMode::Sphere ? "sphere" : "thesis"; }

double medianTimeMs(const Panorama& pano, const LightDetectionOptions& options, int runs, LightEstimate& last)
{
    lumis::LightDetector detector;
    last = detector.detect(pano, options); // warm the buffers
    std::vector<double> times;
    for (int k = 0; k < runs; ++k) {
        const auto t0 = std::chrono::steady_clock::now();
        last = detector.detect(pano, options);
        times.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    std::nth_element(times.begin(), times.begin() + runs / 2, times.end());
    return times[static_cast<std::size_t>(runs / 2)];
}

void datasetTable()
{
    std::printf("### Path-traced dataset (1024×512, data/panoramas)\n\n");
    std::printf("| scene | input | mode | lights | required found | max error | RMS error | missed | false (of which reflections) |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|\n");
    for (const auto& scene : lumis::test::loadLightDataset(LUMIS_DATA_DIR)) {
        int required = 0;
        for (const auto& l : scene.lights)
            required += l.required ? 1 : 0;
        for (const bool hdr : {true, false}) {
            const Panorama pano = lumis::loadPanorama(hdr ? scene.hdr_path : scene.ldr_path);
            for (const LightDetectionMode mode : {LightDetectionMode::Sphere, LightDetectionMode::Thesis}) {
                LightDetectionOptions o;
                o.mode = mode;
                const LightEstimate est = lumis::detectIncidentLights(pano, o);
                const auto s = lumis::test::scoreDetection(scene, est);
                std::printf("| %s | %s | %s | %zu | %zu/%d | %.3f° | %.3f° | %d | %d (%d) |\n", scene.id.c_str(),
                            hdr ? "EXR" : "PNG", modeName(mode), est.lights.size(), s.errors_deg.size(), required,
                            s.max_error_deg(), s.rms_error_deg(), s.missed, s.false_lights, s.false_reflections);
            }
        }
    }
    std::printf("\n");
}

void speedVersusError()
{
    std::printf("### Speed against error (synthetic room: 0.5° sun, 20° softbox, 3° lamp, 1.5° seam lamp)\n\n");
    std::printf("| panorama | mode | working width | median time | lights | max direction error | missed | false |\n");
    std::printf("|---|---|---|---|---|---|---|---|\n");
    for (const int width : {1024, 2048, 3840}) {
        const lumis::test::SyntheticScene scene = lumis::bench::benchmarkScene(width);
        const Panorama pano = lumis::test::renderSyntheticPanorama(scene);
        for (const LightDetectionMode mode : {LightDetectionMode::Sphere, LightDetectionMode::Thesis}) {
            for (const int working : {0, 1024, 512, 256, 128}) {
                if (working >= width)
                    continue;
                LightDetectionOptions o;
                o.mode = mode;
                o.working_width = working;
                LightEstimate est;
                const double ms = medianTimeMs(pano, o, width >= 3840 ? 9 : 21, est);
                // Score against the scene's lights (all required).
                lumis::test::DatasetScene truth;
                for (const auto& l : scene.lights)
                    truth.lights.push_back({l.direction, l.angular_radius_deg, l.radiance, 1.0, true});
                const auto s = lumis::test::scoreDetection(truth, est);
                std::printf("| %d×%d | %s | %s | %.2f ms | %zu | %.3f° | %d | %d |\n", width, width / 2, modeName(mode),
                            working == 0 ? "full" : std::to_string(est.working_width).c_str(), ms, est.lights.size(),
                            s.max_error_deg(), s.missed, s.false_lights);
            }
        }
    }
    std::printf("\n");
}

void thresholdRules()
{
    std::printf("### Threshold rules on textured maps (no light, or known lights only)\n\n");
    std::printf("| map | thesis: median rule threshold | thesis regions | sphere: threshold (× median) | sphere candidates | sphere lights |\n");
    std::printf("|---|---|---|---|---|---|\n");
    struct Case {
        std::string name;
        Panorama pano;
    };
    std::vector<Case> cases;
    for (const double contrast : {4.0, 30.0, 100.0}) {
        lumis::test::SyntheticScene s;
        s.width = 2048;
        s.background_kind = lumis::test::Background::Textured;
        s.texture_contrast = contrast;
        cases.push_back({"textured room, contrast " + std::to_string(static_cast<int>(contrast)) + ":1, no light",
                         lumis::test::renderSyntheticPanorama(s)});
    }
    cases.push_back({"forest.exr (HDRI with sun)", lumis::loadPanorama(std::string(LUMIS_DATA_DIR) + "/environments/forest.exr")});
    for (const auto& scene : lumis::test::loadLightDataset(LUMIS_DATA_DIR))
        cases.push_back({scene.id + ".exr", lumis::loadPanorama(scene.hdr_path)});
    for (const Case& c : cases) {
        LightDetectionOptions thesis;
        thesis.mode = LightDetectionMode::Thesis;
        thesis.max_lights = 100000;
        const LightEstimate t = lumis::detectIncidentLights(c.pano, thesis);
        const LightEstimate s = lumis::detectIncidentLights(c.pano);
        std::printf("| %s | %.0f / 255 | %d | %.3g (%.0f×) | %d | %zu |\n", c.name.c_str(), t.threshold, t.candidates,
                    s.threshold, s.background_luminance > 0 ? s.threshold / s.background_luminance : 0.0, s.candidates,
                    s.lights.size());
    }
    std::printf("\n");
}

} // namespace

int main(int argc, char** argv)
{
    cv::setNumThreads(1);
    const std::string only = argc > 1 ? argv[1] : "";
    if (only.empty() || only == "dataset")
        datasetTable();
    if (only.empty() || only == "speed")
        speedVersusError();
    if (only.empty() || only == "thresholds")
        thresholdRules();
    return 0;
}
