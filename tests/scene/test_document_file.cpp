// Scene document files: every sample scene loads as the AR scene loader reads it, saves in the
// versioned format, and load → save → load → save gives the same bytes; format 1 keeps what it
// does not know; saving is atomic (a failed write leaves the old file byte for byte); save-as
// into another folder rewrites relative asset paths. The errors are in test_document_file_errors.cpp.
#include <lumis/core/error.hpp>
#include <lumis/scene/ar/ar_scene.hpp>
#include <lumis/scene/document/commands.hpp>
#include <lumis/scene/document/document_file.hpp>
#include "support/error_text.hpp"
#include "support/file_size_limit.hpp"
#include "support/temp_dir.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace {

namespace fs = std::filesystem;
using namespace lumis;
using lumis::test::contains;
using lumis::test::errorOf;
using lumis::test::fileBytes;

const std::string kMaterials = std::string(LUMIS_SOURCE_DIR) + "/materials";

std::vector<fs::path> sampleScenes()
{
    std::vector<fs::path> scenes;
    for (const auto& sample : fs::directory_iterator(fs::path(LUMIS_SOURCE_DIR) / "samples"))
        if (sample.is_directory())
            for (const auto& f : fs::directory_iterator(sample.path()))
                if (f.path().extension() == ".json" && f.path().filename().string().rfind("scene", 0) == 0)
                    scenes.push_back(f.path());
    std::sort(scenes.begin(), scenes.end());
    return scenes;
}

std::string canonical(const std::string& path) { return fs::weakly_canonical(path).string(); }

// The document holds what the AR scene loader reads from the same file, field by field.
void expectSameAsArScene(const SceneDocument& doc, const ArScene& scene)
{
    const SceneSettings& s = doc.settings();
    EXPECT_EQ(s.camera.width, scene.camera.width);
    EXPECT_EQ(s.camera.height, scene.camera.height);
    EXPECT_EQ(s.camera.fx, scene.camera.fx);
    EXPECT_EQ(s.camera.fy, scene.camera.fy);
    EXPECT_EQ(s.camera.cx, scene.camera.cx);
    EXPECT_EQ(s.camera.cy, scene.camera.cy);
    EXPECT_EQ(s.camera.rotation, scene.camera.rotation);
    EXPECT_EQ(s.camera.translation, scene.camera.translation);
    EXPECT_EQ(canonical(doc.resolvePath(s.frame)), canonical(scene.frame));
    EXPECT_EQ(canonical(doc.resolvePath(s.panorama)), canonical(scene.panorama));
    EXPECT_EQ(s.catcher_z, scene.catcher_z);
    EXPECT_EQ(s.catcher_size, scene.catcher_size);
    EXPECT_EQ(s.catcher_albedo.rgb, scene.catcher_albedo);
    EXPECT_EQ(canonical(doc.materialsFolder()), canonical(scene.materials));
    ASSERT_EQ(doc.roots().size(), scene.objects.size());
    for (std::size_t k = 0; k < scene.objects.size(); ++k) {
        const SceneObject& o = scene.objects[k];
        const Node& n = *doc.node(doc.roots()[k]);
        SCOPED_TRACE(o.json_path);
        EXPECT_TRUE(n.children.empty());
        ASSERT_TRUE(n.model && n.material);
        EXPECT_EQ(canonical(doc.resolvePath(n.model->path)), canonical(o.model));
        EXPECT_EQ(n.transform.position, o.position);
        EXPECT_EQ(n.transform.rotation_deg, o.rotation_deg);
        EXPECT_EQ(n.transform.scale, glm::dvec3(o.scale));
        EXPECT_EQ(n.material->name, o.material);
        EXPECT_EQ(n.material->parameters, o.parameters);
        EXPECT_EQ(n.material->variant, o.variant);
    }
}

