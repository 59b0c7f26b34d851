// Hostile material definitions and shaders (issue 11): a 50 KB #include line overflowed
// std::regex's stack, defines were pasted into GLSL verbatim, JSON type and range errors came out
// as "unexpected error" without the file, and a shader that did not compile still rendered.
#include <lumis/core/error.hpp>
#include <lumis/scene/materials/material_definition.hpp>
#include <lumis/scene/materials/material_program.hpp>
#include <lumis/scene/render/offscreen_renderer.hpp>
#include "support/error_text.hpp"
#include "support/temp_dir.hpp"

#include <gtest/gtest.h>
#include <osg/Geode>
#include <osg/Shape>
#include <osg/ShapeDrawable>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace {

using lumis::test::contains;
using lumis::test::errorOf;
using lumis::test::TempDir;

constexpr const char* kVertex = "void main() { gl_Position = gl_ModelViewProjectionMatrix * gl_Vertex; }\n";
constexpr const char* kFragment = "void main() { gl_FragColor = vec4(1.0); }\n";

void write(const TempDir& dir, const std::string& name, const std::string& text) { std::ofstream(dir / name) << text; }

// A material "m" in `dir` with the shaders m.vert and m.frag and the given defines JSON.
std::string writeMaterial(const TempDir& dir, const std::string& defines_json = "[]", const std::string& extra = "")
{
    write(dir, "m.json",
          R"({"name": "m", "vertex": "m.vert", "fragment": "m.frag", "defines": )" + defines_json + extra +
              R"(, "parameters": [{"name": "k", "type": "float", "default": 0.5, "range": [0, 1]}]})");
    return dir.file("m.json");
}

// ---------------------------------------------------------------------------------------------
// #include is read by scanning the line, not by a backtracking regex.

