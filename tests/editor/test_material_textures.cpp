// Texture slots in the material editor's model (material_panel.hpp): a row per slot of the
// schema with the node's image, set / clear as SetMaterial commands (undoable), paths stored
// relative to the scene's folder, and presets that carry the textures relative to the preset.
#include <editor/core/material_panel.hpp>

#include "editor_test_support.hpp"
#include "support/error_text.hpp"

#include <lumis/scene/document/document_file.hpp>

#include <fstream>

namespace lumis::editor {
namespace {

using lumis::test::errorOf;

void touch(const std::filesystem::path& path)
{
    std::filesystem::create_directories(path.parent_path());
    std::ofstream(path) << "an image";
}

// An empty scene saved as `folder`/scene.json, loaded back (its assets resolve against `folder`).
SceneDocument savedScene(const test::ScratchFolder& folder)
{
    saveSceneDocument(test::emptyDocument(), folder.file("scene.json"));
    return loadSceneDocument(folder.file("scene.json"), test::materialsFolder());
}

// A saved scene in the scratch folder with one lambert node.
struct Fixture {
    test::ScratchFolder scratch;
    SceneDocument doc = savedScene(scratch);
    CommandStack stack{doc};
    MaterialEdit edit{stack, doc};
    NodeId ball = kNoNode;
    Fixture()
    {
        Node n;
        n.name = "ball";
        n.material = MaterialComponent{"lambert", {}, {}, {}};
        AddNode add(n);
        doc.apply(add);
        ball = add.id();
    }
    const MaterialComponent& material() const { return *doc.node(ball)->material; }
};

TEST(MaterialTextureSlotsPanel, TheSchemasSlotsAreRowsWithTheNodesImages)
{
    Fixture f;
    auto panel = buildMaterialPanel(f.doc, f.ball);
    ASSERT_TRUE(panel);
    ASSERT_EQ(panel->textures.size(), 2u);
    EXPECT_EQ(panel->textures[0].slot, "base_color");
    EXPECT_EQ(panel->textures[0].label, "Base colour map");
    EXPECT_EQ(panel->textures[0].group, "Textures"); // after every parameter group: the sliders stay where they were
    EXPECT_EQ(panel->textures[0].define, "BASE_COLOR_MAP");
    EXPECT_TRUE(panel->textures[0].srgb);
    EXPECT_TRUE(panel->textures[0].path.empty());
    EXPECT_EQ(panel->textures[1].slot, "normal");
    EXPECT_FALSE(panel->textures[1].srgb);

    touch(f.scratch.path() / "textures" / "wood.png");
    f.edit.setTexture(f.ball, "base_color", f.scratch.file("textures/wood.png"));
    panel = buildMaterialPanel(f.doc, f.ball);
    EXPECT_EQ(panel->textures[0].path, "textures/wood.png"); // relative to the scene's folder
    EXPECT_TRUE(panel->textures[1].path.empty());
}

TEST(MaterialTextureSlotsPanel, SetAndClearAreUndoableSteps)
{
    Fixture f;
    touch(f.scratch.path() / "n.png");
    touch(f.scratch.path() / "c.png");
    const std::size_t steps = f.stack.size();
    f.edit.setTexture(f.ball, "normal", f.scratch.file("n.png"));
    f.edit.setTexture(f.ball, "base_color", f.scratch.file("c.png"));
    EXPECT_EQ(f.material().textures, (std::map<std::string, std::string>{{"base_color", "c.png"}, {"normal", "n.png"}}));
    f.edit.clearTexture(f.ball, "normal");
    EXPECT_EQ(f.material().textures, (std::map<std::string, std::string>{{"base_color", "c.png"}}));
    EXPECT_EQ(f.stack.size(), steps + 3);
    f.edit.clearTexture(f.ball, "normal"); // nothing to clear: no step
    EXPECT_EQ(f.stack.size(), steps + 3);
    f.stack.undo();
    EXPECT_EQ(f.material().textures.at("normal"), "n.png");
    f.stack.undo();
    f.stack.undo();
    EXPECT_TRUE(f.material().textures.empty());
    f.stack.redo();
    EXPECT_EQ(f.material().textures.at("normal"), "n.png");
    // The parameters and variant stay as they were.
    f.edit.setParameter(f.ball, "albedo", {0.1, 0.2, 0.3});
    f.edit.setTexture(f.ball, "base_color", f.scratch.file("c.png"));
    EXPECT_EQ(f.material().parameters.at("albedo"), (std::vector<double>{0.1, 0.2, 0.3}));
}

TEST(MaterialTextureSlotsPanel, BadSlotsAndFilesAreErrorsNamingThem)
{
    Fixture f;
    touch(f.scratch.path() / "n.png");
    EXPECT_NE(errorOf([&] { f.edit.setTexture(f.ball, "roughness", f.scratch.file("n.png")); })
                  .find("'ball': material 'lambert' has no texture slot 'roughness'"),
              std::string::npos);
    const std::string missing = f.scratch.file("missing.png");
    const std::string what = errorOf([&] { f.edit.setTexture(f.ball, "normal", missing); });
    EXPECT_NE(what.find(missing), std::string::npos) << what;
    EXPECT_NE(what.find("no such file"), std::string::npos) << what;
    // Outside the scene's folder: refused unless the document allows it.
    test::ScratchFolder elsewhere_root;
    const std::filesystem::path outside = elsewhere_root.path().parent_path() / ("lumis_outside_" + std::to_string(::getpid()) + ".png");
    touch(outside);
    EXPECT_NE(errorOf([&] { f.edit.setTexture(f.ball, "normal", outside.string()); }).find("outside the scene's folder"),
              std::string::npos);
    f.doc.setAssetsOutsideFolderAllowed(true);
    f.edit.setTexture(f.ball, "normal", outside.string());
    EXPECT_EQ(f.material().textures.at("normal"), outside.lexically_normal().string());
    std::filesystem::remove(outside);
    EXPECT_TRUE(f.material().textures.count("normal"));
}

TEST(MaterialTextureSlotsPanel, SwitchingMaterialDropsTheTextures)
{
    Fixture f;
    touch(f.scratch.path() / "n.png");
    f.edit.setTexture(f.ball, "normal", f.scratch.file("n.png"));
    f.edit.setMaterialName(f.ball, "fresnel");
    EXPECT_TRUE(f.material().textures.empty());
}

TEST(MaterialTextureSlotsPanel, PresetsKeepTexturesRelativeToThePresetFile)
{
    Fixture f;
    touch(f.scratch.path() / "textures" / "wood.png");
    f.edit.setTexture(f.ball, "base_color", f.scratch.file("textures/wood.png"));
    const std::string scene_folder = documentFolder(f.doc);
    EXPECT_EQ(std::filesystem::path(scene_folder), f.scratch.path());

    // Saved into presets/: the path from there to the image.
    std::filesystem::create_directories(f.scratch.path() / "presets");
    const std::string preset = f.scratch.file("presets/wood.preset.json");
    saveMaterialPreset(f.material(), preset, scene_folder);
    const MaterialComponent raw = parseMaterialPreset(
        [&] {
            std::ifstream in(preset);
            return std::string(std::istreambuf_iterator<char>(in), {});
        }(),
        test::materialLibrary(), preset);
    EXPECT_EQ(raw.textures.at("base_color"), "../textures/wood.png");
    // Loaded for the scene: relative to the scene's folder again; for a scene elsewhere, the
    // path from there.
    EXPECT_EQ(loadMaterialPreset(preset, test::materialLibrary(), scene_folder), f.material());
    EXPECT_EQ(loadMaterialPreset(preset, test::materialLibrary(), f.scratch.file("presets")).textures.at("base_color"),
              "../textures/wood.png");
    EXPECT_EQ(loadMaterialPreset(preset, test::materialLibrary(), f.scratch.file("other/deeper")).textures.at("base_color"),
              "../../textures/wood.png");

    // A preset's slots are the schema's.
    const std::string bad = R"({"lumis_material_preset": 1, "material": "lambert", "textures": {"shine": "s.png"}})";
    EXPECT_NE(errorOf([&] { parseMaterialPreset(bad, test::materialLibrary(), "p.json"); })
                  .find("p.json: $.textures.shine: material 'lambert'"),
              std::string::npos);
    const std::string empty = R"({"lumis_material_preset": 1, "material": "lambert", "textures": {"normal": ""}})";
    EXPECT_NE(errorOf([&] { parseMaterialPreset(empty, test::materialLibrary(), "p.json"); }).find("$.textures.normal"),
              std::string::npos);
    // Without textures the preset has no "textures" key (old presets and readers unchanged).
    MaterialComponent plain = f.material();
    plain.textures.clear();
    EXPECT_EQ(materialPresetJson(plain).find("textures"), std::string::npos);
}

} // namespace
} // namespace lumis::editor