// The sample's folder as a temporary one: its scene files copied, everything else linked, so a
// save beside the scene writes nowhere in the repository.
fs::path copyOfSample(const fs::path& scene, const lumis::test::TempDir& dir)
{
    for (const auto& entry : fs::directory_iterator(scene.parent_path())) {
        const fs::path target = dir / entry.path().filename().string();
        if (entry.path().extension() == ".json")
            fs::copy_file(entry.path(), target);
        else
            fs::create_symlink(fs::canonical(entry.path()), target);
    }
    return dir / scene.filename().string();
}

TEST(DocumentFile, EverySampleSceneRoundTripsByteForByte)
{
    const std::vector<fs::path> scenes = sampleScenes();
    ASSERT_FALSE(scenes.empty());
    for (const fs::path& sample : scenes) {
        SCOPED_TRACE(sample.string());
        lumis::test::TempDir dir("lumis_document_");
        const std::string legacy = copyOfSample(sample, dir).string();
        const SceneDocument first = loadSceneDocument(legacy, kMaterials);
        // An ArScene holds models and materials only: a scene with scripts, lights or a hierarchy
        // (samples/scripted_room) is compared with itself across the round trip alone.
        bool ar_scene_can_hold_it = true;
        first.forEachNode([&](const Node& n) {
            ar_scene_can_hold_it = ar_scene_can_hold_it && !n.script && !n.light && n.parent == kNoNode;
        });
        if (ar_scene_can_hold_it)
            expectSameAsArScene(first, loadArScene(legacy, kMaterials));

        const std::string saved = dir.file("saved.json");
        saveSceneDocument(first, saved);
        const std::string bytes = fileBytes(saved);
        EXPECT_TRUE(contains(bytes, "\"lumis_scene\": 1")) << bytes.substr(0, 200);
        const SceneDocument second = loadSceneDocument(saved, kMaterials);
        EXPECT_TRUE(second.settings() == first.settings());
        ASSERT_EQ(second.nodeCount(), first.nodeCount());
        first.forEachNode([&](const Node& n) { EXPECT_EQ(*second.node(n.id), n) << n.name; });
        EXPECT_EQ(second.nextId(), first.nextId());
        if (ar_scene_can_hold_it)
            expectSameAsArScene(second, loadArScene(legacy, kMaterials));

        saveSceneDocument(second, dir.file("saved_again.json"));
        EXPECT_EQ(fileBytes(dir.file("saved_again.json")), bytes);
    }
}

TEST(DocumentFile, TheArRoomSampleBecomesOneNamedRootNode)
{
    const SceneDocument doc = loadSceneDocument(std::string(LUMIS_SOURCE_DIR) + "/samples/ar_room/scene.json", kMaterials);
    ASSERT_EQ(doc.nodeCount(), 1u);
    const Node* sphere = doc.findByName("sphere");
    ASSERT_NE(sphere, nullptr);
    EXPECT_EQ(sphere->id, 1u);
    EXPECT_EQ(sphere->model->path, "data/models/sphere.glb"); // as written: relative to the scene
    EXPECT_EQ(doc.nextId(), 2u);
    EXPECT_TRUE(contains(doc.settings().description, "path-traced AR room"));
    EXPECT_EQ(doc.settings().frame, "data/ar/ar_room_warm_lamp_ar_bg.png");
}

// A scene folder with a frame, a panorama, a model and a script.
class DocumentFolder : public ::testing::Test {
protected:
    void SetUp() override
    {
        for (const char* asset : {"models/sphere.glb", "ar/ar_room_warm_lamp_ar_bg.png", "ar/ar_room_warm_lamp_pano.exr"})
            fs::copy_file(fs::path(LUMIS_DATA_DIR) / asset, dir / fs::path(asset).filename().string());
        std::ofstream(dir.file("spin.lua")) << "return {}\n";
    }
    std::string write(const std::string& text, const std::string& name = "scene.json")
    {
        std::ofstream(dir.file(name)) << text;
        return dir.file(name);
    }
    lumis::test::TempDir dir{"lumis_document_"};
};

