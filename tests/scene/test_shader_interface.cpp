// The GLSL of materials/shaders/ agrees with lumis/scene/materials/shader_interface.hpp: every
// uniform a shader declares is one the header names (with its type and array size) or a
// parameter of a material that uses the file, every attribute and sampler is in the header, and
// no shader writes one of the header's limits as a number. No GL context needed.
#include <lumis/scene/materials/material_definition.hpp>
#include <lumis/scene/materials/material_program.hpp>
#include <lumis/scene/materials/shader_interface.hpp>

#include <gtest/gtest.h>
#include <osg/StateSet>
#include <osg/Uniform>

#include <cctype>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

const std::string kMaterials = std::string(LUMIS_SOURCE_DIR) + "/materials";

// What the material parameters of the materials using a file make a shader expect: the uniform's
// GLSL type and the materials that declare it (for the messages), by uniform name.
struct ParameterUniform {
    std::string glsl_type;
    std::set<std::string> materials;
};
using ParameterUniforms = std::map<std::string, ParameterUniform>;

std::string glslTypeOf(lumis::ParameterType type)
{
    switch (type) {
    case lumis::ParameterType::Float: return "float";
    case lumis::ParameterType::Int: return "int";
    case lumis::ParameterType::Bool: return "bool";
    case lumis::ParameterType::Color:
    case lumis::ParameterType::Vec3: return "vec3";
    }
    return "?";
}

struct Token {
    std::string text;
    int line;
};

bool isIdentifierChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }
bool isDigit(char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }
bool isIntegerLiteral(const std::string& t) { return !t.empty() && isDigit(t[0]) && t.find_first_of(".eE") == std::string::npos; }

// The shader without comments, as tokens (identifiers, numbers, single punctuation characters),
// and its preprocessor lines apart.
struct Lexed {
    std::vector<Token> tokens;
    std::vector<Token> directives; // the text after '#', trimmed
};

Lexed lex(const std::string& glsl)
{
    std::string code; // comments blanked, newlines kept
    for (std::size_t i = 0; i < glsl.size(); ++i) {
        if (glsl.compare(i, 2, "//") == 0) {
            while (i < glsl.size() && glsl[i] != '\n')
                ++i;
            if (i < glsl.size())
                code += '\n';
        } else if (glsl.compare(i, 2, "/*") == 0) {
            const std::size_t end = glsl.find("*/", i + 2);
            const std::size_t stop = end == std::string::npos ? glsl.size() : end + 2;
            for (; i < stop; ++i)
                code += glsl[i] == '\n' ? '\n' : ' ';
            --i;
        } else {
            code += glsl[i];
        }
    }
    Lexed out;
    std::istringstream lines(code);
    std::string line;
    for (int number = 1; std::getline(lines, line); ++number) {
        const std::size_t first = line.find_first_not_of(" \t\r");
        if (first != std::string::npos && line[first] == '#') {
            out.directives.push_back({line.substr(first + 1), number});
            continue;
        }
        for (std::size_t i = 0; i < line.size();) {
            const char c = line[i];
            std::size_t end = i + 1;
            if (std::isspace(static_cast<unsigned char>(c))) {
                ++i;
                continue;
            }
            if (isDigit(c) || (c == '.' && i + 1 < line.size() && isDigit(line[i + 1]))) { // a number, 1.5e-4 whole
                const auto exponentSign = [&](std::size_t k) {
                    return (line[k] == '+' || line[k] == '-') && (line[k - 1] == 'e' || line[k - 1] == 'E');
                };
                while (end < line.size() && (isIdentifierChar(line[end]) || line[end] == '.' || exponentSign(end)))
                    ++end;
            } else if (isIdentifierChar(c)) {
                while (end < line.size() && isIdentifierChar(line[end]))
                    ++end;
            }
            out.tokens.push_back({line.substr(i, end - i), number});
            i = end;
        }
    }
    return out;
}

// The entry of one of the header's tables with this name, or nullptr.
template <typename Entry, std::size_t N>
const Entry* entryNamed(const Entry (&table)[N], const std::string& name)
{
    for (const Entry& entry : table)
        if (name == entry.name)
            return &entry;
    return nullptr;
}
const lumis::ShaderUniform* headerUniform(const std::string& name) { return entryNamed(lumis::kShaderUniforms, name); }
const lumis::ShaderSampler* headerSampler(const std::string& name) { return entryNamed(lumis::kShaderSamplers, name); }
const lumis::ShaderAttribute* headerAttribute(const std::string& name) { return entryNamed(lumis::kShaderAttributes, name); }

