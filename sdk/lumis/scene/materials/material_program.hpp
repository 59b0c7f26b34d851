#pragma once
// Building GLSL programs from material definitions: the shader files with their `#include`s
// expanded, the variant's #defines, the vertex attributes the glTF loader fills, and the
// uniforms of the parameter schema. Compile errors name the material, the file and the line.
#include <lumis/scene/materials/material_definition.hpp>

#include <osg/Program>
#include <osg/StateSet>
#include <osg/ref_ptr>

#include <cstddef>
#include <cstdint>
#include <set>
#include <string>
#include <vector>

namespace lumis {

inline constexpr std::uintmax_t kMaxShaderFileBytes = std::uintmax_t{1} << 20; // 1 MiB per shader file
inline constexpr std::size_t kMaxShaderIncludeDepth = 32;                      // nested #include levels
// The user value on each osg::Shader of buildProgram: its source-string table (files, one a line).
inline constexpr const char* kShaderFilesUserValue = "lumis_shader_files";

enum class ShaderStage { Vertex, Fragment };

// A stage's source after preprocessing, with the table that maps GLSL source-string numbers
// (used in `#line` and in driver messages such as "3:12(5): error ...") back to files.
struct ShaderSource {
    std::string text;
    std::vector<std::string> files;
};

// Reads the stage's shader, expands `#include "file"` (relative to the including file; each file
// at most once, kMaxShaderIncludeDepth levels), and prepends the version, extension and defines
// lines (each define `#define NAME 1`, then every kShaderConstants entry of shader_interface.hpp,
// such as `#define LUMIS_MAX_LIGHTS 8`). Throws lumis::Error naming the material and file for a
// missing include, an include cycle, an unknown define or one that is not a name.
ShaderSource assembleShader(const MaterialDefinition& material, ShaderStage stage, const std::set<std::string>& defines);

// Rewrites a driver's compile log so that "N:LINE" names the file: "lambert.frag:12: error ...".
std::string explainCompileLog(const ShaderSource& source, const std::string& log);

// "material 'lambert' (materials/lambert.json), variant [NORMAL_MAP, SHADOWS]": how errors name a
// program, and the name buildProgram gives it.
std::string variantName(const MaterialDefinition& material, const std::set<std::string>& defines);

// The OSG program of a variant (each kShaderAttributes entry bound to its location), named
// by variantName. OSG compiles it lazily in the draw; OffscreenRenderer compiles and links every
// program of its scene before drawing and throws lumis::Error with the explained log.
osg::ref_ptr<osg::Program> buildProgram(const MaterialDefinition& material, const std::set<std::string>& defines);

// Compiles and links a variant with the current GL context right away (OSG compiles lazily,
// too late to report an error). Throws lumis::Error with the explained log. Needs a current
// context (HeadlessGlContext or a window).
void checkProgramCompiles(const MaterialDefinition& material, const std::set<std::string>& defines);

// Sets the uniform u_<name> of every parameter on `state`, kNormalMapSampler with a flat normal
// texture on kNormalMapTextureUnit and kBaseColorSampler with a white one on
// kBaseColorTextureUnit (a glTF model's own textures below `state` replace them; a parent's
// texture slot does not reach past them).
// One parameter's uniform (u_<name>, of its type), as applyParameters sets it: a view updates a
// single edited parameter with it.
void applyParameter(osg::StateSet& state, const MaterialParameter& parameter, const ParameterValue& value);
void applyParameters(osg::StateSet& state, const MaterialDefinition& material,
                     const std::map<std::string, ParameterValue>& values);

// Every combination of the material's defines (2^n variants), for tests and warm-up.
std::vector<std::set<std::string>> allVariants(const MaterialDefinition& material);

} // namespace lumis
