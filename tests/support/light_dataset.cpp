#include "support/light_dataset.hpp"

#include <lumis/core/error.hpp>
#include "support/synthetic_panorama.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

namespace lumis::test {
namespace {

glm::dvec3 vec3(const nlohmann::json& j) { return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()}; }
double luminance(const glm::dvec3& c) { return 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b; }

} // namespace

std::vector<DatasetScene> loadLightDataset(const std::string& data_dir)
{
    const std::filesystem::path dir = std::filesystem::path(data_dir) / "panoramas";
    std::vector<DatasetScene> scenes;
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
        if (entry.path().extension() != ".json")
            continue;
        std::ifstream in(entry.path());
        nlohmann::json j;
        try {
            in >> j;
            DatasetScene s;
            s.id = j.at("scene_id").get<std::string>();
            s.hdr_path = (dir / j.at("files").at("hdr").get<std::string>()).string();
            s.ldr_path = (dir / j.at("files").at("ldr").get<std::string>()).string();
            double total = 0.0;
            for (const auto& e : j.at("emitters")) {
                TruthLight l;
                l.direction = vec3(e.at("direction_lumis"));
                l.angular_radius_deg = e.at("angular_radius_deg").get<double>();
                l.radiance = vec3(e.at("radiance_linear_rgb"));
                l.irradiance = luminance(vec3(e.at("irradiance_at_camera_rgb")));
                total += l.irradiance;
                s.lights.push_back(l);
            }
            for (TruthLight& l : s.lights)
                l.required = l.irradiance >= 0.02 * total;
            for (const auto& f : j.at("false_positives"))
                s.false_positives.push_back({vec3(f.at("direction_lumis")), f.at("type").get<std::string>()});
            scenes.push_back(std::move(s));
        } catch (const nlohmann::json::exception& e) {
            throw Error("malformed ground truth '" + entry.path().string() + "': " + e.what());
        }
    }
    if (ec || scenes.empty())
        throw Error("no ground-truth panoramas in '" + dir.string() + "'");
    std::sort(scenes.begin(), scenes.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
    return scenes;
}

double SceneScore::max_error_deg() const
{
    return errors_deg.empty() ? 0.0 : *std::max_element(errors_deg.begin(), errors_deg.end());
}

double SceneScore::rms_error_deg() const
{
    if (errors_deg.empty())
        return 0.0;
    double sum = 0.0;
    for (const double e : errors_deg)
        sum += e * e;
    return std::sqrt(sum / static_cast<double>(errors_deg.size()));
}

SceneScore scoreDetection(const DatasetScene& scene, const LightEstimate& est, double slack_deg)
{
    SceneScore score;
    std::vector<bool> used(est.lights.size(), false);
    for (const TruthLight& t : scene.lights) {
        int best = -1;
        double best_angle = t.angular_radius_deg + slack_deg;
        for (std::size_t k = 0; k < est.lights.size(); ++k) {
            const double a = angleBetweenDeg(est.lights[k].direction, t.direction);
            if (!used[k] && a <= best_angle) {
                best_angle = a;
                best = static_cast<int>(k);
            }
        }
        if (best >= 0) {
            used[static_cast<std::size_t>(best)] = true;
            if (t.required)
                score.errors_deg.push_back(best_angle);
        } else if (t.required) {
            ++score.missed;
        }
    }
    for (std::size_t k = 0; k < est.lights.size(); ++k) {
        if (used[k])
            continue;
        ++score.false_lights;
        for (const TruthFalsePositive& f : scene.false_positives)
            if (f.type != "white_wall_hotspot" && angleBetweenDeg(est.lights[k].direction, f.direction) < 3.0) {
                ++score.false_reflections;
                break;
            }
    }
    return score;
}

} // namespace lumis::test
