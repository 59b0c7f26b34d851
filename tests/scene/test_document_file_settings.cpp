// The scene format's settings beyond the files: the detector's thresholds, the user's light pins,
// a dual-fisheye 360° source, frame sources that are not single files (a camera, a folder, a
// pattern), and a material's texture slots. Each is read, checked with an error naming the JSON
// path, written back, and survives load → save → load unchanged.
#include <lumis/core/error.hpp>
#include <lumis/scene/ar/ar_scene.hpp>
#include <lumis/scene/document/commands.hpp>
#include <lumis/scene/document/document_file.hpp>
#include "support/error_text.hpp"
#include "support/temp_dir.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace {

namespace fs = std::filesystem;
using namespace lumis;
using lumis::test::contains;
using lumis::test::errorOf;

const std::string kMaterials = std::string(LUMIS_SOURCE_DIR) + "/materials";

class SettingsFile : public ::testing::Test {
protected:
    void SetUp() override
    {
        for (const char* asset : {"models/sphere.glb", "ar/ar_room_warm_lamp_ar_bg.png", "ar/ar_room_warm_lamp_pano.exr"})
            fs::copy_file(fs::path(LUMIS_DATA_DIR) / asset, dir / fs::path(asset).filename().string());
        std::ofstream(dir.file("theta.yaml")) << "%YAML:1.0\n";
        fs::create_directory(dir / "frames");
    }
    std::string write(const std::string& settings, const std::string& nodes = "", const std::string& name = "scene.json")
    {
        std::ofstream(dir.file(name)) << R"({"lumis_scene": 1, "settings": {)" << settings << R"(}, "nodes": [)" << nodes << "]}";
        return dir.file(name);
    }
    std::string errorFor(const std::string& settings, const std::string& nodes = "")
    {
        const std::string file = write(settings, nodes);
        return errorOf([&] { loadSceneDocument(file, kMaterials); });
    }
    SceneDocument roundTrip(const SceneDocument& doc)
    {
        saveSceneDocument(doc, dir.file("saved.json"));
        return loadSceneDocument(dir.file("saved.json"), kMaterials);
    }
    lumis::test::TempDir dir{"lumis_document_settings_"};
};

const std::string kPins = R"("estimate": {"detection_ratio": 12.5, "min_power_fraction": 0.02, "light_pins": [
    {"match": [179.5, 30], "azimuth_deg": -178, "elevation_deg": 35, "colour": [1, 0.8, 0.6], "irradiance": 2.5,
     "angular_radius_deg": 3},
    {"match": [0, -89.9], "suppress": true}]})";

TEST_F(SettingsFile, ThresholdsAndPinsAreReadAndWrittenBack)
{
    const SceneDocument doc = loadSceneDocument(write(R"("panorama": "ar_room_warm_lamp_pano.exr", )" + kPins), kMaterials);
    const EstimateSettings& e = doc.settings().estimate;
    EXPECT_EQ(e.detection_ratio, 12.5);
    EXPECT_EQ(e.min_power_fraction, 0.02);
    ASSERT_EQ(e.light_pins.size(), 2u);
    const LightPin& held = e.light_pins[0];
    EXPECT_EQ(held.match_azimuth_deg, 179.5);
    EXPECT_EQ(held.match_elevation_deg, 30.0);
    EXPECT_FALSE(held.suppress);
    EXPECT_EQ(held.azimuth_deg, -178.0);
    EXPECT_EQ(held.elevation_deg, 35.0);
    EXPECT_EQ(held.colour, glm::dvec3(1, 0.8, 0.6));
    EXPECT_EQ(held.irradiance, 2.5);
    EXPECT_EQ(held.angular_radius_deg, 3.0);
    const LightPin& suppressed = e.light_pins[1];
    EXPECT_TRUE(suppressed.suppress);
    EXPECT_EQ(suppressed.azimuth_deg, 0.0); // a pin's own direction defaults to its match
    EXPECT_EQ(suppressed.elevation_deg, -89.9);

    const SceneDocument again = roundTrip(doc);
    EXPECT_TRUE(again.settings() == doc.settings());
    EXPECT_EQ(sceneDocumentJson(again, dir.path().string()), sceneDocumentJson(doc, dir.path().string()));
}

