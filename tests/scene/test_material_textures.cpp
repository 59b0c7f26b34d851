// Texture slots (docs/materials.md, "Texture slots"): the schema's "textures" list is read and
// checked like parameters; the library's materials have the slots their shaders read; slot images
// are read by lumis' image reader into textures of the right colour space, cached by file; the
// scene view binds a node's images over its model's own, switches the slot's define on, and
// reports a file it cannot read naming the node, the slot and the file.
#include <lumis/core/error.hpp>
#include <lumis/scene/document/commands.hpp>
#include <lumis/scene/document/document_file.hpp>
#include <lumis/scene/materials/detail/material_textures.hpp>
#include <lumis/scene/materials/material_definition.hpp>
#include <lumis/scene/materials/material_program.hpp>
#include <lumis/scene/materials/shader_interface.hpp>
#include <lumis/scene/view/scene_view.hpp>
#include "support/error_text.hpp"
#include "support/temp_dir.hpp"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <osg/MatrixTransform>
#include <osg/Program>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

namespace {

using lumis::test::errorOf;

const std::string kMaterials = std::string(LUMIS_SOURCE_DIR) + "/materials";
const std::string kSphere = std::string(LUMIS_DATA_DIR) + "/models/sphere.glb";

std::string write(const std::filesystem::path& path, const std::string& text)
{
    std::ofstream(path) << text;
    return path.string();
}

// A 3x2 RGB image (top row first) with these bytes, written as PNG.
const unsigned char kTexels[2][3][3] = {{{0, 64, 128}, {255, 10, 200}, {1, 2, 3}},
                                        {{128, 128, 255}, {90, 180, 30}, {250, 251, 252}}};

std::string writeTestPng(const std::string& path)
{
    cv::Mat bgr(2, 3, CV_8UC3);
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 3; ++x)
            bgr.at<cv::Vec3b>(y, x) = cv::Vec3b(kTexels[y][x][2], kTexels[y][x][1], kTexels[y][x][0]);
    EXPECT_TRUE(cv::imwrite(path, bgr));
    return path;
}

TEST(MaterialTextureSlots, EveryNormalMappedMaterialHasANormalSlotAndAlbedoMaterialsABaseColourSlot)
{
    const auto library = lumis::loadMaterialLibrary(kMaterials);
    int normal_slots = 0, base_color_slots = 0;
    for (const auto& [name, m] : library) {
        const bool normal_mapped = std::find(m.defines.begin(), m.defines.end(), "NORMAL_MAP") != m.defines.end();
        const lumis::MaterialTextureSlot* normal = m.findTexture("normal");
        ASSERT_EQ(normal != nullptr, normal_mapped) << name;
        if (normal) {
            EXPECT_EQ(normal->sampler, lumis::kNormalMapSampler);
            EXPECT_EQ(normal->unit, lumis::kNormalMapTextureUnit);
            EXPECT_EQ(normal->color_space, lumis::TextureColorSpace::Linear);
            EXPECT_EQ(normal->define, "NORMAL_MAP");
            ++normal_slots;
        }
        if (const lumis::MaterialTextureSlot* base = m.findTexture("base_color")) {
            EXPECT_NE(m.find("albedo"), nullptr) << name << ": a base colour map multiplies the albedo";
            EXPECT_EQ(base->unit, lumis::kBaseColorTextureUnit);
            EXPECT_EQ(base->color_space, lumis::TextureColorSpace::Srgb);
            EXPECT_EQ(base->define, "BASE_COLOR_MAP");
            ++base_color_slots;
        }
        // No slot claims a sampler its variant does not read.
        for (const lumis::MaterialTextureSlot& slot : m.textures) {
            EXPECT_FALSE(slot.label.empty());
            const std::set<std::string> variant = slot.define.empty() ? std::set<std::string>{}
                                                                      : std::set<std::string>{slot.define};
            const std::string fragment = lumis::assembleShader(m, lumis::ShaderStage::Fragment, variant).text;
            EXPECT_NE(fragment.find("texture2D(" + slot.sampler), std::string::npos) << name << "." << slot.name;
        }
    }
    EXPECT_EQ(normal_slots, 5);     // all but the shadow catcher
    EXPECT_EQ(base_color_slots, 4); // lambert, blinn_phong, fresnel, anisotropic (refraction has a tint)
}