// A limit written as a number: the constant it should have been, or nothing.
const lumis::ShaderConstant* limitWithValue(const std::string& literal)
{
    if (!isIntegerLiteral(literal))
        return nullptr;
    for (const lumis::ShaderConstant& c : lumis::kShaderConstants)
        if (c.limit && std::to_string(c.value) == literal)
            return &c;
    return nullptr;
}

std::string join(const std::set<std::string>& names)
{
    std::string out;
    for (const std::string& n : names)
        out += (out.empty() ? "" : ", ") + n;
    return out;
}

// One `uniform`/`attribute` declarator: checks it against the header and the parameters.
void checkDeclaration(const std::string& where, const std::string& qualifier, const std::string& type,
                      const std::string& name, const std::string& array_size, const ParameterUniforms& parameters,
                      std::vector<std::string>& problems)
{
    const std::string declared = qualifier + " " + type + " " + name + (array_size.empty() ? "" : "[" + array_size + "]");
    const auto report = [&](const std::string& what) { problems.push_back(where + "'" + declared + "'" + what); };
    const auto headerHas = [&](const std::string& header_type, const std::string& where_bound) {
        report(": shader_interface.hpp has it as " + header_type + where_bound);
    };
    if (qualifier == "attribute") {
        const lumis::ShaderAttribute* a = headerAttribute(name);
        if (!a)
            report(": no such attribute in shader_interface.hpp (kShaderAttributes): buildProgram binds it nowhere");
        else if (type != a->glsl_type || !array_size.empty())
            headerHas(a->glsl_type, " at location " + std::to_string(a->location));
        return;
    }
    const lumis::ShaderSampler* sampler = headerSampler(name);
    if (type.rfind("sampler", 0) == 0 && !sampler) {
        report(": a sampler with no texture unit in shader_interface.hpp (kShaderSamplers)");
        return;
    }
    if (sampler) {
        if (type != sampler->glsl_type || !array_size.empty())
            headerHas(sampler->glsl_type, " on unit " + std::to_string(sampler->unit));
        return;
    }
    if (const lumis::ShaderUniform* u = headerUniform(name)) {
        const std::string size = u->array_size ? u->array_size : "";
        if (type != u->glsl_type)
            headerHas(u->glsl_type, "");
        if (array_size == size)
            return;
        if (const lumis::ShaderConstant* limit = limitWithValue(array_size))
            report(" hard-codes the limit " + std::string(limit->glsl_name) + " (" + array_size + "); size it [" +
                   limit->glsl_name + "]");
        else
            report(": shader_interface.hpp sizes it " + (size.empty() ? "as a single value" : "[" + size + "]"));
        return;
    }
    const auto parameter = parameters.find(name);
    if (parameter == parameters.end())
        report(": neither shader_interface.hpp nor a parameter of the materials using this file names it, so "
               "nothing sets it");
    else if (type != parameter->second.glsl_type || !array_size.empty())
        report(": the parameter of " + join(parameter->second.materials) + " makes it " + parameter->second.glsl_type);
}