constexpr const char* kCamera =
    R"("camera": {"width": 960, "height": 540, "fx": 800, "fy": 800, "cx": 479.5, "cy": 269.5, "R": [[1,0,0],[0,0,-1],[0,1,0]], "t": [0,0,2]})";

TEST_F(DocumentFolder, EveryKeyOfTheArSceneFilesIsRead)
{
    fs::create_directory(dir / "my_materials");
    fs::copy(kMaterials, dir / "my_materials", fs::copy_options::recursive);
    const std::string file = write(std::string("{") + kCamera + R"(, "description": "every key",
        "frame": "ar_room_warm_lamp_ar_bg.png", "panorama": "ar_room_warm_lamp_pano.exr", "materials": "my_materials",
        "catcher": {"z": -0.25, "albedo": [0.3, 0.4, 0.5]},
        "objects": [
          {"model": "sphere.glb"},
          {"description": "a glossy one", "model": "sphere.glb", "position": [1, 2, 3], "rotation_deg": [10, 20, 30],
           "scale": 0.5, "material": "blinn_phong", "parameters": {"shininess": 64, "albedo": [0.1, 0.2, 0.3]},
           "variant": ["SHADOWS", "IBL_FRESNEL"]}]})");
    const SceneDocument doc = loadSceneDocument(file, kMaterials);
    expectSameAsArScene(doc, loadArScene(file, kMaterials));
    EXPECT_EQ(doc.settings().catcher_size, 8.0); // the default
    EXPECT_EQ(doc.node(2)->description, "a glossy one");
    EXPECT_EQ(doc.materialsFolder(), dir.file("my_materials"));

    // Saved and read back: the same document.
    saveSceneDocument(doc, dir.file("saved.json"));
    const SceneDocument again = loadSceneDocument(dir.file("saved.json"), kMaterials);
    EXPECT_TRUE(again.settings() == doc.settings());
    EXPECT_EQ(*again.node(2), *doc.node(2));
}

// The example of docs/scene_document.md, with its assets renamed to this folder's.
const std::string kFormat1 = std::string(R"({
  "lumis_scene": 1,
  "next_id": 9,
  "settings": {
    "description": "A desk with a lamp that follows the real one",
    )") + kCamera + R"(,
    "frame": "ar_room_warm_lamp_ar_bg.png",
    "panorama": "ar_room_warm_lamp_pano.exr",
    "catcher": {"z": 0.0, "size": 6.0, "albedo": [0.5, 0.5, 0.5]},
    "estimate": {"filter_lights": true, "detection_width": 512, "cube_face_size": 0},
    "editor_camera": {"orbit": [1, 2, 3]}
  },
  "nodes": [
    {"id": 3, "name": "desk", "transform": {"position": [0.3, 0.5, 0.0], "rotation_deg": [0, 0, 0], "scale": [1, 1, 1]}},
    {"id": 5, "name": "lamp", "parent": 3, "visible": true,
     "transform": {"position": [0, 0, 0.8], "rotation_deg": [0, 0, 45], "scale": [0.5, 0.5, 0.5]},
     "model": {"path": "sphere.glb"},
     "material": {"name": "lambert", "variant": ["SHADOWS"], "parameters": {"albedo": [0.6, 0.6, 0.6]}},
     "script": {"path": "spin.lua", "properties": {"speed": 1.5, "on": true, "tint": {"colour": [1, 0.5, 0]},
                                                    "target": {"node": 3}, "gone": {"node": 8}}},
     "light": {"kind": "spot", "colour": [1, 0.9, 0.8], "intensity": 2, "range": 4, "spot_angle_deg": 35, "enabled": false},
     "physics": {"mass": 2}},
    {"id": 4, "name": "shade", "parent": 5}
  ],
  "generator": "a tool of ours"
})";