TEST(MaterialTextureSlots, BadSlotsNameTheFileAndTheKey)
{
    lumis::test::TempDir dir("lumis_slots_");
    write(dir / "s.vert", "void main() {}\n");
    write(dir / "s.frag", "void main() {}\n");
    const auto check = [&](const std::string& textures, const std::string& needle) {
        const std::string file = write(dir / "m.json", R"({"name": "m", "vertex": "s.vert", "fragment": "s.frag", )"
                                                       R"("defines": ["NORMAL_MAP"], "parameters": [], "textures": )" +
                                                           textures + "}");
        const std::string what = errorOf([&] { lumis::loadMaterialDefinition(file); });
        EXPECT_NE(what.find(file), std::string::npos) << what;
        EXPECT_NE(what.find(needle), std::string::npos) << what;
    };
    const std::string ok = R"({"name": "normal", "sampler": "u_normal_map", "colour_space": "linear"})";
    check(R"({"normal": 1})", "$.textures: expected an array of texture slots");
    check("[1]", "$.textures[0]: expected an object");
    check(R"([{"sampler": "u_normal_map", "colour_space": "linear"}])", "$.textures[0].name: missing");
    check(R"([{"name": "2x", "sampler": "u_normal_map", "colour_space": "linear"}])", "$.textures[0].name: '2x' is not a slot name");
    check(R"([{"name": "n", "sampler": "u_environment", "colour_space": "linear"}])",
          "$.textures[0].sampler: 'u_environment' is not a material texture sampler (expected u_base_color_map, "
          "u_normal_map, u_metallic_roughness_map)");
    check(R"([{"name": "n", "sampler": "u_normal_map", "colour_space": "gamma"}])",
          "$.textures[0].colour_space: 'gamma' is not a colour space (expected srgb or linear)");
    check(R"([{"name": "n", "sampler": "u_normal_map", "colour_space": "linear", "define": "BUMPS"}])",
          "$.textures[0].define: 'BUMPS' is not one of the material's defines");
    check(R"([{"name": "n", "sampler": "u_normal_map", "colour_space": "linear", "unit": 2}])", "$.textures[0].unit: unknown key");
    check(R"([{"name": "n", "sampler": "u_normal_map", "colour_space": "linear", "label": 3}])",
          "$.textures[0].label: expected a string");
    check("[" + ok + ", " + ok + "]", "$.textures[1].name: duplicate texture slot 'normal'");
    check("[" + ok + R"(, {"name": "bumps", "sampler": "u_normal_map", "colour_space": "linear"}])",
          "$.textures[1].sampler: slot 'normal' already uses u_normal_map");

    // And a good one: the unit comes from the header, label and group have defaults.
    const std::string file = write(dir / "m.json", R"({"name": "m", "vertex": "s.vert", "fragment": "s.frag", )"
                                                   R"("defines": ["NORMAL_MAP"], "parameters": [], "textures": [)" +
                                                       ok + "]}");
    const lumis::MaterialDefinition m = lumis::loadMaterialDefinition(file);
    ASSERT_EQ(m.textures.size(), 1u);
    EXPECT_EQ(m.textures[0].unit, lumis::kNormalMapTextureUnit);
    EXPECT_EQ(m.textures[0].label, "normal");
    EXPECT_EQ(m.textures[0].group, "Textures");
    EXPECT_TRUE(m.textures[0].define.empty());
}