// Every disagreement between one shader file's text and the header, "file:line: ..." each;
// `parameters` are the uniforms the materials using the file declare.
// `declared`, when given, collects the names of the declarations read.
std::vector<std::string> interfaceProblems(const std::string& file, const std::string& glsl,
                                           const ParameterUniforms& parameters, std::set<std::string>* declared = nullptr)
{
    std::vector<std::string> problems;
    const Lexed lexed = lex(glsl);
    for (const Token& d : lexed.directives) {
        std::istringstream words(d.text);
        std::string keyword, name, value;
        words >> keyword >> name >> value;
        if (keyword != "define")
            continue;
        const std::string where = file + ":" + std::to_string(d.line) + ": ";
        if (name.rfind("LUMIS_", 0) == 0)
            problems.push_back(where + "#define " + name + ": LUMIS_ names are material_program's (shader_interface.hpp)");
        else if (const lumis::ShaderConstant* limit = limitWithValue(value))
            problems.push_back(where + "#define " + name + " " + value + " hard-codes the limit " + limit->glsl_name +
                               "; use " + limit->glsl_name);
    }
    const std::vector<Token>& t = lexed.tokens;
    for (std::size_t i = 0; i < t.size(); ++i) {
        const std::string where = file + ":" + std::to_string(t[i].line) + ": ";
        if (t[i].text == "for" && i + 1 < t.size() && t[i + 1].text == "(") {
            // The loop's condition: between the first and second ';' of its header.
            int depth = 0, semicolons = 0;
            for (std::size_t k = i + 1; k < t.size(); ++k) {
                depth += t[k].text == "(" ? 1 : t[k].text == ")" ? -1 : 0;
                if (depth == 0)
                    break;
                semicolons += t[k].text == ";" ? 1 : 0;
                if (semicolons == 1)
                    if (const lumis::ShaderConstant* limit = limitWithValue(t[k].text))
                        problems.push_back(where + "a loop bound " + t[k].text + " hard-codes the limit " +
                                           limit->glsl_name + "; use " + limit->glsl_name);
            }
            continue;
        }
        if (t[i].text != "uniform" && t[i].text != "attribute")
            continue;
        const bool statement_start = i == 0 || t[i - 1].text == ";" || t[i - 1].text == "}";
        std::size_t k = i + 2;
        bool readable = statement_start && k < t.size() && isIdentifierChar(t[i + 1].text[0]);
        while (readable) { // declarators: name [size], name [size] ... ;
            readable = k < t.size() && isIdentifierChar(t[k].text[0]) && !isIntegerLiteral(t[k].text);
            if (!readable)
                break;
            const std::string name = t[k++].text;
            std::string size;
            if (k < t.size() && t[k].text == "[") {
                for (++k; k < t.size() && t[k].text != "]"; ++k)
                    size += t[k].text;
                ++k;
            }
            checkDeclaration(where, t[i].text, t[i + 1].text, name, size, parameters, problems);
            if (declared)
                declared->insert(name);
            if (k < t.size() && t[k].text == ",") {
                ++k;
                continue;
            }
            readable = k < t.size() && t[k].text == ";";
            break;
        }
        if (!readable) {
            problems.push_back(where + "a '" + t[i].text + "' declaration this check cannot read (one `" + t[i].text +
                               " TYPE name[, name];` per statement)");
            continue;
        }
        i = k; // the ';'
    }
    return problems;
}