TEST_F(DocumentFolder, TheVersionedFormatReadsEveryPartAndKeepsUnknownKeys)
{
    const SceneDocument doc = loadSceneDocument(write(kFormat1), kMaterials);
    EXPECT_EQ(doc.nodeCount(), 3u);
    EXPECT_EQ(doc.nextId(), 9u);
    EXPECT_EQ(doc.roots(), std::vector<NodeId>{3});
    EXPECT_EQ(doc.node(3)->children, std::vector<NodeId>{5});
    EXPECT_EQ(doc.node(5)->children, std::vector<NodeId>{4});
    const Node& lamp = *doc.node(5);
    EXPECT_EQ(lamp.transform.scale, glm::dvec3(0.5));
    EXPECT_EQ(lamp.material->variant, std::vector<std::string>{"SHADOWS"});
    const auto& p = lamp.script->properties;
    EXPECT_EQ(std::get<double>(p.at("speed")), 1.5);
    EXPECT_EQ(std::get<bool>(p.at("on")), true);
    EXPECT_EQ(std::get<Colour>(p.at("tint")).rgb, glm::dvec3(1, 0.5, 0));
    EXPECT_EQ(std::get<NodeRef>(p.at("target")).id, 3u);
    EXPECT_EQ(std::get<NodeRef>(p.at("gone")).id, 8u); // a removed node: kept, the script finds it gone
    ASSERT_TRUE(lamp.light);
    EXPECT_EQ(lamp.light->kind, VirtualLightKind::Spot);
    EXPECT_EQ(lamp.light->spot_angle_deg, 35.0);
    EXPECT_FALSE(lamp.light->enabled);
    EXPECT_EQ(doc.settings().estimate.detection_width, 512);
    EXPECT_EQ(lamp.unknown_keys, (UnknownKeys{{"physics", R"({"mass":2})"}}));
    EXPECT_EQ(doc.settings().unknown_keys, (UnknownKeys{{"editor_camera", R"({"orbit":[1,2,3]})"}}));
    EXPECT_EQ(doc.unknownKeys(), (UnknownKeys{{"generator", R"("a tool of ours")"}}));

    // Written back, in sorted keys, nodes depth-first; read again, the same bytes come out.
    const std::string json = sceneDocumentJson(doc);
    EXPECT_TRUE(contains(json, "\"physics\": {\n        \"mass\": 2\n      }")) << json;
    EXPECT_TRUE(contains(json, "\"generator\": \"a tool of ours\"")) << json;
    EXPECT_TRUE(contains(json, "\"editor_camera\"")) << json;
    EXPECT_LT(json.find("\"name\": \"lamp\""), json.find("\"name\": \"shade\""));
    EXPECT_EQ(sceneDocumentJson(loadSceneDocument(write(json, "again.json"), kMaterials)), json);
}

TEST_F(DocumentFolder, ADocumentMadeByCommandsSavesAndLoadsTheSame)
{
    SceneDocument doc(loadMaterialLibrary(kMaterials), kMaterials);
    doc.setFile(dir.file("new.json"));
    CommandStack stack(doc);
    Node ball;
    ball.name = "ball";
    ball.model = ModelComponent{"sphere.glb"};
    ball.material = MaterialComponent{};
    stack.execute(std::make_unique<AddNode>(ball));
    stack.execute(std::make_unique<AddNode>(Node{}, 1));
    stack.execute(std::make_unique<SetParameter>(1, "albedo", std::vector<double>{0.1, 0.7, 0.123456789012345}));
    stack.execute(std::make_unique<AttachScript>(1, ScriptComponent{"spin.lua", {{"rate", 0.1}, {"partner", NodeRef{2}}}}));
    stack.execute(std::make_unique<RemoveNode>(2)); // id 2 stays retired in the saved file
    SceneSettings settings = doc.settings();
    settings.camera = loadSceneDocument(write(kFormat1), kMaterials).settings().camera;
    stack.execute(std::make_unique<SetSettings>(settings));

    saveSceneDocument(doc, dir.file("new.json"));
    const std::string bytes = fileBytes(dir.file("new.json"));
    const SceneDocument loaded = loadSceneDocument(dir.file("new.json"), kMaterials);
    EXPECT_EQ(loaded.nextId(), 3u);
    EXPECT_EQ(*loaded.node(1), *doc.node(1)); // 0.123456789012345 and 0.1 exactly, not rounded
    EXPECT_TRUE(loaded.settings() == doc.settings());
    EXPECT_EQ(sceneDocumentJson(loaded), bytes);
    EXPECT_EQ(sceneDocumentJson(doc), sceneDocumentJson(doc)); // no state in writing

    // A kept key set in code must hold JSON text, or saving says which one and writes nothing.
    Node tagged;
    tagged.unknown_keys["tool"] = "{not json";
    stack.execute(std::make_unique<AddNode>(tagged));
    const std::string e = errorOf([&] { saveSceneDocument(doc, dir.file("new.json")); });
    EXPECT_TRUE(contains(e, "cannot save the kept key 'tool': its value is not JSON text")) << e;
    EXPECT_EQ(fileBytes(dir.file("new.json")), bytes);
}

