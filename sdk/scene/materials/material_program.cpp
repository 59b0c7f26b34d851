#include "scene/materials/material_program.hpp"

#include "core/error.hpp"
#include "scene/gltf/gltf_loader.hpp"

#include <osg/GLExtensions>
#include <osg/Shader>
#include <osg/Uniform>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

namespace lumis {
namespace {

std::string readFile(const std::string& path, const std::string& material)
{
    std::ifstream in(path);
    if (!in)
        throw Error("material '" + material + "': cannot read shader '" + path + "'");
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// Appends `path` to `out`, expanding includes; #line directives keep driver line numbers right.
void expand(const std::string& path, const std::string& material, ShaderSource& out, std::vector<std::string>& stack)
{
    const std::string canonical = std::filesystem::weakly_canonical(path).string();
    for (const std::string& open : stack)
        if (open == canonical)
            throw Error("material '" + material + "': include cycle through '" + path + "'");
    for (const std::string& done : out.files)
        if (done == canonical)
            return; // included once only
    const auto index = static_cast<int>(out.files.size());
    out.files.push_back(canonical);
    stack.push_back(canonical);
    std::istringstream lines(readFile(path, material));
    std::string line;
    int number = 0;
    // GLSL 1.20: the line after "#line L S" is line L + 1 of source string S.
    out.text += "#line 0 " + std::to_string(index) + "\n";
    static const std::regex include(R"(^\s*#\s*include\s+\"([^\"]+)\"\s*$)");
    while (std::getline(lines, line)) {
        ++number;
        std::smatch m;
        if (std::regex_match(line, m, include)) {
            const std::string child = (std::filesystem::path(path).parent_path() / m[1].str()).string();
            if (!std::filesystem::is_regular_file(child))
                throw Error("material '" + material + "': " + path + ":" + std::to_string(number) + ": included file '" +
                            m[1].str() + "' does not exist");
            expand(child, material, out, stack);
            out.text += "#line " + std::to_string(number) + " " + std::to_string(index) + "\n";
        } else {
            out.text += line + "\n";
        }
    }
    stack.pop_back();
}

GLuint compileStage(osg::GLExtensions* gl, GLenum kind, const ShaderSource& source, const MaterialDefinition& material)
{
    const GLuint shader = gl->glCreateShader(kind);
    const char* text = source.text.c_str();
    gl->glShaderSource(shader, 1, &text, nullptr);
    gl->glCompileShader(shader);
    GLint ok = GL_FALSE;
    gl->glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (ok != GL_TRUE) {
        GLint length = 0;
        gl->glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
        std::string log(static_cast<std::size_t>(std::max(length, 1)), '\0');
        gl->glGetShaderInfoLog(shader, length, nullptr, log.data());
        gl->glDeleteShader(shader);
        throw Error("material '" + material.name + "' (" + material.file + "): shader does not compile:\n" +
                    explainCompileLog(source, log));
    }
    return shader;
}

} // namespace

ShaderSource assembleShader(const MaterialDefinition& material, ShaderStage stage, const std::set<std::string>& defines)
{
    for (const std::string& d : defines)
        if (std::find(material.defines.begin(), material.defines.end(), d) == material.defines.end())
            throw Error("material '" + material.name + "' (" + material.file + ") has no variant switch '" + d + "'");
    for (const std::vector<std::string>& group : material.exclusive) {
        int chosen = 0;
        for (const std::string& d : group)
            chosen += defines.count(d) ? 1 : 0;
        if (chosen > 1)
            throw Error("material '" + material.name + "' (" + material.file + "): a variant takes at most one of its " +
                        "exclusive switches (" + group.front() + ", …)");
    }
    ShaderSource source;
    // textureCubeLod in fragment shaders needs ARB_shader_texture_lod with GLSL 1.20.
    source.text = "#version 120\n#extension GL_ARB_shader_texture_lod : enable\n";
    source.text += stage == ShaderStage::Vertex ? "#define LUMIS_VERTEX 1\n" : "#define LUMIS_FRAGMENT 1\n";
    for (const std::string& d : defines)
        source.text += "#define " + d + " 1\n";
    std::vector<std::string> stack;
    expand(stage == ShaderStage::Vertex ? material.vertex_shader : material.fragment_shader, material.name, source, stack);
    return source;
}

std::string explainCompileLog(const ShaderSource& source, const std::string& log)
{
    // Mesa: "0:12(5): error: ...", NVIDIA: "0(12) : error ...": source-string number, then line.
    static const std::regex location(R"((\d+)[:(](\d+)\)?(\(\d+\))?)");
    std::istringstream lines(log);
    std::string line, out;
    while (std::getline(lines, line)) {
        std::smatch m;
        if (std::regex_search(line, m, location) && m.position(0) == 0) {
            const auto index = static_cast<std::size_t>(std::stoul(m[1].str()));
            const std::string file = index < source.files.size()
                ? std::filesystem::path(source.files[index]).filename().string()
                : "source " + m[1].str();
            out += file + ":" + m[2].str() + m[3].str() + line.substr(static_cast<std::size_t>(m.length(0))) + "\n";
        } else if (!line.empty() && line[0] != '\0') {
            out += line + "\n";
        }
    }
    return out;
}

osg::ref_ptr<osg::Program> buildProgram(const MaterialDefinition& material, const std::set<std::string>& defines)
{
    osg::ref_ptr<osg::Program> program = new osg::Program;
    program->setName(material.name);
    program->addShader(new osg::Shader(osg::Shader::VERTEX, assembleShader(material, ShaderStage::Vertex, defines).text));
    program->addShader(new osg::Shader(osg::Shader::FRAGMENT, assembleShader(material, ShaderStage::Fragment, defines).text));
    program->addBindAttribLocation("a_tangent", kTangentAttribute);
    return program;
}

void checkProgramCompiles(const MaterialDefinition& material, const std::set<std::string>& defines)
{
    const ShaderSource vs = assembleShader(material, ShaderStage::Vertex, defines);
    const ShaderSource fs = assembleShader(material, ShaderStage::Fragment, defines);
    // OSG's extension table of the current context (context id 0: one context per thread here).
    osg::GLExtensions* gl = osg::GLExtensions::Get(0, true);
    if (!gl || !gl->isGlslSupported)
        throw Error("material '" + material.name + "': no current OpenGL context with GLSL to compile it in");
    const GLuint v = compileStage(gl, GL_VERTEX_SHADER, vs, material);
    GLuint f = 0;
    try {
        f = compileStage(gl, GL_FRAGMENT_SHADER, fs, material);
    } catch (...) {
        gl->glDeleteShader(v);
        throw;
    }
    const GLuint program = gl->glCreateProgram();
    gl->glAttachShader(program, v);
    gl->glAttachShader(program, f);
    gl->glBindAttribLocation(program, kTangentAttribute, "a_tangent");
    gl->glLinkProgram(program);
    GLint ok = GL_FALSE;
    gl->glGetProgramiv(program, GL_LINK_STATUS, &ok);
    std::string log;
    if (ok != GL_TRUE) {
        GLint length = 0;
        gl->glGetProgramiv(program, GL_INFO_LOG_LENGTH, &length);
        log.assign(static_cast<std::size_t>(std::max(length, 1)), '\0');
        gl->glGetProgramInfoLog(program, length, nullptr, log.data());
    }
    gl->glDeleteProgram(program);
    gl->glDeleteShader(v);
    gl->glDeleteShader(f);
    if (ok != GL_TRUE)
        throw Error("material '" + material.name + "' (" + material.file + "): program does not link:\n" + log);
}

void applyParameters(osg::StateSet& state, const MaterialDefinition& material,
                     const std::map<std::string, ParameterValue>& values)
{
    for (const MaterialParameter& p : material.parameters) {
        const auto it = values.find(p.name);
        const glm::dvec4 v = it != values.end() ? it->second.value : p.default_value.value;
        const std::string uniform = "u_" + p.name;
        switch (p.type) {
        case ParameterType::Float: state.getOrCreateUniform(uniform, osg::Uniform::FLOAT)->set(static_cast<float>(v.x)); break;
        case ParameterType::Int: state.getOrCreateUniform(uniform, osg::Uniform::INT)->set(static_cast<int>(v.x)); break;
        case ParameterType::Bool: state.getOrCreateUniform(uniform, osg::Uniform::BOOL)->set(v.x != 0.0); break;
        case ParameterType::Color:
        case ParameterType::Vec3:
            state.getOrCreateUniform(uniform, osg::Uniform::FLOAT_VEC3)
                ->set(osg::Vec3(static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z)));
            break;
        }
    }
}

std::vector<std::set<std::string>> allVariants(const MaterialDefinition& material)
{
    const std::size_t n = material.defines.size();
    std::vector<std::set<std::string>> variants;
    for (std::size_t mask = 0; mask < (std::size_t{1} << n); ++mask) {
        std::set<std::string> v;
        for (std::size_t k = 0; k < n; ++k)
            if (mask & (std::size_t{1} << k))
                v.insert(material.defines[k]);
        bool valid = true;
        for (const std::vector<std::string>& group : material.exclusive) {
            int chosen = 0;
            for (const std::string& d : group)
                chosen += v.count(d) ? 1 : 0;
            valid = valid && chosen <= 1;
        }
        if (valid)
            variants.push_back(v);
    }
    return variants;
}

} // namespace lumis