std::string textOf(const std::filesystem::path& path)
{
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string canonical(const std::string& path) { return std::filesystem::weakly_canonical(path).string(); }

// The parameter uniforms of every material, by the shader files (includes expanded) it uses.
using Library = std::map<std::string, lumis::MaterialDefinition>;
std::map<std::string, ParameterUniforms> parametersByFile(const Library& library)
{
    std::map<std::string, ParameterUniforms> by_file;
    for (const auto& [name, material] : library)
        for (const lumis::ShaderStage stage : {lumis::ShaderStage::Vertex, lumis::ShaderStage::Fragment})
            for (const std::string& file : lumis::assembleShader(material, stage, {}).files)
                for (const lumis::MaterialParameter& p : material.parameters) {
                    ParameterUniform& u = by_file[canonical(file)][lumis::kParameterUniformPrefix + p.name];
                    u.glsl_type = glslTypeOf(p.type);
                    u.materials.insert(name);
                }
    return by_file;
}

TEST(ShaderInterface, EveryShaderAgreesWithTheHeader)
{
    const auto library = lumis::loadMaterialLibrary(kMaterials);
    ASSERT_EQ(library.size(), 6u);
    const auto by_file = parametersByFile(library);
    std::size_t files = 0;
    std::set<std::string> declared;
    for (const auto& entry : std::filesystem::directory_iterator(kMaterials + "/shaders")) {
        if (!entry.is_regular_file())
            continue;
        ++files;
        const std::string path = canonical(entry.path().string());
        const auto parameters = by_file.find(path);
        EXPECT_TRUE(parameters != by_file.end()) << path << " is used by no material";
        const std::vector<std::string> problems =
            interfaceProblems(entry.path().filename().string(), textOf(entry.path()),
                              parameters == by_file.end() ? ParameterUniforms{} : parameters->second, &declared);
        for (const std::string& p : problems)
            ADD_FAILURE() << p;
    }
    EXPECT_EQ(files, 11u); // common.glsl with lights, shadows and occlusion.glsl, surface.vert, six fragment shaders
    // The declarations were read at all: those the header's limits and units are for are there.
    for (const char* name : {lumis::kLightDirectionUniform, lumis::kShUniform, lumis::kTangentAttributeName,
                             lumis::kShadowMapSampler, lumis::kEnvironmentSampler, "u_albedo"})
        EXPECT_TRUE(declared.count(name)) << name << " was not found in materials/shaders/";
}

// The checker finds what it is there to find: each wrong line alone gives its problem.
TEST(ShaderInterface, WrongShadersAreCaught)
{
    const ParameterUniforms parameters = {{"u_albedo", {"vec3", {"lambert"}}}};
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"uniform vec3 u_light_direction[8];", "hard-codes the limit LUMIS_MAX_LIGHTS (8); size it [LUMIS_MAX_LIGHTS]"},
        {"uniform vec3 u_sh[9];", "hard-codes the limit LUMIS_SH_COEFFICIENTS (9)"},
        {"uniform vec3 u_sh[5];", "shader_interface.hpp sizes it [LUMIS_SH_COEFFICIENTS]"},
        {"uniform vec4 u_light_irradiance[LUMIS_MAX_LIGHTS];", "has it as vec3"},
        {"uniform float u_camera_position[LUMIS_MAX_LIGHTS];", "has it as vec3"},
        {"#define MAX_LIGHTS 8", "#define MAX_LIGHTS 8 hard-codes the limit LUMIS_MAX_LIGHTS"},
        {"#define LUMIS_MAX_LIGHTS 8", "LUMIS_ names are material_program's"},
        {"void f() { for (int k = 0; k < 8; ++k) {} }", "a loop bound 8 hard-codes the limit LUMIS_MAX_LIGHTS"},
        {"uniform float u_glossiness;", "'uniform float u_glossiness': neither shader_interface.hpp nor a parameter"},
        {"uniform float u_albedo;", "the parameter of lambert makes it vec3"},
        {"uniform sampler2D u_detail_map;", "a sampler with no texture unit"},
        {"uniform sampler2D u_environment;", "has it as samplerCube on unit 4"},
        {"uniform vec4 u_normal_map;", "has it as sampler2D on unit 2"},
        {"attribute vec4 a_bitangent;", "no such attribute in shader_interface.hpp"},
        {"attribute vec3 a_tangent;", "has it as vec4 at location 6"},
        {"uniform float u_light_count;", "has it as int"},
        {"float x = 1.0; uniform", "a 'uniform' declaration this check cannot read"},
        {"/* a comment */ uniform float u_a, u_b;", "'uniform float u_b': neither"},
    };
    for (const auto& [glsl, expected] : cases) {
        const auto problems = interfaceProblems("wrong.frag", "// the case\n" + glsl + "\n", parameters);
        ASSERT_FALSE(problems.empty()) << "not caught: " << glsl;
        bool found = false;
        for (const std::string& p : problems)
            found = found || (p.rfind("wrong.frag:2: ", 0) == 0 && p.find(expected) != std::string::npos);
        EXPECT_TRUE(found) << glsl << "\n  gave: " << problems.front() << "\n  expected: " << expected;
    }
    // What is right passes: the header's names, a parameter, a limit by name, numbers in comments.
    const std::string right = "uniform vec3 u_light_direction[LUMIS_MAX_LIGHTS]; // not [8]\n"
                              "uniform vec3 u_albedo;\nuniform samplerCube u_environment;\nattribute vec4 a_tangent;\n"
                              "/* #define MAX_LIGHTS 8 */\n"
                              "void f() { for (int k = 0; k < LUMIS_MAX_LIGHTS; ++k) {} }\n";
    EXPECT_EQ(interfaceProblems("right.frag", right, parameters), std::vector<std::string>{});
}

TEST(ShaderInterface, ShadersGetTheHeaderConstantsAsDefines)
{
    const auto library = lumis::loadMaterialLibrary(kMaterials);
    for (const lumis::ShaderStage stage : {lumis::ShaderStage::Vertex, lumis::ShaderStage::Fragment}) {
        const std::string text = lumis::assembleShader(library.at("lambert"), stage, {"SHADOWS"}).text;
        const std::size_t first_file = text.find("#line 0 0");
        ASSERT_NE(first_file, std::string::npos);
        for (const lumis::ShaderConstant& c : lumis::kShaderConstants) {
            const std::string define = std::string("#define ") + c.glsl_name + " " + std::to_string(c.value) + "\n";
            const std::size_t at = text.find(define);
            EXPECT_LT(at, first_file) << c.glsl_name << " is not defined before the shader's text";
        }
    }
}