TEST_F(SettingsFile, UnsetThresholdsStayUnsetAndAreNotWritten)
{
    const SceneDocument doc = loadSceneDocument(write(R"("estimate": {"detection_width": 512})"), kMaterials);
    EXPECT_FALSE(doc.settings().estimate.detection_ratio);
    EXPECT_FALSE(doc.settings().estimate.min_power_fraction);
    EXPECT_TRUE(doc.settings().estimate.light_pins.empty());
    const std::string json = sceneDocumentJson(doc);
    EXPECT_FALSE(contains(json, "detection_ratio")) << json;
    EXPECT_FALSE(contains(json, "light_pins")) << json;
}

TEST_F(SettingsFile, ThresholdsAndPinsOutOfRangeAreNamed)
{
    const auto expectError = [&](const std::string& estimate, const std::string& want) {
        const std::string error = errorFor(R"("panorama": "ar_room_warm_lamp_pano.exr", "estimate": )" + estimate);
        EXPECT_TRUE(contains(error, "scene.json: $.settings.estimate." + want)) << error;
    };
    expectError(R"({"detection_ratio": 1.0})", "detection_ratio: expected a ratio to the background in (1, 1000], not 1");
    expectError(R"({"detection_ratio": 1e9})", "detection_ratio: expected a ratio");
    expectError(R"({"min_power_fraction": -0.1})", "min_power_fraction: expected a fraction of the map's irradiance in [0, 1)");
    expectError(R"({"min_power_fraction": 1})", "min_power_fraction: expected a fraction");
    expectError(R"({"light_pins": {}})", "light_pins: expected an array of pins");
    expectError(R"({"light_pins": [{"azimuth_deg": 3}]})", "light_pins[0].match: missing");
    expectError(R"({"light_pins": [{"match": [1]}]})", "light_pins[0].match: expected [azimuth_deg, elevation_deg]");
    expectError(R"({"light_pins": [{"match": [0, 0], "irradience": 1}]})",
                "light_pins[0].irradience: unknown key 'irradience' (did you mean 'irradiance'?)");
    expectError(R"({"light_pins": [{"match": [0, 95]}]})", "light_pins[0]");
    expectError(R"({"light_pins": [{"match": [0, 10], "irradiance": -1}]})", "light_pins[0]");
    std::string many = R"({"light_pins": [)";
    for (int i = 0; i <= kMaxSceneDocumentLightPins; ++i)
        many += std::string(i ? "," : "") + R"({"match": [0, 0], "suppress": true})";
    expectError(many + "]}", "light_pins: 65 pins, more than 64 (kMaxSceneDocumentLightPins)");
}

TEST_F(SettingsFile, PinsSetByACommandAreCheckedAndUndone)
{
    SceneDocument doc = loadSceneDocument(write(R"("panorama": "ar_room_warm_lamp_pano.exr")"), kMaterials);
    CommandStack commands{doc};
    SceneSettings settings = doc.settings();
    settings.estimate.light_pins.push_back(LightPin{10, 20, false, 12, 22, glm::dvec3(1), 0.5, 1.0});
    commands.execute(std::make_unique<SetSettings>(settings));
    EXPECT_EQ(doc.settings().estimate.light_pins.size(), 1u);
    settings.estimate.light_pins[0].angular_radius_deg = std::nan("");
    const std::string error = errorOf([&] { commands.execute(std::make_unique<SetSettings>(settings)); });
    EXPECT_TRUE(contains(error, "settings.estimate.light_pins[0]")) << error;
    EXPECT_TRUE(contains(error, "angular_radius_deg")) << error;
    EXPECT_EQ(doc.settings().estimate.light_pins[0].angular_radius_deg, 1.0); // the refused edit changed nothing
    commands.undo();
    EXPECT_TRUE(doc.settings().estimate.light_pins.empty());
}

TEST_F(SettingsFile, FrameSourcesMayBeACameraAFolderOrAPattern)
{
    const SceneDocument doc = loadSceneDocument(
        write(R"("frame": "/dev/video0", "panorama": "frames/%04d.exr", "panorama_calibration": "theta.yaml")"), kMaterials);
    EXPECT_EQ(doc.settings().frame, "/dev/video0");
    EXPECT_EQ(doc.resolvePath(doc.settings().frame), "/dev/video0"); // a device is not under the scene's folder
    EXPECT_EQ(doc.settings().panorama, "frames/%04d.exr");
    EXPECT_EQ(doc.settings().panorama_calibration, "theta.yaml");
    const SceneDocument folder = loadSceneDocument(write(R"("panorama": "frames")"), kMaterials);
    EXPECT_EQ(folder.settings().panorama, "frames");
    EXPECT_TRUE(roundTrip(doc).settings() == doc.settings());
}