TEST_F(DocumentFolder, AFailedSaveLeavesTheOldFileByteForByte)
{
    const SceneDocument doc = loadSceneDocument(write(kFormat1), kMaterials);
    const std::string target = dir.file("saved.json");
    saveSceneDocument(doc, target);
    const std::string old_bytes = fileBytes(target);
    ASSERT_GT(old_bytes.size(), 1000u);

    SceneDocument changed = loadSceneDocument(target, kMaterials);
    changed.apply(*std::make_unique<Rename>(5, std::string(2000, 'x'))); // larger than the old file's slack
    {
        // A full disk: no file may grow past 512 bytes while this lives.
        const lumis::test::FileSizeLimit limit(512);
        const std::string e = errorOf([&] { saveSceneDocument(changed, target); });
        EXPECT_TRUE(contains(e, target)) << e;
    }
    EXPECT_EQ(fileBytes(target), old_bytes);
    for (const auto& entry : fs::directory_iterator(dir.path())) // no temporary left behind
        EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();

    // A folder in the way is refused, and stays a folder.
    fs::create_directory(dir / "taken.json");
    EXPECT_TRUE(contains(errorOf([&] { saveSceneDocument(doc, dir.file("taken.json")); }), "taken.json"));
    EXPECT_TRUE(fs::is_directory(dir / "taken.json"));

    saveSceneDocument(changed, target); // with room, the new one replaces it
    EXPECT_EQ(loadSceneDocument(target, kMaterials).node(5)->name, std::string(2000, 'x'));
}

TEST_F(DocumentFolder, SavingIntoAnotherFolderRewritesRelativeAssetPaths)
{
    const SceneDocument doc = loadSceneDocument(write(kFormat1), kMaterials);
    fs::create_directories(dir / "elsewhere" / "deeper");
    const std::string moved = (dir / "elsewhere" / "deeper" / "scene.json").string();
    saveSceneDocument(doc, moved);
    const std::string text = fileBytes(moved);
    EXPECT_TRUE(contains(text, "\"path\": \"../../sphere.glb\"")) << text;
    EXPECT_TRUE(contains(text, "\"frame\": \"../../ar_room_warm_lamp_ar_bg.png\"")) << text;
    // Outside its new folder now: only a trusting load reads it, and finds the same files.
    EXPECT_TRUE(contains(errorOf([&] { loadSceneDocument(moved, kMaterials); }), "is outside the scene's folder"));
    SceneDocumentLoadOptions trusting;
    trusting.allow_assets_outside_scene_folder = true;
    const SceneDocument reread = loadSceneDocument(moved, kMaterials, trusting);
    EXPECT_EQ(canonical(reread.resolvePath(reread.node(5)->model->path)), canonical(dir.file("sphere.glb")));
    EXPECT_EQ(canonical(reread.resolvePath(reread.node(5)->script->path)), canonical(dir.file("spin.lua")));
}

} // namespace