TEST(ShaderInterface, ProgramsBindTheHeaderAttributeLocations)
{
    const auto library = lumis::loadMaterialLibrary(kMaterials);
    for (const auto& [name, material] : library) {
        const osg::ref_ptr<osg::Program> program = lumis::buildProgram(material, {});
        const osg::Program::AttribBindingList& bindings = program->getAttribBindingList();
        for (const lumis::ShaderAttribute& a : lumis::kShaderAttributes) {
            const auto it = bindings.find(a.name);
            ASSERT_TRUE(it != bindings.end()) << name << ": " << a.name << " is not bound";
            EXPECT_EQ(it->second, a.location) << name << ": " << a.name;
        }
    }
}

// The SDK spells the shader names only in shader_interface.hpp. The files listed still have their
// own literals and are to take the header's constants (then drop them from the list: the test
// fails on a stale entry as on a new file).
TEST(ShaderInterface, SdkSourcesNameShaderInputsThroughTheHeader)
{
    const std::set<std::string> not_yet_moved = {};
    const std::filesystem::path scene = std::string(LUMIS_SOURCE_DIR) + "/sdk/lumis/scene";
    std::set<std::string> spelling;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(scene)) {
        const std::string extension = entry.path().extension().string();
        if (!entry.is_regular_file() || (extension != ".cpp" && extension != ".hpp") ||
            entry.path().filename() == "shader_interface.hpp")
            continue;
        std::istringstream lines(textOf(entry.path()));
        std::string line;
        while (std::getline(lines, line)) {
            const std::string code = line.substr(0, line.find("//"));
            for (const char* start : {"\"u_", "\"a_", "\"osg_", "\"shadowTexture"})
                if (code.find(start) != std::string::npos)
                    spelling.insert(std::filesystem::relative(entry.path(), scene).generic_string());
        }
    }
    EXPECT_EQ(spelling, not_yet_moved);
}

// A parameter whose uniform the SDK also sets: the glTF loader sets u_roughness on each model's
// own state, below the material's. applyParameter sets parameters with OVERRIDE, so fresnel's
// "roughness" wins over the model's (the fresnel golden shows the material's 0.1, not the
// model's 0.9). A new collision fails here: decide which value should win, then list it.
TEST(ShaderInterface, AParameterOverridesTheModelsUniformOfTheSameName)
{
    const auto library = lumis::loadMaterialLibrary(kMaterials);
    const lumis::MaterialDefinition& fresnel = library.at("fresnel");
    osg::ref_ptr<osg::StateSet> material = new osg::StateSet;
    lumis::applyParameters(*material, fresnel, {});
    const osg::StateSet::RefUniformPair* roughness = material->getUniformPair(lumis::kRoughnessUniform);
    ASSERT_NE(roughness, nullptr);
    EXPECT_NE(roughness->second & osg::StateAttribute::OVERRIDE, 0u);  // over the model's
    EXPECT_NE(roughness->second & osg::StateAttribute::PROTECTED, 0u); // and a parent material's over it
    float value = -1.0f;
    roughness->first->get(value);
    EXPECT_FLOAT_EQ(value, 0.1f); // the schema's default
    // Setting it again keeps the one uniform and its mode.
    const osg::Uniform* first = roughness->first.get();
    lumis::applyParameters(*material, fresnel, {});
    EXPECT_EQ(material->getUniformPair(lumis::kRoughnessUniform)->first.get(), first);
}

TEST(ShaderInterface, ParametersCollideWithNoSdkUniformButTheKnownOne)
{
    const auto library = lumis::loadMaterialLibrary(kMaterials);
    std::set<std::string> collisions;
    for (const auto& [name, material] : library)
        for (const lumis::MaterialParameter& p : material.parameters) {
            const std::string uniform = lumis::kParameterUniformPrefix + p.name;
            if (headerUniform(uniform) || headerSampler(uniform) || headerAttribute(uniform))
                collisions.insert(name + "." + p.name);
        }
    EXPECT_EQ(collisions, (std::set<std::string>{"fresnel.roughness"}));
}

} // namespace
