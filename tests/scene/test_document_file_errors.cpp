// Scene document files from outside: every mistake is a lumis::Error naming the file and the
// JSON path. The AR scene files are refused exactly where the AR scene loader refuses them
// (the same keys, limits and asset rules); the versioned format adds ids, parents, components
// and its version; materials are checked against the library when the file is read.
#include <lumis/core/error.hpp>
#include <lumis/scene/ar/ar_scene.hpp>
#include <lumis/scene/document/document_file.hpp>
#include "support/error_text.hpp"
#include "support/temp_dir.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace {

namespace fs = std::filesystem;
using lumis::test::contains;
using lumis::test::errorOf;

const std::string kMaterials = std::string(LUMIS_SOURCE_DIR) + "/materials";
const std::string kCamera =
    R"("camera": {"width": 64, "height": 36, "fx": 50, "fy": 50, "cx": 32, "cy": 18, "R": [[1,0,0],[0,0,-1],[0,1,0]], "t": [0,0,2]})";

class SceneErrors : public ::testing::Test {
protected:
    void SetUp() override
    {
        fs::copy_file(fs::path(LUMIS_DATA_DIR) / "models/sphere.glb", dir / "sphere.glb");
        fs::copy_file(fs::path(LUMIS_DATA_DIR) / "ar/ar_room_warm_lamp_ar_bg.png", dir / "frame.png");
        fs::copy_file(fs::path(LUMIS_DATA_DIR) / "ar/ar_room_warm_lamp_pano.exr", dir / "pano.exr");
        std::ofstream(dir.file("spin.lua")) << "return {}\n";
    }

    static std::string legacy(const std::string& object = R"({"model": "sphere.glb"})", const std::string& extra = "",
                              const std::string& camera = kCamera)
    {
        return "{" + camera + R"(, "frame": "frame.png", "panorama": "pano.exr", "objects": [)" + object + "]" + extra + "}";
    }

    static std::string format1(const std::string& nodes, const std::string& extra = "")
    {
        return R"({"lumis_scene": 1, "settings": {)" + kCamera + R"(, "frame": "frame.png"}, "nodes": [)" + nodes + "]" + extra + "}";
    }

    std::string write(const std::string& text)
    {
        std::ofstream(dir.file("scene.json")) << text;
        return dir.file("scene.json");
    }

    std::string errorFor(const std::string& text, const lumis::SceneDocumentLoadOptions& options = {})
    {
        const std::string file = write(text);
        return errorOf([&] { lumis::loadSceneDocument(file, kMaterials, options); });
    }

    lumis::test::TempDir dir{"lumis_document_"};
};

