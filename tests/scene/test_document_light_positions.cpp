// Light positions in scene files (docs/scene_document.md): a pin's distance_m
// (settings.estimate.light_pins[i].distance_m) and where the 360° camera stood
// (settings.panorama_position), in a document and in an AR scene file ($.estimate,
// $.panorama_position). Each is read, written back, survives load → save → load, stays absent
// when absent, and a bad value is refused with an error naming its JSON path.
#include <lumis/core/error.hpp>
#include <lumis/scene/ar/ar_scene.hpp>
#include <lumis/scene/ar/ar_scene_document.hpp>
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

constexpr const char* kPinnedLamp = R"({"light_pins": [
    {"match": [98.13, 39.12], "irradiance": 0.95, "angular_radius_deg": 1.89, "distance_m": 1.8228},
    {"match": [-90, 20], "irradiance": 0.5}]})";

class LightPositionsFile : public ::testing::Test {
protected:
    void SetUp() override
    {
        for (const char* asset : {"models/sphere.glb", "ar/ar_room_warm_lamp_ar_bg.png", "ar/ar_room_warm_lamp_pano.exr"})
            fs::copy_file(fs::path(LUMIS_DATA_DIR) / asset, dir / fs::path(asset).filename().string());
    }
    std::string document(const std::string& settings)
    {
        std::ofstream(dir.file("scene.json")) << R"({"lumis_scene": 1, "settings": {"panorama": "ar_room_warm_lamp_pano.exr")"
                                              << settings << R"(}, "nodes": []})";
        return dir.file("scene.json");
    }
    // An AR scene file like samples/ar_room/scene.json, with `extra` keys at its top level.
    std::string arScene(const std::string& extra)
    {
        std::ofstream(dir.file("ar.json")) << R"({"camera": {"width": 96, "height": 54, "fx": 83, "fy": 83, "cx": 47.5,
            "cy": 26.5, "R": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "t": [0, 0, 2]},
            "frame": "ar_room_warm_lamp_ar_bg.png", "panorama": "ar_room_warm_lamp_pano.exr",
            "objects": [{"model": "sphere.glb", "position": [0.3, 0.5, 0]}])"
                                           << extra << "}";
        return dir.file("ar.json");
    }
    SceneDocument roundTrip(const SceneDocument& doc)
    {
        saveSceneDocument(doc, dir.file("saved.json"));
        return loadSceneDocument(dir.file("saved.json"), kMaterials);
    }
    lumis::test::TempDir dir{"lumis_light_positions_"};
};

TEST_F(LightPositionsFile, ADistanceAndThePanoramaPositionAreReadAndWrittenBack)
{
    const SceneDocument doc =
        loadSceneDocument(document(std::string(R"(, "panorama_position": [0.3, 0.5, 0.15], "estimate": )") + kPinnedLamp), kMaterials);
    const SceneSettings& s = doc.settings();
    ASSERT_TRUE(s.panorama_position);
    EXPECT_EQ(*s.panorama_position, glm::dvec3(0.3, 0.5, 0.15));
    EXPECT_EQ(panoramaPositionOf(s), glm::dvec3(0.3, 0.5, 0.15));
    ASSERT_EQ(s.estimate.light_pins.size(), 2u);
    EXPECT_EQ(s.estimate.light_pins[0].distance_m, 1.8228);
    EXPECT_FALSE(s.estimate.light_pins[1].distance_m); // absent: a direction only

    const std::string json = sceneDocumentJson(doc, dir.path().string());
    EXPECT_TRUE(contains(json, "\"distance_m\": 1.8228")) << json;
    EXPECT_TRUE(contains(json, "\"panorama_position\"")) << json;
    const SceneDocument again = roundTrip(doc);
    EXPECT_TRUE(again.settings() == doc.settings());
    EXPECT_EQ(sceneDocumentJson(again, dir.path().string()), json);
}

TEST_F(LightPositionsFile, AbsentFieldsStayAbsentOnSave)
{
    const SceneDocument doc = loadSceneDocument(document(R"(, "estimate": {"light_pins": [{"match": [10, 20]}]})"), kMaterials);
    EXPECT_FALSE(doc.settings().panorama_position);
    EXPECT_EQ(panoramaPositionOf(doc.settings()), kDefaultPanoramaPosition);
    ASSERT_EQ(doc.settings().estimate.light_pins.size(), 1u);
    EXPECT_FALSE(doc.settings().estimate.light_pins[0].distance_m);
    const std::string json = sceneDocumentJson(doc);
    EXPECT_FALSE(contains(json, "distance_m")) << json;
    EXPECT_FALSE(contains(json, "panorama_position")) << json;
    EXPECT_FALSE(roundTrip(doc).settings().estimate.light_pins[0].distance_m);
}

