#pragma once
// The path-traced panoramas of data/panoramas with their ground-truth lights (data/README.md),
// and the scoring of a detection against them: matched, missed and false lights.
#include <lumis/core/lights/light_estimate.hpp>

#include <glm/vec3.hpp>

#include <string>
#include <vector>

namespace lumis::test {

struct TruthLight {
    glm::dvec3 direction;     // lumis frame
    double angular_radius_deg;
    glm::dvec3 radiance;
    double irradiance;        // luminance of irradiance_at_camera_rgb
    bool required;            // ≥ 2 % of the scene's total emitter irradiance
};

struct TruthFalsePositive {
    glm::dvec3 direction;
    std::string type;         // "mirror_reflection", "glossy_reflection", "white_wall_hotspot"
};

struct DatasetScene {
    std::string id;
    std::string hdr_path, ldr_path;
    std::vector<TruthLight> lights;
    std::vector<TruthFalsePositive> false_positives;
};

// All scenes of <data_dir>/panoramas, sorted by id. Throws lumis::Error on a malformed file.
std::vector<DatasetScene> loadLightDataset(const std::string& data_dir);

struct SceneScore {
    std::vector<double> errors_deg;  // per matched required light
    int missed = 0;                  // required lights with no detection near them
    int false_lights = 0;            // detections that match no real light
    int false_reflections = 0;       // of which: at a listed reflection (polarization's job)
    double max_error_deg() const;
    double rms_error_deg() const;
};

// A detection matches a true light when it lies within the light's radius + `slack_deg`.
SceneScore scoreDetection(const DatasetScene& scene, const LightEstimate& estimate, double slack_deg = 3.0);

} // namespace lumis::test
