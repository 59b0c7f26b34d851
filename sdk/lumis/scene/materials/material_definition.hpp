#pragma once
// Material definitions (materials/<name>.json): the shaders a material uses and the schema of
// its parameters (name, type, default, range, label, group). The renderer builds its program and
// uniforms from the schema, and the editor builds its panels from it.
#include <glm/vec4.hpp>

#include <cstddef>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace lumis {

enum class ParameterType { Float, Int, Bool, Color, Vec3 };

struct ParameterValue {
    glm::dvec4 value{0.0}; // float/int/bool in x; vec3/colour in xyz (colour: linear RGB)
};

struct MaterialParameter {
    std::string name;        // the uniform is "u_" + name
    ParameterType type = ParameterType::Float;
    ParameterValue default_value;
    double minimum = 0.0, maximum = 0.0; // inclusive range per component (ignored for Bool)
    std::string label;       // for the editor
    std::string group;       // editor panel section
};

// An image a material samples (materials/<name>.json "textures"): the scene's MaterialComponent
// names an image file per slot; the scene view binds it on the sampler's unit.
enum class TextureColorSpace { Srgb, Linear }; // Srgb: colour (decoded to linear by GL); Linear: data (normals)

struct MaterialTextureSlot {
    std::string name;          // the key of MaterialComponent::textures
    std::string label;         // for the editor
    std::string group;         // editor panel section
    std::string sampler;       // one of kMaterialTextureSamplers (shader_interface.hpp)
    unsigned unit = 0;         // the sampler's texture unit (from the header, not the JSON)
    TextureColorSpace color_space = TextureColorSpace::Srgb;
    std::string define;        // switched on when the slot has an image; empty: none
};

struct MaterialDefinition {
    std::string name;
    std::string file;                   // the JSON it came from (errors name it)
    std::string vertex_shader;          // absolute paths, resolved next to the JSON
    std::string fragment_shader;
    std::vector<std::string> defines;   // optional features (#define) a variant may switch on
    std::vector<std::vector<std::string>> exclusive; // groups of defines of which a variant has at most one
    std::vector<MaterialParameter> parameters;
    std::vector<MaterialTextureSlot> textures;
    // What the shaders read from the live estimate, so the frame pipeline computes only that
    // (docs/live.md): any of kMaterialInputs, always, and per define when it is switched on.
    std::set<std::string> inputs;
    std::map<std::string, std::set<std::string>> define_inputs;

    const MaterialParameter* find(const std::string& parameter) const;
    const MaterialTextureSlot* findTexture(const std::string& slot) const;
};

// The input names a definition may declare: direct lights, the ambient SH, a sharp environment
// cube, the prefiltered (glossy) environment chain, the object's local sample.
inline const std::set<std::string> kMaterialInputs = {"lights", "ambient_sh", "environment", "glossy_environment",
                                                      "local_sample"};

// The inputs a variant reads: the material's own plus those of its defines. IBL_LOCAL sends
// every environment lookup to the local sample (materials/shaders/common.glsl), so with it an
// environment input becomes "local_sample".
std::set<std::string> materialInputs(const MaterialDefinition& material, const std::set<std::string>& variant);

// A define (variant switch) name: [A-Za-z_][A-Za-z0-9_]*, at most kMaxDefineNameLength long, not
// starting with GL_, LUMIS_ (lumis' own) or containing __ (reserved by GLSL). Defines are pasted
// into GLSL as `#define NAME 1`, so nothing else may get there.
inline constexpr std::size_t kMaxDefineNameLength = 64;
bool isDefineName(const std::string& name);

inline constexpr std::uintmax_t kMaxMaterialFileBytes = std::uintmax_t{1} << 20; // 1 MiB of JSON
inline constexpr std::size_t kMaxMaterialJsonDepth = 32;                        // nested arrays/objects

// Reads and checks a definition: known keys, types, defaults inside ranges, shader files exist,
// define names. Every problem (JSON syntax, a wrong type, a number out of double's range) is a
// lumis::Error naming the file and the JSON path.
// Throws lumis::Error naming the file and the JSON path of the problem (e.g.
// "materials/blinn_phong.json: parameters[2].default: 900 is outside [1, 512]").
MaterialDefinition loadMaterialDefinition(const std::string& json_path);

// All definitions in a folder (materials/), by name.
std::map<std::string, MaterialDefinition> loadMaterialLibrary(const std::string& folder);

// Values a scene or the editor sets, checked against the schema: unknown names, wrong arity and
// out-of-range values throw lumis::Error naming the material, the parameter and `where` (the
// scene file and JSON path). Returns the full set: the defaults overridden by `values`.
std::map<std::string, ParameterValue> resolveParameters(const MaterialDefinition& material,
                                                        const std::map<std::string, std::vector<double>>& values,
                                                        const std::string& where);

// A scene's textures (slot → image path) checked against the schema: a slot the material does
// not have throws lumis::Error naming `where`.slot, the material and its slots. The defines the
// set slots switch on are returned (to be added to the variant the node is drawn with).
std::set<std::string> checkTextureSlots(const MaterialDefinition& material,
                                        const std::map<std::string, std::string>& textures, const std::string& where);

} // namespace lumis