TEST_F(LightPositionsFile, BadValuesAreRefusedNamingTheirPath)
{
    const auto expectError = [&](const std::string& settings, const std::string& want) {
        const std::string error = errorOf([&] { loadSceneDocument(document(settings), kMaterials); });
        EXPECT_TRUE(contains(error, "scene.json: $.settings." + want)) << error;
    };
    expectError(R"(, "estimate": {"light_pins": [{"match": [0, 10], "distance_m": -2}]})",
                "estimate.light_pins[0].distance_m: expected metres in (0, 1000], not -2");
    expectError(R"(, "estimate": {"light_pins": [{"match": [0, 10], "distance_m": 0}]})",
                "estimate.light_pins[0].distance_m: expected metres in (0, 1000], not 0");
    expectError(R"(, "estimate": {"light_pins": [{"match": [0, 10]}, {"match": [0, 10], "distance_m": 1001}]})",
                "estimate.light_pins[1].distance_m: expected metres in (0, 1000], not 1001");
    expectError(R"(, "estimate": {"light_pins": [{"match": [0, 10], "distance_m": "far"}]})",
                "estimate.light_pins[0].distance_m: expected a number");
    expectError(R"(, "estimate": {"light_pins": [{"match": [0, 10], "distance": 2}]})",
                "estimate.light_pins[0].distance: unknown key 'distance' (did you mean 'distance_m'?)");
    expectError(R"(, "panorama_position": [0.3, 0.5])", "panorama_position");
    expectError(R"(, "panorama_position": [0, 0, "up"])", "panorama_position");
}

TEST_F(LightPositionsFile, ASetSettingsWithABadDistanceIsRefusedAndUndoRestoresThePin)
{
    SceneDocument doc = loadSceneDocument(document(""), kMaterials);
    CommandStack commands{doc};
    SceneSettings settings = doc.settings();
    LightPin pin;
    pin.match_azimuth_deg = pin.azimuth_deg = 98.0;
    pin.match_elevation_deg = pin.elevation_deg = 39.0;
    pin.distance_m = 1.82;
    settings.estimate.light_pins = {pin};
    settings.panorama_position = glm::dvec3(0.3, 0.5, 0.15);
    commands.execute(std::make_unique<SetSettings>(settings));
    EXPECT_EQ(doc.settings().estimate.light_pins[0].distance_m, 1.82);

    settings.estimate.light_pins[0].distance_m = -2.0;
    const std::string error = errorOf([&] { commands.execute(std::make_unique<SetSettings>(settings)); });
    EXPECT_TRUE(contains(error, "settings.estimate.light_pins[0].distance_m: expected metres in (0, 1000], not -2")) << error;
    EXPECT_EQ(doc.settings().estimate.light_pins[0].distance_m, 1.82); // refused: nothing changed
    commands.undo();
    EXPECT_TRUE(doc.settings().estimate.light_pins.empty());
    EXPECT_FALSE(doc.settings().panorama_position);
}

TEST_F(LightPositionsFile, AnArSceneFileCarriesPinsAndThePanoramaPosition)
{
    const std::string file = arScene(std::string(R"(, "panorama_position": [0.3, 0.5, 0.15], "estimate": )") + kPinnedLamp);
    const SceneDocument doc = loadSceneDocument(file, kMaterials);
    ASSERT_TRUE(doc.settings().panorama_position);
    EXPECT_EQ(*doc.settings().panorama_position, glm::dvec3(0.3, 0.5, 0.15));
    EXPECT_EQ(doc.settings().estimate.light_pins.at(0).distance_m, 1.8228);

    // Through the flat ArScene and back into a document (what a still frame of an ArScene draws).
    const ArScene scene = loadArScene(file, kMaterials);
    EXPECT_EQ(scene.panorama_position, doc.settings().panorama_position);
    EXPECT_EQ(scene.estimate, doc.settings().estimate);
    const SceneDocument drawn = sceneDocumentOf(scene);
    EXPECT_EQ(drawn.settings().panorama_position, doc.settings().panorama_position);
    EXPECT_EQ(drawn.settings().estimate, doc.settings().estimate);

    const std::string error = errorOf([&] {
        loadSceneDocument(arScene(R"(, "estimate": {"light_pins": [{"match": [0, 10], "distance_m": -2}]})"), kMaterials);
    });
    EXPECT_TRUE(contains(error, "ar.json: $.estimate.light_pins[0].distance_m: expected metres in (0, 1000], not -2")) << error;
    const std::string unknown = errorOf([&] { loadSceneDocument(arScene(R"(, "panorama_postion": [0, 0, 1])"), kMaterials); });
    EXPECT_TRUE(contains(unknown, "did you mean 'panorama_position'?")) << unknown;
}

} // namespace