TEST_F(SceneErrors, ArSceneFilesAreRefusedWhereTheArSceneLoaderRefusesThem)
{
    struct Case {
        std::string text, expected; // what the document's error says after the file name
    };
    const std::string big_camera = R"("camera": {"width": 8192, "height": 8192, "fx": 1, "fy": 1, "cx": 1, "cy": 1, "R": [[1,0,0],[0,1,0],[0,0,1]], "t": [0,0,0]})";
    std::string many;
    for (int k = 0; k <= 256; ++k)
        many += std::string(k ? ", " : "") + R"({"model": "sphere.glb"})";
    const std::vector<Case> cases = {
        {"{", "not valid JSON"},
        {"[]", "$: expected an object"},
        {"{}", "$.camera: missing"},
        {std::string(200000, '[') + std::string(200000, ']'), "nested deeper than 32 levels"},
        {legacy(R"({"model": "sphere.glb", "positon": [0, 0, 1]})"), "$.objects[0].positon: unknown key 'positon' (did you mean 'position'?)"},
        {legacy(R"({"model": "sphere.glb"})", R"(, "panaroma": "pano.exr")"), "$.panaroma: unknown key 'panaroma' (did you mean 'panorama'?)"},
        {legacy(R"({"model": "sphere.glb"})", R"(, "catcher": {"albeod": [1, 1, 1]})"), "did you mean 'albedo'?"},
        {legacy(R"({"model": "sphere.glb"})", R"(, "catcher": 5)"), "$.catcher: expected an object"},
        {legacy(R"({"model": "sphere.glb", "scale": 1e400})"), "not valid JSON"},
        {legacy(R"({"model": "sphere.glb", "scale": -1})"), "$.objects[0].scale: must be positive"},
        {legacy("7"), "$.objects[0]: expected an object"},
        {legacy(R"({"model": "sphere.glb", "material": 3})"), "$.objects[0].material: expected a material name"},
        {legacy(R"({"model": "sphere.glb", "variant": ["SHADOWS", 2]})"), "$.objects[0].variant[1]: expected a switch name"},
        {legacy(R"({"model": "sphere.glb", "parameters": {"albedo": [0.5, "x", 0.5]}})"),
         "$.objects[0].parameters.albedo[1]: expected a number, not string"},
        {legacy(R"({"model": "../../../../etc/passwd"})"), "$.objects[0].model: '../../../../etc/passwd' is outside the scene's folder"},
        {legacy(R"({"model": "sphere.glb"})", R"(, "materials": "/")"), "$.materials: '/' is outside the scene's folder"},
        {legacy(R"({"model": "nope.glb"})"), "$.objects[0].model"},
        {legacy(R"({"model": "sphere.glb"})", "", big_camera), "$.camera: 8192 × 8192 pixels is more than 33554432 (kMaxSceneDocumentCameraPixels)"},
        {legacy(R"({"model": "sphere.glb"})", "", R"("camera": {"width": 64.5, "height": 36, "fx": 1, "fy": 1, "cx": 1, "cy": 1, "R": [[1,0,0],[0,1,0],[0,0,1]], "t": [0,0,0]})"),
         "$.camera.width: expected a whole number of pixels from 1 to 8192"},
        {legacy(R"({"model": "sphere.glb"})", "", R"("camera": {"width": 64, "height": 36, "fx": 1, "fy": 1, "cx": 1, "cy": 1, "R": [[1,0,0],[0,1,0],[0,0,1]], "t": [0,0]})"),
         "$.camera.t: expected [x, y, z]"},
        {legacy(many), "$.objects: 257 objects, more than 256 (kMaxSceneDocumentModels)"},
    };
    for (const Case& c : cases) {
        const std::string file = write(c.text);
        const std::string ours = errorOf([&] { lumis::loadSceneDocument(file, kMaterials); });
        const std::string theirs = errorOf([&] { lumis::loadArScene(file, kMaterials); });
        const std::string head = c.text.substr(0, 100);
        EXPECT_TRUE(contains(ours, file + ": ")) << head << "\n" << ours;
        EXPECT_TRUE(contains(ours, c.expected)) << head << "\n" << ours;
        EXPECT_NE(theirs, "(no lumis::Error)") << head; // refused by both
    }
}

TEST_F(SceneErrors, ArSceneMaterialsAreCheckedWhenTheFileIsRead)
{
    const std::string material = errorFor(legacy(R"({"model": "sphere.glb", "material": "velvet"})"));
    EXPECT_TRUE(contains(material, "$.objects[0].material: no material 'velvet' in " + kMaterials)) << material;
    const std::string range = errorFor(legacy(R"({"model": "sphere.glb", "parameters": {"albedo": [2, 0, 0]}})"));
    EXPECT_TRUE(contains(range, "$.objects[0].parameters.albedo: 2 is outside [0, 1]")) << range;
    const std::string variant = errorFor(legacy(R"({"model": "sphere.glb", "variant": ["GLOSSY"]})"));
    EXPECT_TRUE(contains(variant, "$.objects[0].variant[0]: material 'lambert'")) << variant;
}

TEST_F(SceneErrors, SpecialFilesAndFoldersAreRefused)
{
    EXPECT_TRUE(contains(errorOf([&] { lumis::loadSceneDocument(dir.path().string(), kMaterials); }), "is a directory"));
    EXPECT_TRUE(contains(errorOf([&] { lumis::loadSceneDocument("/dev/zero", kMaterials); }), "not a regular file"));
    lumis::SceneDocumentLoadOptions trusting;
    trusting.allow_assets_outside_scene_folder = true;
    const std::string device = errorFor(legacy(R"({"model": "/dev/zero"})"), trusting);
    EXPECT_TRUE(contains(device, "$.objects[0].model")) << device;
    EXPECT_TRUE(contains(device, "not a regular file")) << device;
    EXPECT_NO_THROW(lumis::loadSceneDocument(write(legacy(R"({"model": ")" + dir.file("sphere.glb") + R"("})")), kMaterials, trusting));
}