TEST(MaterialTextureSlots, SceneTexturesAreCheckedAgainstTheSlotsAndSwitchTheirDefines)
{
    const auto library = lumis::loadMaterialLibrary(kMaterials);
    const lumis::MaterialDefinition& lambert = library.at("lambert");
    EXPECT_EQ(lumis::checkTextureSlots(lambert, {{"normal", "n.png"}, {"base_color", "c.png"}}, "$.nodes[0].material.textures"),
              (std::set<std::string>{"BASE_COLOR_MAP", "NORMAL_MAP"}));
    const std::string what = errorOf(
        [&] { lumis::checkTextureSlots(lambert, {{"roughness", "r.png"}}, "$.nodes[0].material.textures"); });
    EXPECT_NE(what.find("$.nodes[0].material.textures.roughness: material 'lambert'"), std::string::npos) << what;
    EXPECT_NE(what.find("has no texture slot 'roughness' (it has base_color, normal)"), std::string::npos) << what;
    const std::string none = errorOf(
        [&] { lumis::checkTextureSlots(library.at("shadow_catcher"), {{"normal", "n.png"}}, "t"); });
    EXPECT_NE(none.find("(it has none)"), std::string::npos) << none;
}

TEST(MaterialTextureSlots, ImagesKeepTheirBytesAndColourSpacePicksTheFormat)
{
    lumis::test::TempDir dir("lumis_slots_");
    const std::string png = writeTestPng(dir.file("t.png"));
    for (const auto space : {lumis::TextureColorSpace::Srgb, lumis::TextureColorSpace::Linear}) {
        const osg::ref_ptr<osg::Texture2D> texture = lumis::material_detail::readSlotTexture(png, space);
        const osg::Image* image = texture->getImage();
        ASSERT_NE(image, nullptr);
        ASSERT_EQ(image->s(), 3);
        ASSERT_EQ(image->t(), 2);
        EXPECT_EQ(image->getPixelFormat(), static_cast<GLenum>(GL_RGB));
        // Row 0 is the file's top row (uv (0, 0) is the top-left corner, as in glTF).
        for (int y = 0; y < 2; ++y)
            for (int x = 0; x < 3; ++x)
                for (int c = 0; c < 3; ++c)
                    EXPECT_EQ(image->data(x, y)[c], kTexels[y][x][c]) << x << "," << y << "," << c;
        if (space == lumis::TextureColorSpace::Srgb) {
            EXPECT_EQ(texture->getInternalFormatMode(), osg::Texture::USE_USER_DEFINED_FORMAT);
            EXPECT_EQ(texture->getInternalFormat(), static_cast<GLint>(GL_SRGB8));
        } else {
            EXPECT_NE(texture->getInternalFormatMode(), osg::Texture::USE_USER_DEFINED_FORMAT);
        }
    }
    // A float file is linear data: a linear slot takes its values as they are.
    const std::string exr = dir.file("t.exr");
    cv::Mat half(1, 1, CV_32FC3, cv::Scalar(0.25, 0.5, 1.0)); // BGR
    ASSERT_TRUE(cv::imwrite(exr, half));
    const osg::ref_ptr<osg::Texture2D> linear = lumis::material_detail::readSlotTexture(exr, lumis::TextureColorSpace::Linear);
    EXPECT_EQ(linear->getImage()->data()[0], 255);
    EXPECT_EQ(linear->getImage()->data()[1], 128);
    EXPECT_EQ(linear->getImage()->data()[2], 64);

    const std::string missing = dir.file("missing.png");
    const std::string what = errorOf([&] { lumis::material_detail::readSlotTexture(missing, lumis::TextureColorSpace::Srgb); });
    EXPECT_NE(what.find(missing), std::string::npos) << what;
}