// A document with this "catcher" object in its settings (the panorama copied on first use).
std::string catcherScene(lumis::test::TempDir& dir, const std::string& catcher)
{
    if (!fs::exists(dir.file("pano.exr")))
        fs::copy_file(fs::path(LUMIS_DATA_DIR) / "ar/ar_room_warm_lamp_pano.exr", dir.file("pano.exr"));
    std::ofstream(dir.file("scene.json")) << R"({"lumis_scene": 1, "settings": {"panorama": "pano.exr", "catcher": )" << catcher
                                          << R"(}, "nodes": []})";
    return dir.file("scene.json");
}

// settings.catcher.composite: "ratio" (the default, left out on save) or "differential".
TEST(CatcherComposite, TheFormIsReadWrittenBackAndADefaultStaysAbsent)
{
    lumis::test::TempDir dir{"lumis_catcher_composite_"};
    const auto write = [&](const std::string& catcher) { return catcherScene(dir, catcher); };
    const SceneDocument differential = loadSceneDocument(write(R"({"albedo": [0.5, 0.5, 0.5], "composite": "differential"})"), kMaterials);
    EXPECT_EQ(differential.settings().catcher_composite, CompositeForm::Differential);
    const std::string json = sceneDocumentJson(differential, dir.path().string());
    EXPECT_TRUE(contains(json, "\"composite\": \"differential\"")) << json;
    saveSceneDocument(differential, dir.file("saved.json"));
    EXPECT_TRUE(loadSceneDocument(dir.file("saved.json"), kMaterials).settings() == differential.settings());

    const SceneDocument ratio = loadSceneDocument(write(R"({"composite": "ratio"})"), kMaterials);
    EXPECT_EQ(ratio.settings().catcher_composite, CompositeForm::Ratio);
    EXPECT_FALSE(contains(sceneDocumentJson(ratio), "composite"));
    EXPECT_EQ(loadSceneDocument(write(R"({"z": 0})"), kMaterials).settings().catcher_composite, CompositeForm::Ratio);

    for (const char* bad : {R"({"composite": "multiply"})", R"({"composite": 1})"}) {
        const std::string error = errorOf([&] { loadSceneDocument(write(bad), kMaterials); });
        EXPECT_TRUE(contains(error, "$.settings.catcher.composite: expected \"ratio\" or \"differential\", not ")) << error;
    }
}

TEST(CatcherComposite, TheArSampleCompositesDifferentially)
{
    const ArScene scene = loadArScene(std::string(LUMIS_SOURCE_DIR) + "/samples/ar_room/scene.json", kMaterials);
    EXPECT_EQ(scene.catcher_composite, CompositeForm::Differential);
    EXPECT_EQ(sceneDocumentOf(scene).settings().catcher_composite, CompositeForm::Differential);
}

// settings.catcher.shadow_lights: how many lights cast shadows, 0 to 4 (default 2, left out).
TEST(CatcherShadowLights, TheCountIsReadWrittenBackAndCheckedByPath)
{
    lumis::test::TempDir dir{"lumis_catcher_shadow_lights_"};
    const auto write = [&](const std::string& catcher) { return catcherScene(dir, catcher); };
    const SceneDocument three = loadSceneDocument(write(R"({"shadow_lights": 3})"), kMaterials);
    EXPECT_EQ(three.settings().catcher_shadow_lights, 3);
    EXPECT_TRUE(contains(sceneDocumentJson(three), "\"shadow_lights\": 3"));
    EXPECT_EQ(loadSceneDocument(write("{}"), kMaterials).settings().catcher_shadow_lights, kDefaultShadowLights);
    EXPECT_FALSE(contains(sceneDocumentJson(loadSceneDocument(write("{}"), kMaterials)), "shadow_lights"));
    for (const char* bad : {R"({"shadow_lights": 5})", R"({"shadow_lights": -1})", R"({"shadow_lights": 1.5})"}) {
        const std::string error = errorOf([&] { loadSceneDocument(write(bad), kMaterials); });
        EXPECT_TRUE(contains(error, "$.settings.catcher.shadow_lights: expected a whole number of lights 0 to 4")) << error;
    }
    SceneDocument doc = loadSceneDocument(write("{}"), kMaterials);
    CommandStack commands{doc};
    SceneSettings settings = doc.settings();
    settings.catcher_shadow_lights = 9;
    const std::string error = errorOf([&] { commands.execute(std::make_unique<SetSettings>(settings)); });
    EXPECT_TRUE(contains(error, "catcher.shadow_lights: must be 0 to 4 lights, not 9")) << error;
}