TEST_F(SettingsFile, SourcesAndTheCalibrationAreCheckedByName)
{
    std::string error = errorFor(R"("frame": "/dev/sda")");
    EXPECT_TRUE(contains(error, "$.settings.frame: '/dev/sda' is outside the scene's folder")) << error;
    error = errorFor(R"("frame": "../frames/%04d.png")");
    EXPECT_TRUE(contains(error, "$.settings.frame: '../frames/%04d.png' is outside the scene's folder")) << error;
    error = errorFor(R"("frame": "missing.mp4")");
    EXPECT_TRUE(contains(error, "$.settings.frame")) << error;
    EXPECT_TRUE(contains(error, "missing.mp4")) << error;
    error = errorFor(R"("panorama": "ar_room_warm_lamp_pano.exr", "panorama_calibration": "nope.yaml")");
    EXPECT_TRUE(contains(error, "$.settings.panorama_calibration")) << error;
    EXPECT_TRUE(contains(error, "nope.yaml")) << error;
    error = errorFor(R"("panorama_calibration": "theta.yaml")");
    EXPECT_TRUE(contains(error, "$.settings.panorama_calibration: names a dual-fisheye calibration but the scene has no 360° source"))
        << error;
}

const std::string kTexturedNode = R"({"id": 1, "name": "ball", "model": {"path": "sphere.glb"},
    "material": {"name": "lambert", "textures": {"normal": "ar_room_warm_lamp_ar_bg.png"}}})";

TEST_F(SettingsFile, TextureSlotsAreReadWrittenAndRebasedOnSaveAs)
{
    const SceneDocument doc = loadSceneDocument(write("", kTexturedNode), kMaterials);
    const MaterialComponent& material = *doc.node(1)->material;
    EXPECT_EQ(material.textures, (std::map<std::string, std::string>{{"normal", "ar_room_warm_lamp_ar_bg.png"}}));
    EXPECT_EQ(*roundTrip(doc).node(1), *doc.node(1));
    // Written for a sub-folder, the texture path is rewritten to still name the same image.
    fs::create_directory(dir / "sub");
    const std::string json = sceneDocumentJson(doc, dir.file("sub"));
    EXPECT_TRUE(contains(json, "\"normal\": \"../ar_room_warm_lamp_ar_bg.png\"")) << json;
}

TEST_F(SettingsFile, TextureSlotsAreCheckedByName)
{
    std::string error = errorFor("", R"({"id": 1, "material": {"name": "lambert", "textures": ["a.png"]}})");
    EXPECT_TRUE(contains(error, "$.nodes[0].material.textures: expected an object of slot: image file")) << error;
    error = errorFor("", R"({"id": 1, "material": {"name": "lambert", "textures": {"normal": "gone.png"}}})");
    EXPECT_TRUE(contains(error, "$.nodes[0].material.textures.normal")) << error;
    EXPECT_TRUE(contains(error, "gone.png")) << error;
    error = errorFor("", R"({"id": 1, "material": {"name": "lambert", "textures": {"normal map": "sphere.glb"}}})");
    EXPECT_TRUE(contains(error, "$.nodes[0].material.textures")) << error;
    EXPECT_TRUE(contains(error, "normal map")) << error;
    // A slot the material's schema does not have (refraction has a tint, no base colour map).
    error = errorFor("", R"({"id": 1, "material": {"name": "refraction", "textures": {"base_color": "sphere.glb"}}})");
    EXPECT_TRUE(contains(error, "$.nodes[0].material.textures.base_color")) << error;
    EXPECT_TRUE(contains(error, "refraction")) << error;

    // Through a command: an absolute path is refused, the material stays as it was.
    SceneDocument doc = loadSceneDocument(write("", kTexturedNode), kMaterials);
    CommandStack commands{doc};
    MaterialComponent material = *doc.node(1)->material;
    material.textures["normal"] = "/etc/passwd";
    error = errorOf([&] { commands.execute(std::make_unique<SetMaterial>(1, material)); });
    EXPECT_TRUE(contains(error, "material.textures.normal: '/etc/passwd' is outside the scene's folder")) << error;
    EXPECT_EQ(doc.node(1)->material->textures.at("normal"), "ar_room_warm_lamp_ar_bg.png");
}

TEST_F(SettingsFile, AnArSceneRefusesTexturesItCannotHold)
{
    // An ArScene object has no texture slots: reading such a scene as one would drop them.
    const std::string error = errorOf([&] { loadArScene(write("", kTexturedNode), kMaterials); });
    EXPECT_TRUE(contains(error, "(node 1) has texture slots, which an ArScene cannot hold")) << error;
}

} // namespace