TEST(MaterialTextureSlots, TheCacheReadsAFileOnceAndAgainWhenItChanges)
{
    lumis::test::TempDir dir("lumis_slots_");
    const std::string png = writeTestPng(dir.file("t.png"));
    lumis::material_detail::SlotTextureCache cache;
    int loaded = 0;
    const auto first = cache.get(png, lumis::TextureColorSpace::Srgb, loaded);
    EXPECT_EQ(cache.get(png, lumis::TextureColorSpace::Srgb, loaded), first);
    EXPECT_EQ(loaded, 1);
    cache.get(png, lumis::TextureColorSpace::Linear, loaded); // another format: another texture
    EXPECT_EQ(loaded, 2);
    cv::imwrite(png, cv::Mat(4, 4, CV_8UC3, cv::Scalar(9, 9, 9)));
    std::filesystem::last_write_time(png, std::filesystem::last_write_time(png) + std::chrono::seconds(2));
    const auto changed = cache.get(png, lumis::TextureColorSpace::Srgb, loaded);
    EXPECT_EQ(loaded, 3);
    EXPECT_NE(changed, first);
    EXPECT_EQ(changed->getImage()->s(), 4);
    std::filesystem::remove(png);
    EXPECT_NE(errorOf([&] { cache.get(png, lumis::TextureColorSpace::Srgb, loaded); }).find(png), std::string::npos);
}

// ---- The scene view

lumis::SceneDocument documentWithBall(const std::map<std::string, std::string>& textures, lumis::NodeId& ball)
{
    lumis::SceneDocument document(lumis::loadMaterialLibrary(kMaterials), kMaterials);
    document.setAssetsOutsideFolderAllowed(true);
    lumis::Node node;
    node.name = "ball";
    node.model = lumis::ModelComponent{kSphere};
    node.material = lumis::MaterialComponent{"lambert", {}, {}, textures};
    lumis::AddNode add(node);
    document.apply(add);
    ball = add.id();
    return document;
}

std::string programName(const lumis::SceneView& view, lumis::NodeId id)
{
    const osg::StateSet* state = view.transformOf(id)->getStateSet();
    const auto* program = dynamic_cast<const osg::Program*>(state->getAttribute(osg::StateAttribute::PROGRAM));
    return program ? program->getName() : std::string();
}

const osg::Texture2D* textureOn(const lumis::SceneView& view, lumis::NodeId id, unsigned unit, unsigned* mode = nullptr)
{
    const osg::StateSet* state = view.transformOf(id)->getStateSet();
    const osg::StateSet::RefAttributePair* pair = state->getTextureAttributePair(unit, osg::StateAttribute::TEXTURE);
    if (!pair)
        return nullptr;
    if (mode)
        *mode = pair->second;
    return dynamic_cast<const osg::Texture2D*>(pair->first.get());
}

TEST(MaterialTextureSlots, AMissingFileIsAnErrorNamingTheNodeTheSlotAndTheFile)
{
    lumis::test::TempDir dir("lumis_slots_");
    const std::string missing = dir.file("no_such_image.png");
    lumis::NodeId ball = lumis::kNoNode;
    const lumis::SceneDocument document = documentWithBall({{"base_color", missing}}, ball);
    const std::string what = errorOf([&] { lumis::SceneView::snapshot(document); });
    EXPECT_NE(what.find("node " + std::to_string(ball) + " ('ball') material.textures.base_color: "), std::string::npos) << what;
    EXPECT_NE(what.find(missing), std::string::npos) << what;
}

