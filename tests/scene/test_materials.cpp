// The material library: definitions and their schema, errors that name the file and the JSON
// path, shader assembly, and every variant of every material compiling on the headless context.
#include <lumis/core/error.hpp>
#include <lumis/scene/materials/material_definition.hpp>
#include <lumis/scene/materials/material_program.hpp>
#include <lumis/scene/render/detail/headless_context.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace {

const std::string kMaterials = std::string(LUMIS_SOURCE_DIR) + "/materials";

std::string errorOf(const std::function<void()>& f)
{
    try {
        f();
    } catch (const lumis::Error& e) {
        return e.what();
    }
    return "";
}

struct TempDir {
    std::filesystem::path path = std::filesystem::temp_directory_path() /
                                 ("lumis_materials_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
                                  "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    TempDir() { std::filesystem::create_directories(path); }
    ~TempDir() { std::filesystem::remove_all(path); }
    std::string write(const std::string& name, const std::string& text) const
    {
        std::ofstream(path / name) << text;
        return (path / name).string();
    }
};

TEST(MaterialLibrary, TheSixRequiredMaterialsLoadWithTheirSchemas)
{
    const auto library = lumis::loadMaterialLibrary(kMaterials);
    for (const char* name : {"lambert", "blinn_phong", "fresnel", "refraction", "anisotropic", "shadow_catcher"}) {
        ASSERT_TRUE(library.count(name)) << name;
        const lumis::MaterialDefinition& m = library.at(name);
        EXPECT_FALSE(m.parameters.empty()) << name;
        for (const lumis::MaterialParameter& p : m.parameters) {
            EXPECT_FALSE(p.label.empty()) << name << "." << p.name;
            EXPECT_FALSE(p.group.empty()) << name << "." << p.name;
        }
    }
    EXPECT_NE(library.at("refraction").find("ior"), nullptr);
    EXPECT_NE(library.at("anisotropic").find("nu"), nullptr);
    EXPECT_NE(library.at("anisotropic").find("nv"), nullptr);
    EXPECT_NE(library.at("blinn_phong").find("shininess"), nullptr);
}

TEST(MaterialLibrary, BadDefinitionsNameTheFileAndThePath)
{
    TempDir dir;
    dir.write("s.vert", "void main() {}\n");
    dir.write("s.frag", "void main() {}\n");
    const auto check = [&](const std::string& json, const std::string& needle) {
        const std::string file = dir.write("m.json", json);
        const std::string what = errorOf([&] { lumis::loadMaterialDefinition(file); });
        EXPECT_NE(what.find(file), std::string::npos) << what;
        EXPECT_NE(what.find(needle), std::string::npos) << what;
    };
    const std::string head = R"({"name": "m", "vertex": "s.vert", "fragment": "s.frag", )";
    check(head + R"("parameters": [{"name": "k", "type": "float", "default": 900, "range": [1, 512]}]})",
          "$.parameters[0].default: 900 is outside [1, 512]");
    check(head + R"("parameters": [{"name": "k", "type": "float", "default": 1, "range": [1, 5], "colour": 1}]})",
          "$.parameters[0].colour: unknown key");
    check(head + R"("parameters": [{"name": "k", "type": "matrix", "default": 1, "range": [0, 1]}]})", "unknown type 'matrix'");
    check(head + R"("parameters": [{"name": "c", "type": "color", "default": [1, 2], "range": [0, 1]}]})",
          "expected an array of 3 numbers");
    check(R"({"name": "m", "vertex": "missing.vert", "fragment": "s.frag", "parameters": []})", "does not exist");
    check(head + R"("parameters": [)", "not valid JSON");
    check(head + R"("inputs": ["lights", "sunshine"], "parameters": []})", "$.inputs[1]: unknown input");
    check(head + R"("defines": ["A"], "define_inputs": {"B": ["lights"]}, "parameters": []})",
          "$.define_inputs.B: not one of the material's defines");
}

// What a variant reads decides what the frame pipeline computes (docs/live.md).
TEST(MaterialLibrary, InputsFollowTheVariantAndLocalIblRedirectsTheEnvironment)
{
    const auto library = lumis::loadMaterialLibrary(kMaterials);
    using Set = std::set<std::string>;
    EXPECT_EQ(lumis::materialInputs(library.at("lambert"), {}), (Set{"lights", "ambient_sh"}));
    EXPECT_EQ(lumis::materialInputs(library.at("lambert"), {"IBL_LOCAL"}), (Set{"lights", "ambient_sh"})); // nothing to redirect
    EXPECT_EQ(lumis::materialInputs(library.at("blinn_phong"), {"IBL_REFLECTION"}), (Set{"lights", "ambient_sh", "glossy_environment"}));
    EXPECT_EQ(lumis::materialInputs(library.at("blinn_phong"), {"IBL_REFLECTION", "IBL_LOCAL"}),
              (Set{"lights", "ambient_sh", "local_sample"}));
    EXPECT_EQ(lumis::materialInputs(library.at("fresnel"), {}), (Set{"lights", "ambient_sh", "glossy_environment"}));
    EXPECT_EQ(lumis::materialInputs(library.at("refraction"), {}), (Set{"environment"}));
    EXPECT_EQ(lumis::materialInputs(library.at("refraction"), {"SHADOWS"}), (Set{"environment", "lights"}));
    EXPECT_EQ(lumis::materialInputs(library.at("shadow_catcher"), {"SHADOWS"}), (Set{"lights"}));
    for (const auto& [name, material] : library)
        for (const std::string& input : material.inputs)
            EXPECT_TRUE(lumis::kMaterialInputs.count(input)) << name << ": " << input;
}

TEST(MaterialLibrary, SceneValuesAreCheckedAgainstTheSchema)
{
    const auto library = lumis::loadMaterialLibrary(kMaterials);
    const lumis::MaterialDefinition& bp = library.at("blinn_phong");
    const auto resolved = lumis::resolveParameters(bp, {{"shininess", {128.0}}}, "scene.json: objects[0].parameters");
    EXPECT_EQ(resolved.at("shininess").value.x, 128.0);
    EXPECT_EQ(resolved.at("albedo").value, bp.find("albedo")->default_value.value); // default kept
    const auto what = [&](const std::map<std::string, std::vector<double>>& values) {
        return errorOf([&] { lumis::resolveParameters(bp, values, "scene.json: objects[0].parameters"); });
    };
    EXPECT_NE(what({{"shine", {1.0}}}).find("has no parameter 'shine'"), std::string::npos);
    EXPECT_NE(what({{"shine", {1.0}}}).find("objects[0].parameters.shine"), std::string::npos);
    EXPECT_NE(what({{"shininess", {1e6}}}).find("outside [1, 4096]"), std::string::npos);
    EXPECT_NE(what({{"albedo", {0.5}}}).find("takes 3 number(s), got 1"), std::string::npos);
}

TEST(MaterialPrograms, IncludesExpandAndCompileErrorsNameTheFileAndLine)
{
    TempDir dir;
    dir.write("inc.glsl", "float helper() { return 1.0; }\n");
    dir.write("s.vert", "#include \"inc.glsl\"\nvoid main() { gl_Position = vec4(helper()); }\n");
    dir.write("s.frag", "void main() {\n  gl_FragColor = vec4(1.0);\n}\n");
    const std::string file = dir.write(
        "m.json", R"({"name": "m", "vertex": "s.vert", "fragment": "s.frag", "defines": ["A"], "parameters": []})");
    const lumis::MaterialDefinition m = lumis::loadMaterialDefinition(file);
    const lumis::ShaderSource vs = lumis::assembleShader(m, lumis::ShaderStage::Vertex, {"A"});
    EXPECT_NE(vs.text.find("float helper()"), std::string::npos);
    EXPECT_NE(vs.text.find("#define A 1"), std::string::npos);
    ASSERT_EQ(vs.files.size(), 2u);
    EXPECT_EQ(std::filesystem::path(vs.files[1]).filename(), "inc.glsl");
    // A driver message about source string 1, line 1 is about inc.glsl, line 1.
    EXPECT_EQ(lumis::explainCompileLog(vs, "1:1(7): error: syntax error"), "inc.glsl:1(7): error: syntax error\n");
    EXPECT_NE(errorOf([&] { lumis::assembleShader(m, lumis::ShaderStage::Vertex, {"B"}); }).find("no variant switch 'B'"),
              std::string::npos);

    lumis::HeadlessGlContext context;
    EXPECT_NO_THROW(lumis::checkProgramCompiles(m, {}));
    dir.write("s.frag", "void main() {\n  gl_FragColor = vec4(undefined_thing);\n}\n");
    const std::string what = errorOf([&] { lumis::checkProgramCompiles(m, {}); });
    EXPECT_NE(what.find("material 'm'"), std::string::npos) << what;
    EXPECT_NE(what.find("s.frag:2"), std::string::npos) << what;
}

TEST(MaterialPrograms, EveryVariantOfEveryMaterialCompilesAndLinks)
{
    lumis::HeadlessGlContext context;
    int programs = 0;
    for (const auto& [name, material] : lumis::loadMaterialLibrary(kMaterials)) {
        for (const auto& variant : lumis::allVariants(material)) {
            std::string defines;
            for (const std::string& d : variant)
                defines += d + " ";
            EXPECT_NO_THROW(lumis::checkProgramCompiles(material, variant)) << name << " [" << defines << "]";
            ++programs;
        }
    }
    RecordProperty("programs", programs);
    EXPECT_GE(programs, 5 * 64 + 2);
}

} // namespace