TEST(MaterialHostile, FiftyKilobyteIncludeLinesDoNotOverflowTheStack)
{
    TempDir dir;
    write(dir, "m.vert", kVertex);
    write(dir, "inc.glsl", "// included\n");
    // 50 000 leading spaces, then a valid include: expanded.
    write(dir, "m.frag", std::string(50'000, ' ') + "#include \"inc.glsl\"\n" + kFragment);
    const lumis::MaterialDefinition m = lumis::loadMaterialDefinition(writeMaterial(dir));
    const lumis::ShaderSource fs = lumis::assembleShader(m, lumis::ShaderStage::Fragment, {});
    EXPECT_TRUE(contains(fs.text, "// included")) << "the include was not expanded";
    // A 50 000-character include path: a clear "does not exist".
    write(dir, "m.frag", "#include \"" + std::string(50'000, 'a') + "\"\n" + kFragment);
    const std::string message = errorOf([&] { lumis::assembleShader(m, lumis::ShaderStage::Fragment, {}); });
    EXPECT_TRUE(contains(message, "m.frag:1: included file")) << message.substr(0, 200);
    // Lines that only look like includes stay as they are (GLSL will judge them).
    write(dir, "m.frag", "#includes \"inc.glsl\"\n# include\"inc.glsl\"\n#include \"inc.glsl\" x\n" + std::string(kFragment));
    const lumis::ShaderSource kept = lumis::assembleShader(m, lumis::ShaderStage::Fragment, {});
    EXPECT_FALSE(contains(kept.text, "// included"));
}

TEST(MaterialHostile, IncludesNestAtMostTheLimit)
{
    TempDir dir;
    write(dir, "m.vert", kVertex);
    const std::size_t levels = lumis::kMaxShaderIncludeDepth + 5;
    const auto name = [](std::size_t k) { return std::string("i").append(std::to_string(k)).append(".glsl"); };
    for (std::size_t k = 0; k < levels; ++k)
        write(dir, name(k), std::string("#include \"").append(name(k + 1)).append("\"\n"));
    write(dir, name(levels), "\n");
    write(dir, "m.frag", "#include \"i0.glsl\"\n" + std::string(kFragment));
    const lumis::MaterialDefinition m = lumis::loadMaterialDefinition(writeMaterial(dir));
    const std::string message = errorOf([&] { lumis::assembleShader(m, lumis::ShaderStage::Fragment, {}); });
    EXPECT_TRUE(contains(message, "deeper than the limit of " + std::to_string(lumis::kMaxShaderIncludeDepth)))
        << message;
}

TEST(MaterialHostile, ShaderThatIsAFifoIsRefusedWithoutBlocking)
{
    TempDir dir;
    write(dir, "m.vert", kVertex);
    ASSERT_EQ(::mkfifo((dir / "pipe.glsl").c_str(), 0600), 0);
    write(dir, "m.frag", "#include \"pipe.glsl\"\n" + std::string(kFragment));
    const lumis::MaterialDefinition m = lumis::loadMaterialDefinition(writeMaterial(dir));
    const std::string message = errorOf([&] { lumis::assembleShader(m, lumis::ShaderStage::Fragment, {}); });
    EXPECT_TRUE(contains(message, "FIFO")) << message;
}

// ---------------------------------------------------------------------------------------------
// Defines are names, nothing else.

TEST(MaterialHostile, DefinesThatAreNotNamesAreRefusedNamingTheFileAndTheDefine)
{
    TempDir dir;
    write(dir, "m.vert", kVertex);
    write(dir, "m.frag", kFragment);
    for (const std::string bad : {R"("X 1\n#error injected")", R"("A\nvoid f(){}")", R"("1ABC")", R"("")",
                                  R"("GL_ARB_fake")", R"("LUMIS_VERTEX")", R"("A__B")", R"("a-b")"}) {
        const std::string path = writeMaterial(dir, "[" + bad + "]");
        const std::string message = errorOf([&] { lumis::loadMaterialDefinition(path); });
        EXPECT_TRUE(contains(message, "m.json: $.defines[0]")) << bad << ": " << message;
        EXPECT_TRUE(contains(message, "is not a define name")) << bad << ": " << message;
    }
    EXPECT_NO_THROW(lumis::loadMaterialDefinition(writeMaterial(dir, R"(["NORMAL_MAP", "_x9", "IBL_2"])")));
    const std::string duplicate = errorOf([&] { lumis::loadMaterialDefinition(writeMaterial(dir, R"(["A", "A"])")); });
    EXPECT_TRUE(contains(duplicate, "$.defines[1]: duplicate define 'A'")) << duplicate;

    // A definition made in code is checked when its shader is assembled.
    lumis::MaterialDefinition m = lumis::loadMaterialDefinition(writeMaterial(dir));
    m.defines = {"X 1\n#error"};
    const std::string assembled = errorOf([&] { lumis::assembleShader(m, lumis::ShaderStage::Vertex, {"X 1\n#error"}); });
    EXPECT_TRUE(contains(assembled, "is not a name")) << assembled;
}

// ---------------------------------------------------------------------------------------------
// JSON problems name the file and the key.

TEST(MaterialHostile, JsonTypeAndRangeErrorsNameTheFileAndTheKey)
{
    TempDir dir;
    write(dir, "m.vert", kVertex);
    write(dir, "m.frag", kFragment);
    write(dir, "label.json", R"({"name": "m", "vertex": "m.vert", "fragment": "m.frag",
        "parameters": [{"name": "k", "type": "float", "default": 0.5, "range": [0, 1], "label": 5}]})");
    const std::string label = errorOf([&] { lumis::loadMaterialDefinition(dir.file("label.json")); });
    EXPECT_TRUE(contains(label, "label.json: $.parameters[0].label: expected a string")) << label;

    write(dir, "huge.json", R"({"name": "m", "vertex": "m.vert", "fragment": "m.frag",
        "parameters": [{"name": "k", "type": "float", "default": 0.5, "range": [0, 1e400]}]})");
    const std::string huge = errorOf([&] { lumis::loadMaterialDefinition(dir.file("huge.json")); });
    EXPECT_TRUE(contains(huge, "huge.json")) << huge;
    EXPECT_TRUE(contains(huge, "1e400")) << huge;

    write(dir, "deep.json", std::string(100'000, '[') + std::string(100'000, ']'));
    const std::string deep = errorOf([&] { lumis::loadMaterialDefinition(dir.file("deep.json")); });
    EXPECT_TRUE(contains(deep, "deep.json: nests arrays and objects deeper")) << deep;

    const std::string folder = errorOf([&] { lumis::loadMaterialDefinition(dir.path().string()); });
    EXPECT_TRUE(contains(folder, "directory")) << folder;
}

// ---------------------------------------------------------------------------------------------
// A shader that does not compile or link stops the render with the material, the variant and
// the GLSL log, instead of drawing with fixed function.

std::string renderError(const lumis::MaterialDefinition& m, const std::set<std::string>& variant)
{
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(new osg::ShapeDrawable(new osg::Box(osg::Vec3(), 1.0f)));
    geode->getOrCreateStateSet()->setAttributeAndModes(lumis::buildProgram(m, variant));
    lumis::OffscreenRenderer renderer(32, 32);
    renderer.setScene(geode.get());
    renderer.setCamera(osg::Matrixd::lookAt(osg::Vec3(0, -3, 0), osg::Vec3(), osg::Vec3(0, 0, 1)),
                       osg::Matrixd::perspective(40.0, 1.0, 0.1, 10.0));
    return errorOf([&] { renderer.renderRgba8(); });
}

TEST(MaterialHostile, ShaderThatDoesNotCompileStopsTheRender)
{
    TempDir dir;
    write(dir, "m.vert", kVertex);
    write(dir, "m.frag", "void main() {\n#ifdef BROKEN\n  gl_FragColor = vec4(undefined_thing);\n#endif\n}\n");
    const lumis::MaterialDefinition m = lumis::loadMaterialDefinition(writeMaterial(dir, R"(["BROKEN"])"));
    EXPECT_EQ(renderError(m, {}), "(no lumis::Error)");
    const std::string message = renderError(m, {"BROKEN"});
    EXPECT_TRUE(contains(message, "material 'm' (" + dir.file("m.json") + "), variant [BROKEN]")) << message;
    EXPECT_TRUE(contains(message, "fragment shader does not compile")) << message;
    EXPECT_TRUE(contains(message, "m.frag:3")) << message; // the log, lines named by file
    EXPECT_TRUE(contains(message, "undefined_thing")) << message;
}

TEST(MaterialHostile, ProgramThatDoesNotLinkStopsTheRender)
{
    TempDir dir;
    write(dir, "m.vert", kVertex);
    write(dir, "m.frag", "void helper() { gl_FragColor = vec4(1.0); }\n"); // no main: compiles, cannot link
    const lumis::MaterialDefinition m = lumis::loadMaterialDefinition(writeMaterial(dir));
    const std::string message = renderError(m, {});
    EXPECT_TRUE(contains(message, "material 'm'")) << message;
    EXPECT_TRUE(contains(message, "does not link")) << message;
}

} // namespace