TEST(MaterialTextureSlots, TheViewBindsAFollowedDocumentsTexturesOverTheModelsAndReportsBrokenOnes)
{
    lumis::test::TempDir dir("lumis_slots_");
    const std::string png = writeTestPng(dir.file("colour.png"));
    write(dir / "broken.png", "not a png at all");
    lumis::NodeId ball = lumis::kNoNode;
    lumis::SceneDocument document = documentWithBall({}, ball);
    lumis::CommandStack stack(document);
    lumis::SceneView view(document);
    EXPECT_EQ(programName(view, ball).find("BASE_COLOR_MAP"), std::string::npos);
    EXPECT_EQ(textureOn(view, ball, lumis::kBaseColorTextureUnit)->getImage()->s(), 1); // the white default

    lumis::MaterialComponent textured = *document.node(ball)->material;
    textured.textures["base_color"] = png;
    stack.execute(std::make_unique<lumis::SetMaterial>(ball, textured));
    EXPECT_TRUE(view.problems().empty());
    EXPECT_NE(programName(view, ball).find("BASE_COLOR_MAP"), std::string::npos) << programName(view, ball);
    unsigned mode = 0;
    const osg::Texture2D* bound = textureOn(view, ball, lumis::kBaseColorTextureUnit, &mode);
    ASSERT_NE(bound, nullptr);
    EXPECT_EQ(bound->getImage()->getFileName(), png);
    EXPECT_TRUE(mode & osg::StateAttribute::OVERRIDE);
    EXPECT_TRUE(mode & osg::StateAttribute::PROTECTED);

    textured.textures["normal"] = (dir / "broken.png").string();
    stack.execute(std::make_unique<lumis::SetMaterial>(ball, textured));
    ASSERT_EQ(view.problems().size(), 1u);
    EXPECT_NE(view.problems()[0].find("node " + std::to_string(ball) + " ('ball') material.textures.normal: "),
              std::string::npos) << view.problems()[0];
    EXPECT_NE(view.problems()[0].find("broken.png"), std::string::npos) << view.problems()[0];
    // The rest of the material is drawn: its program, its base colour.
    EXPECT_NE(programName(view, ball).find("NORMAL_MAP"), std::string::npos);
    EXPECT_EQ(textureOn(view, ball, lumis::kBaseColorTextureUnit)->getImage()->getFileName(), png);
    EXPECT_EQ(textureOn(view, ball, lumis::kNormalMapTextureUnit)->getImage()->s(), 1); // the flat default

    stack.undo();
    stack.undo(); // no textures again
    EXPECT_EQ(programName(view, ball).find("BASE_COLOR_MAP"), std::string::npos);
    EXPECT_EQ(textureOn(view, ball, lumis::kBaseColorTextureUnit)->getImage()->s(), 1);
}

TEST(MaterialTextureSlots, PathsAreRelativeToTheScenesFolder)
{
    lumis::test::TempDir dir("lumis_slots_");
    std::filesystem::create_directories(dir / "textures");
    std::filesystem::copy_file(kSphere, dir / "sphere.glb");
    const std::string png = writeTestPng((dir / "textures" / "colour.png").string());
    // A document of that folder (saved empty, loaded back), given a node with relative paths.
    lumis::saveSceneDocument(lumis::SceneDocument(lumis::loadMaterialLibrary(kMaterials), kMaterials), dir.file("scene.json"));
    lumis::SceneDocument document = lumis::loadSceneDocument(dir.file("scene.json"), kMaterials);
    lumis::Node node;
    node.name = "ball";
    node.model = lumis::ModelComponent{"sphere.glb"};
    node.material = lumis::MaterialComponent{"lambert", {}, {}, {{"base_color", "textures/colour.png"}}};
    lumis::AddNode add(node);
    document.apply(add);
    lumis::saveSceneDocument(document, dir.file("scene.json"));

    const lumis::SceneDocument loaded = lumis::loadSceneDocument(dir.file("scene.json"), kMaterials);
    const lumis::NodeId id = loaded.roots().at(0);
    EXPECT_EQ(loaded.node(id)->material->textures.at("base_color"), "textures/colour.png");
    const auto view = lumis::SceneView::snapshot(loaded);
    const osg::Texture2D* bound = textureOn(*view, id, lumis::kBaseColorTextureUnit);
    ASSERT_NE(bound, nullptr);
    EXPECT_EQ(std::filesystem::weakly_canonical(bound->getImage()->getFileName()), std::filesystem::weakly_canonical(png));
}

} // namespace