TEST_F(SceneErrors, ANewerFormatIsAClearError)
{
    const std::string e = errorFor(R"({"lumis_scene": 2, "settings": {}, "nodes": []})");
    EXPECT_TRUE(contains(e, "$.lumis_scene: format 2 was written by a newer lumis; this version reads format 1")) << e;
    EXPECT_TRUE(contains(errorFor(R"({"lumis_scene": "1"})"), "$.lumis_scene: expected a number, not string"));
    EXPECT_TRUE(contains(errorFor(R"({"lumis_scene": 0})"), "$.lumis_scene: expected a whole number from 1"));
    EXPECT_TRUE(contains(errorFor(R"({"lumis_scene": 1, "settings": {}})"), "$.nodes: missing"));
    EXPECT_NO_THROW(lumis::loadSceneDocument(write(R"({"lumis_scene": 1, "settings": {}, "nodes": []})"), kMaterials));
}

TEST_F(SceneErrors, MisspeltKeysAreRefusedWhereUnknownOnesWouldBeKept)
{
    const std::string node = errorFor(format1(R"({"id": 1, "trasform": {}})"));
    EXPECT_TRUE(contains(node, "$.nodes[0].trasform: unknown key 'trasform' (did you mean 'transform'?)")) << node;
    const std::string top = errorFor(format1(R"({"id": 1})", R"(, "next_ide": 4)"));
    EXPECT_TRUE(contains(top, "$.next_ide: unknown key 'next_ide' (did you mean 'next_id'?)")) << top;
    const std::string settings = errorFor(R"({"lumis_scene": 1, "settings": {"fram": "frame.png"}, "nodes": []})");
    EXPECT_TRUE(contains(settings, "$.settings.fram: unknown key 'fram' (did you mean 'frame'?)")) << settings;
    // Inside a known component nothing is kept: every key must be known.
    const std::string inside = errorFor(format1(R"({"id": 1, "transform": {"position": [0, 0, 0], "pivot": [0, 0, 0]}})"));
    EXPECT_TRUE(contains(inside, "$.nodes[0].transform.pivot: unknown key 'pivot'; known keys: position, rotation_deg, scale")) << inside;
    const std::string light = errorFor(format1(R"({"id": 1, "light": {"kind": "point", "color": [1, 1, 1]}})"));
    EXPECT_TRUE(contains(light, "$.nodes[0].light.color: unknown key 'color' (did you mean 'colour'?)")) << light;
}

TEST_F(SceneErrors, IdsParentsAndTheTreeAreChecked)
{
    EXPECT_TRUE(contains(errorFor(format1(R"({"name": "a"})")), "$.nodes[0].id: missing"));
    EXPECT_TRUE(contains(errorFor(format1(R"({"id": 0})")), "$.nodes[0].id: expected a whole number from 1"));
    EXPECT_TRUE(contains(errorFor(format1(R"({"id": 1.5})")), "$.nodes[0].id: expected a whole number"));
    EXPECT_TRUE(contains(errorFor(format1(R"({"id": 2}, {"id": 2})")), "$.nodes[1].id: id 2 is also the id of $.nodes[0]"));
    EXPECT_TRUE(contains(errorFor(format1(R"({"id": 2, "parent": 7})")), "$.nodes[0].parent: no node has id 7"));
    const std::string cycle = errorFor(format1(R"({"id": 1}, {"id": 2, "parent": 3}, {"id": 3, "parent": 2})"));
    EXPECT_TRUE(contains(cycle, "$.nodes[1].parent: node 2 is its own ancestor (the parents form a cycle)")) << cycle;
    EXPECT_TRUE(contains(errorFor(format1(R"({"id": 1, "parent": 1})")), "is its own ancestor"));
    EXPECT_EQ(lumis::loadSceneDocument(write(format1(R"({"id": 3.0})")), kMaterials).nextId(), 4u); // 3.0 is id 3
    EXPECT_TRUE(contains(errorFor(format1(R"({"id": 5})", R"(, "next_id": 5)")),
                         "$.next_id: 5 is not above every node's id (the largest is 5)"));
    const std::string ref = errorFor(format1(R"({"id": 1, "script": {"path": "spin.lua", "properties": {"target": {"node": 9}}}})"));
    EXPECT_TRUE(contains(ref, "$.nodes[0].script.properties.target: refers to node 9, an id the document never had")) << ref;

    std::string chain;
    for (int k = 1; k <= lumis::kMaxSceneDocumentTreeDepth + 1; ++k)
        chain += (k > 1 ? ", " : "") + std::string(R"({"id": )") + std::to_string(k) + (k > 1 ? R"(, "parent": )" + std::to_string(k - 1) : "") + "}";
    EXPECT_TRUE(contains(errorFor(format1(chain)), "$.nodes[64]: the tree is more than 64 levels deep (kMaxSceneDocumentTreeDepth)"));
    std::string models;
    for (int k = 1; k <= lumis::kMaxSceneDocumentModels + 1; ++k)
        models += (k > 1 ? ", " : "") + std::string(R"({"id": )") + std::to_string(k) + R"(, "model": {"path": "sphere.glb"}})";
    EXPECT_TRUE(contains(errorFor(format1(models)), "$.nodes[256].model: 257 nodes with a model, more than 256 (kMaxSceneDocumentModels)"));
    std::string nodes;
    for (int k = 1; k <= lumis::kMaxSceneDocumentNodes + 1; ++k)
        nodes += (k > 1 ? ", " : "") + std::string(R"({"id": )") + std::to_string(k) + "}";
    EXPECT_TRUE(contains(errorFor(format1(nodes)), "$.nodes: 4097 nodes, more than 4096 (kMaxSceneDocumentNodes)"));
}

