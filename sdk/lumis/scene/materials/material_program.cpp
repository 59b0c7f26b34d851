#include <lumis/scene/materials/material_program.hpp>

#include <lumis/core/error.hpp>
#include <lumis/core/io/file_io.hpp>
#include <lumis/scene/materials/shader_interface.hpp>

#include <osg/GLExtensions>
#include <osg/Shader>
#include <osg/Texture2D>
#include <osg/Uniform>
#include <osg/ValueObject>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <optional>
#include <sstream>
#include <string_view>

namespace lumis {
namespace {

std::string readFile(const std::string& path, const std::string& material)
{
    try {
        return readFileBytes(path, kMaxShaderFileBytes, "shader");
    } catch (const Error& e) {
        throw Error("material '" + material + "': " + e.what());
    }
}

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

// The file of a line `#include "file"` (spaces allowed around each part), or nothing for any
// other line. One pass over the line, no backtracking: a 50 KB line costs 50 KB of reading.
std::optional<std::string> includedFile(std::string_view line)
{
    std::size_t at = 0;
    const auto skipSpaces = [&] {
        while (at < line.size() && isSpace(line[at]))
            ++at;
    };
    skipSpaces();
    if (at >= line.size() || line[at] != '#')
        return std::nullopt;
    ++at;
    skipSpaces();
    if (line.substr(at, 7) != "include")
        return std::nullopt;
    at += 7;
    const std::size_t before_quote = at;
    skipSpaces();
    if (at == before_quote || at >= line.size() || line[at] != '"')
        return std::nullopt;
    const std::size_t name_start = ++at;
    const std::size_t name_end = line.find('"', name_start);
    if (name_end == std::string_view::npos || name_end == name_start)
        return std::nullopt;
    at = name_end + 1;
    skipSpaces();
    if (at != line.size())
        return std::nullopt;
    return std::string(line.substr(name_start, name_end - name_start));
}

// Digits at `at`, advancing past them; nothing when there are none.
std::optional<std::string> digitsAt(const std::string& text, std::size_t& at)
{
    const std::size_t start = at;
    while (at < text.size() && std::isdigit(static_cast<unsigned char>(text[at])))
        ++at;
    if (at == start)
        return std::nullopt;
    return text.substr(start, at - start);
}

// Appends `path` to `out`, expanding includes; #line directives keep driver line numbers right.
void expand(const std::string& path, const std::string& material, ShaderSource& out, std::vector<std::string>& stack)
{
    std::error_code ec;
    std::string canonical = std::filesystem::weakly_canonical(path, ec).string();
    if (ec)
        canonical = path; // a name too long to resolve: readFile below says what is wrong with it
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
    while (std::getline(lines, line)) {
        ++number;
        if (const std::optional<std::string> included = includedFile(line)) {
            if (stack.size() >= kMaxShaderIncludeDepth)
                throw Error("material '" + material + "': " + path + ":" + std::to_string(number) +
                            ": includes nest deeper than the limit of " + std::to_string(kMaxShaderIncludeDepth));
            const std::string child = (std::filesystem::path(path).parent_path() / *included).string();
            std::error_code missing;
            if (!std::filesystem::exists(child, missing))
                throw Error("material '" + material + "': " + path + ":" + std::to_string(number) + ": included file '" +
                            (included->size() > 200 ? included->substr(0, 200) + "…" : *included) + "' does not exist");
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
    // The interface's limits and the shadow unit: the shaders size their arrays by these names
    // and repeat no number (tests/scene/test_shader_interface.cpp).
    for (const ShaderConstant& constant : kShaderConstants)
        source.text += std::string("#define ") + constant.glsl_name + " " + std::to_string(constant.value) + "\n";
    // The names were checked as identifiers when the definition was read (isDefineName); checked
    // again here for definitions built in code.
    for (const std::string& d : defines) {
        if (!isDefineName(d))
            throw Error("material '" + material.name + "' (" + material.file + "): define '" + d +
                        "' is not a name (letters, digits and _, not starting with a digit, GL_, LUMIS_ or __)");
        source.text += "#define " + d + " 1\n";
    }
    std::vector<std::string> stack;
    expand(stage == ShaderStage::Vertex ? material.vertex_shader : material.fragment_shader, material.name, source, stack);
    return source;
}

std::string explainCompileLog(const ShaderSource& source, const std::string& log)
{
    // Mesa: "0:12(5): error: ...", NVIDIA: "0(12) : error ...": source-string number, then line
    // (then Mesa's column). Read by hand, as includedFile: no regex on text from outside.
    std::istringstream lines(log);
    std::string line, out;
    while (std::getline(lines, line)) {
        std::size_t at = 0;
        const std::optional<std::string> string_number = digitsAt(line, at);
        std::optional<std::string> line_number;
        if (string_number && at < line.size() && (line[at] == ':' || line[at] == '(')) {
            const bool parenthesised = line[at] == '(';
            ++at;
            line_number = digitsAt(line, at);
            if (line_number && parenthesised && at < line.size() && line[at] == ')')
                ++at;
        }
        if (line_number) {
            std::string column;
            if (at < line.size() && line[at] == '(') {
                std::size_t after = at + 1;
                if (const auto digits = digitsAt(line, after); digits && after < line.size() && line[after] == ')') {
                    column = "(" + *digits + ")";
                    at = after + 1;
                }
            }
            const std::size_t index = string_number->size() < 6 ? std::stoul(*string_number) : source.files.size();
            const std::string file = index < source.files.size()
                ? std::filesystem::path(source.files[index]).filename().string()
                : "source " + *string_number;
            out += file + ":" + *line_number + column + line.substr(at) + "\n";
        } else if (!line.empty() && line[0] != '\0') {
            out += line + "\n";
        }
    }
    return out;
}

std::string variantName(const MaterialDefinition& material, const std::set<std::string>& defines)
{
    std::string variant;
    for (const std::string& d : defines)
        variant += (variant.empty() ? "" : ", ") + d;
    return "material '" + material.name + "' (" + material.file + "), variant [" + variant + "]";
}

osg::ref_ptr<osg::Program> buildProgram(const MaterialDefinition& material, const std::set<std::string>& defines)
{
    osg::ref_ptr<osg::Program> program = new osg::Program;
    program->setName(variantName(material, defines));
    for (const ShaderStage stage : {ShaderStage::Vertex, ShaderStage::Fragment}) {
        const ShaderSource source = assembleShader(material, stage, defines);
        osg::ref_ptr<osg::Shader> shader =
            new osg::Shader(stage == ShaderStage::Vertex ? osg::Shader::VERTEX : osg::Shader::FRAGMENT, source.text);
        // The source-string table, for explainCompileLog when the renderer finds it does not compile.
        std::string files;
        for (const std::string& file : source.files)
            files += file + "\n";
        shader->setUserValue(kShaderFilesUserValue, files);
        program->addShader(shader);
    }
    for (const ShaderAttribute& attribute : kShaderAttributes)
        program->addBindAttribLocation(attribute.name, attribute.location);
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
    for (const ShaderAttribute& attribute : kShaderAttributes)
        gl->glBindAttribLocation(program, attribute.location, attribute.name);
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

namespace {
// A parameter's uniform overrides one of the same name lower in the graph: the material's value
// is the document's choice and wins over a model's own (the glTF loader sets u_roughness on each
// model, which fresnel's "roughness" must beat). PROTECTED keeps materials nested as before: a
// node's own material still wins over its parent's (and the root's default one).
constexpr unsigned kParameterMode = osg::StateAttribute::ON | osg::StateAttribute::OVERRIDE | osg::StateAttribute::PROTECTED;

osg::Uniform* parameterUniform(osg::StateSet& state, const std::string& name, osg::Uniform::Type type)
{
    osg::Uniform* uniform = state.getOrCreateUniform(name, type);
    if (state.getUniformPair(name)->second != kParameterMode)
        state.addUniform(uniform, kParameterMode);
    return uniform;
}
} // namespace

void applyParameter(osg::StateSet& state, const MaterialParameter& p, const ParameterValue& value)
{
    const glm::dvec4& v = value.value;
    const std::string uniform = kParameterUniformPrefix + p.name;
    switch (p.type) {
    case ParameterType::Float: parameterUniform(state, uniform, osg::Uniform::FLOAT)->set(static_cast<float>(v.x)); break;
    case ParameterType::Int: parameterUniform(state, uniform, osg::Uniform::INT)->set(static_cast<int>(v.x)); break;
    case ParameterType::Bool: parameterUniform(state, uniform, osg::Uniform::BOOL)->set(v.x != 0.0); break;
    case ParameterType::Color:
    case ParameterType::Vec3:
        parameterUniform(state, uniform, osg::Uniform::FLOAT_VEC3)
            ->set(osg::Vec3(static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z)));
        break;
    }
}

namespace {
// A 1x1 texture of one texel. Nearest, no mipmaps: llvmpipe sampled a 1x1 texture with a
// mipmapping filter as a gradient across the surface instead of one value.
osg::ref_ptr<osg::Texture2D> constantTexture(unsigned char r, unsigned char g, unsigned char b)
{
    osg::ref_ptr<osg::Image> image = new osg::Image;
    image->allocateImage(1, 1, 1, GL_RGB, GL_UNSIGNED_BYTE);
    image->data()[0] = r;
    image->data()[1] = g;
    image->data()[2] = b;
    osg::ref_ptr<osg::Texture2D> texture = new osg::Texture2D(image);
    texture->setFilter(osg::Texture::MIN_FILTER, osg::Texture::NEAREST);
    texture->setFilter(osg::Texture::MAG_FILTER, osg::Texture::NEAREST);
    return texture;
}
} // namespace

void applyParameters(osg::StateSet& state, const MaterialDefinition& material,
                     const std::map<std::string, ParameterValue>& values)
{
    // NORMAL_MAP / BASE_COLOR_MAP on a model without that texture read a flat normal / white,
    // never another unit's texture. The glTF loader's own binding (on the geometry, below this
    // state) takes precedence; PROTECTED stops a parent node's texture slot (bound with
    // OVERRIDE) here, as a node's own material stops its parent's parameters.
    constexpr unsigned kDefaultMode = osg::StateAttribute::ON | osg::StateAttribute::PROTECTED;
    const osg::ref_ptr<osg::Texture2D> flat_normal = constantTexture(128, 128, 255);
    const osg::ref_ptr<osg::Texture2D> white = constantTexture(255, 255, 255);
    state.setTextureAttributeAndModes(kNormalMapTextureUnit, flat_normal.get(), kDefaultMode);
    state.getOrCreateUniform(kNormalMapSampler, osg::Uniform::SAMPLER_2D)->set(static_cast<int>(kNormalMapTextureUnit));
    state.setTextureAttributeAndModes(kBaseColorTextureUnit, white.get(), kDefaultMode);
    state.getOrCreateUniform(kBaseColorSampler, osg::Uniform::SAMPLER_2D)->set(static_cast<int>(kBaseColorTextureUnit));
    for (const MaterialParameter& p : material.parameters) {
        const auto it = values.find(p.name);
        const glm::dvec4 v = it != values.end() ? it->second.value : p.default_value.value;
        applyParameter(state, p, ParameterValue{v});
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