TEST_F(SceneErrors, ComponentValuesAreChecked)
{
    const auto node = [&](const std::string& body) { return errorFor(format1(R"({"id": 1, )" + body + "}")); };
    EXPECT_TRUE(contains(node(R"("transform": {"scale": [1, 0, 1]})"), "$.nodes[0].transform.scale[1]: must be positive, not 0"));
    EXPECT_TRUE(contains(node(R"("model": {"path": "../sphere.glb"})"), "$.nodes[0].model.path: '../sphere.glb' is outside the scene's folder"));
    EXPECT_TRUE(contains(node(R"("model": {"path": "missing.glb"})"), "$.nodes[0].model.path"));
    EXPECT_TRUE(contains(node(R"("material": {"name": "lambert", "parameters": {"exposure": 100}})"),
                         "$.nodes[0].material.parameters.exposure: 100 is outside [0, 64]"));
    EXPECT_TRUE(contains(node(R"("material": {"name": "lambert", "variant": ["IBL_FRESNEL", "IBL_REFRACTION"]})"),
                         "$.nodes[0].material.variant: material 'lambert' takes at most one of its exclusive switches"));
    EXPECT_TRUE(contains(node(R"("material": {"variant": []})"), "$.nodes[0].material.name: missing"));
    EXPECT_TRUE(contains(node(R"("script": {"path": "nope.lua"})"), "$.nodes[0].script.path"));
    EXPECT_TRUE(contains(node(R"("script": {"path": "spin.lua", "properties": {"speed": "fast"}})"),
                         "$.nodes[0].script.properties.speed: expected a number, true/false, {\"colour\": [r, g, b]} or {\"node\": id}"));
    EXPECT_TRUE(contains(node(R"("script": {"path": "spin.lua", "properties": {"2x": 1}})"), "'2x' is not a property name"));
    EXPECT_TRUE(contains(node(R"("light": {"kind": "area"})"), "$.nodes[0].light.kind: expected directional, point or spot, not 'area'"));
    EXPECT_TRUE(contains(node(R"("light": {"kind": "point", "range": 0})"), "$.nodes[0].light.range: must be positive, not 0"));
    EXPECT_TRUE(contains(node(R"("light": {"kind": "point", "intensity": -2})"), "$.nodes[0].light.intensity: must not be negative"));
    EXPECT_TRUE(contains(node(R"("visible": 1)"), "$.nodes[0].visible: expected true or false, not number"));
    EXPECT_TRUE(contains(node(R"("name": "\udcff")"), "not valid JSON")); // a lone surrogate
    const std::string estimate = errorFor(R"({"lumis_scene": 1, "settings": {"estimate": {"detection_width": 8}}, "nodes": []})");
    EXPECT_TRUE(contains(estimate, "$.settings.estimate.detection_width: expected 0 (the default) or 16 to 8192 pixels, not 8")) << estimate;
    const std::string catcher = errorFor(R"({"lumis_scene": 1, "settings": {"catcher": {"size": 0}}, "nodes": []})");
    EXPECT_TRUE(contains(catcher, "$.settings.catcher.size: must be positive, not 0")) << catcher;
}

} // namespace
