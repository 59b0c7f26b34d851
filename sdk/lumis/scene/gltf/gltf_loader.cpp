// glTF → OSG. tinygltf parses the file (JSON, GLB chunks, data: URIs, images through stb); this
// file checks every index and byte range it then touches, and builds the OSG subgraph:
//   root MatrixTransform (Y-up → Z-up) → one MatrixTransform per glTF node (named after it)
//   → one Geode per mesh → one Geometry per primitive, with a StateSet per material.
// tiny_gltf.h is expensive to compile: this is the only file that includes it.
#include <lumis/scene/gltf/gltf_loader.hpp>

#include <lumis/core/error.hpp>
#include <lumis/core/io/file_io.hpp>
#include <lumis/core/image/image_header.hpp>
#include <lumis/scene/gltf/detail/gltf_input_checks.hpp>
#include <lumis/scene/gltf/detail/tangent_space.hpp>
#include <lumis/scene/materials/detail/material_textures.hpp>
#include <lumis/scene/materials/shader_interface.hpp>

#include <osg/BlendFunc>
#include <osg/Geode>
#include <osg/Geometry>
#include <osg/Material>
#include <osg/MatrixTransform>
#include <osg/Notify>
#include <osg/Texture2D>
#include <osg/Uniform>

#include <tiny_gltf.h>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <type_traits>
#include <utility>

namespace lumis {
namespace {

// The element a glTF index refers to, or nullptr when the index is out of range.
template <class T> const T* element(const std::vector<T>& items, int index) {
    return index >= 0 && static_cast<std::size_t>(index) < items.size() ? &items[static_cast<std::size_t>(index)] : nullptr;
}

std::string trimmed(std::string s) {
    while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
    return s;
}

// A checked window onto an accessor's bytes: element i, component c lives at
// data + i * stride + c * component_size. data == nullptr means "all zeros" (no bufferView).
struct AccessorView {
    const unsigned char* data = nullptr;
    std::size_t count = 0;
    std::size_t stride = 0;
    int component_type = 0;
    int components = 0;
    bool normalized = false;
};

float readComponent(const AccessorView& view, std::size_t i, int c) {
    if (view.data == nullptr) return 0.0f;
    const unsigned char* p = view.data + i * view.stride;
    // memcpy: glTF data need not be aligned for us. Normalized integers follow glTF 2.0 §3.11:
    // divided by the type's maximum, signed ones clamped at −1.
    const auto load = [&](auto value, float maximum) {
        std::memcpy(&value, p + static_cast<std::size_t>(c) * sizeof(value), sizeof(value));
        const auto f = static_cast<float>(value);
        return view.normalized ? std::max(f / maximum, -1.0f) : f;
    };
    switch (view.component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: return load(std::int8_t{}, 127.0f);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return load(std::uint8_t{}, 255.0f);
    case TINYGLTF_COMPONENT_TYPE_SHORT: return load(std::int16_t{}, 32767.0f);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return load(std::uint16_t{}, 65535.0f);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return load(std::uint32_t{}, 4294967295.0f);
    default: return load(float{}, 1.0f); // floats are never normalized (see viewAccessor)
    }
}

class Converter {
public:
    Converter(const std::string& path, const tinygltf::Model& model, const GltfLoadOptions& options)
        : path_(path), model_(model), options_(options) {}

    osg::ref_ptr<osg::Node> convert();

private:
    [[noreturn]] void fail(const std::string& what) const {
        throw Error("glTF file '" + path_ + "': " + what);
    }
    void warn(const std::string& what) const { OSG_WARN << "lumis: glTF file '" << path_ << "': " << what << std::endl; }

    // `max_count`: the most elements the accessor may have (a documented limit).
    AccessorView viewAccessor(int index, const std::string& what, std::size_t max_count) const;
    // `expected`: the element count the accessor must have (that of POSITION), if any.
    template <class ArrayT>
    osg::ref_ptr<ArrayT> readArray(int index, const std::string& what, std::optional<std::size_t> expected = {}) const;
    // Also gives the indices' component type (u8, u16 or u32).
    std::vector<std::uint32_t> readIndices(int index, std::size_t vertex_count, const std::string& what,
                                           int& component_type) const;

    void checkHierarchy(const std::vector<int>& roots) const;
    void checkTotals() const;
    osg::ref_ptr<osg::Node> convertNode(int index, int depth);
    osg::ref_ptr<osg::Geode> convertMesh(int index);
    osg::ref_ptr<osg::Geometry> convertPrimitive(const tinygltf::Primitive& primitive, const std::string& what);
    osg::ref_ptr<osg::StateSet> materialStateSet(int index);
    osg::ref_ptr<osg::Texture2D> texture(int index, bool srgb, const std::string& what);

    const std::string& path_;
    const tinygltf::Model& model_;
    const GltfLoadOptions& options_;
    std::set<int> nodes_on_path_;                          // cycle guard
    std::set<int> nodes_done_;                             // each node is converted once (one parent)
    std::size_t total_vertices_ = 0, total_indices_ = 0;   // against kMaxGltfVertices, kMaxGltfIndices
    std::map<int, osg::ref_ptr<osg::Geode>> meshes_;       // meshes are instanced, not copied
    std::map<int, osg::ref_ptr<osg::StateSet>> materials_; // −1: the glTF default material
    std::map<std::pair<int, bool>, osg::ref_ptr<osg::Texture2D>> textures_;
};

AccessorView Converter::viewAccessor(int index, const std::string& what, std::size_t max_count) const {
    const tinygltf::Accessor* found = element(model_.accessors, index);
    if (found == nullptr) {
        fail(what + " refers to accessor " + std::to_string(index) + ", but the file has " +
             std::to_string(model_.accessors.size()));
    }
    const tinygltf::Accessor& accessor = *found;
    const std::string name = what + " (accessor " + std::to_string(index) + ")";
    if (accessor.sparse.isSparse) fail(name + " is sparse; sparse accessors are not supported");
    // Bounded before anything is sized by it: an accessor without a bufferView reads as zeros and
    // has no bytes to check its count against.
    if (accessor.count > max_count) {
        fail(name + " has " + std::to_string(accessor.count) + " elements, more than the limit of " +
             std::to_string(max_count));
    }

    AccessorView view;
    view.count = accessor.count;
    view.component_type = accessor.componentType;
    view.components = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(accessor.type));
    view.normalized = accessor.normalized && accessor.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT;
    const int component_size = tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(accessor.componentType));
    const bool vector_type = accessor.type == TINYGLTF_TYPE_SCALAR || accessor.type == TINYGLTF_TYPE_VEC2 ||
                             accessor.type == TINYGLTF_TYPE_VEC3 || accessor.type == TINYGLTF_TYPE_VEC4;
    if (component_size <= 0 || component_size > 4 || !vector_type) {
        fail(name + " has an unsupported component type or element type (matrices, doubles)");
    }
    const std::size_t element_size = static_cast<std::size_t>(component_size) * static_cast<std::size_t>(view.components);
    view.stride = element_size;
    if (accessor.bufferView < 0) return view; // glTF: no bufferView means zeros

    const tinygltf::BufferView* view_found = element(model_.bufferViews, accessor.bufferView);
    if (view_found == nullptr) fail(name + " refers to bufferView " + std::to_string(accessor.bufferView) + ", which is not there");
    const tinygltf::BufferView& buffer_view = *view_found;
    const tinygltf::Buffer* buffer_found = element(model_.buffers, buffer_view.buffer);
    if (buffer_found == nullptr) {
        fail(name + ": its bufferView refers to buffer " + std::to_string(buffer_view.buffer) + ", which does not exist");
    }
    const std::vector<unsigned char>& buffer = buffer_found->data;
    if (buffer_view.byteOffset > buffer.size() || buffer_view.byteLength > buffer.size() - buffer_view.byteOffset) {
        fail(name + ": bufferView " + std::to_string(accessor.bufferView) + " (bytes " +
             std::to_string(buffer_view.byteOffset) + " + " + std::to_string(buffer_view.byteLength) +
             ") runs past the end of its buffer (" + std::to_string(buffer.size()) + " bytes; truncated file?)");
    }
    if (buffer_view.byteStride != 0) {
        if (buffer_view.byteStride < element_size) fail(name + " has a byteStride smaller than its element");
        view.stride = buffer_view.byteStride;
    }
    if (view.count > 0) {
        // Overflow-safe form of: offset + (count − 1) · stride + element_size ≤ byteLength.
        const std::size_t length = buffer_view.byteLength;
        if (accessor.byteOffset > length || element_size > length - accessor.byteOffset ||
            (view.count - 1) > (length - accessor.byteOffset - element_size) / view.stride) {
            fail(name + " (" + std::to_string(view.count) + " elements from byte " + std::to_string(accessor.byteOffset) +
                 ") runs past the end of its bufferView (" + std::to_string(length) + " bytes)");
        }
    }
    view.data = buffer.data() + buffer_view.byteOffset + accessor.byteOffset;
    return view;
}

template <class ArrayT>
osg::ref_ptr<ArrayT> Converter::readArray(int index, const std::string& what, std::optional<std::size_t> expected) const {
    constexpr int n = ArrayT::ElementDataType::num_components;
    const AccessorView view = viewAccessor(index, what, kMaxGltfVerticesPerPrimitive);
    if (view.components != n) {
        fail(what + " has " + std::to_string(view.components) + " components per element, expected " + std::to_string(n));
    }
    if (expected && view.count != *expected) {
        fail(what + " has " + std::to_string(view.count) + " elements but POSITION has " + std::to_string(*expected));
    }
    osg::ref_ptr<ArrayT> array = new ArrayT(static_cast<unsigned>(view.count));
    for (std::size_t i = 0; i < view.count; ++i) {
        for (int c = 0; c < n; ++c) (*array)[static_cast<unsigned>(i)][c] = readComponent(view, i, c);
    }
    return array;
}

std::vector<std::uint32_t> Converter::readIndices(int index, std::size_t vertex_count, const std::string& what,
                                                  int& component_type) const {
    const AccessorView view = viewAccessor(index, what, kMaxGltfIndicesPerPrimitive);
    component_type = view.component_type;
    if (view.components != 1 || view.normalized ||
        (view.component_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
         view.component_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
         view.component_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)) {
        fail(what + " must be unsigned 8-, 16- or 32-bit scalars");
    }
    std::vector<std::uint32_t> indices(view.count);
    const auto size = static_cast<std::size_t>(
        tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(view.component_type)));
    for (std::size_t i = 0; i < view.count; ++i) {
        std::uint32_t value = 0; // glTF and the host are little-endian: a u8/u16 fills the low bytes
        if (view.data != nullptr) std::memcpy(&value, view.data + i * view.stride, size);
        if (value >= vertex_count) {
            fail(what + ": index " + std::to_string(i) + " is " + std::to_string(value) + ", but there are only " +
                 std::to_string(vertex_count) + " vertices");
        }
        indices[i] = value;
    }
    return indices;
}

osg::ref_ptr<osg::DrawElements> drawElements(unsigned mode, const std::vector<std::uint32_t>& indices, int component_type) {
    // Keep the file's index width: u8 and u16 indices stay small on the GPU.
    const auto fill = [&](auto* elements) -> osg::ref_ptr<osg::DrawElements> {
        using Index = typename std::remove_pointer_t<decltype(elements)>::value_type;
        elements->reserve(indices.size());
        for (std::uint32_t i : indices) elements->push_back(static_cast<Index>(i));
        return elements;
    };
    if (component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE) return fill(new osg::DrawElementsUByte(mode));
    if (component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) return fill(new osg::DrawElementsUShort(mode));
    return fill(new osg::DrawElementsUInt(mode));
}

osg::ref_ptr<osg::Geometry> Converter::convertPrimitive(const tinygltf::Primitive& primitive, const std::string& what) {
    const int mode = primitive.mode < 0 ? TINYGLTF_MODE_TRIANGLES : primitive.mode;
    if (mode > TINYGLTF_MODE_TRIANGLE_FAN) fail(what + " has an unknown mode " + std::to_string(mode));
    const auto gl_mode = static_cast<unsigned>(mode); // glTF modes are the GL enums
    const auto attribute = [&](const char* name) {
        const auto found = primitive.attributes.find(name);
        return found == primitive.attributes.end() ? -1 : found->second;
    };
    if (attribute("POSITION") < 0) {
        warn(what + " has no POSITION attribute; skipped");
        return nullptr;
    }

    osg::ref_ptr<osg::Geometry> geometry = new osg::Geometry;
    geometry->setUseDisplayList(false);
    geometry->setUseVertexBufferObjects(true);
    osg::ref_ptr<osg::Vec3Array> positions = readArray<osg::Vec3Array>(attribute("POSITION"), what + " POSITION");
    const std::size_t count = positions->size();
    total_vertices_ += count; // each term ≤ kMaxGltfVerticesPerPrimitive: no overflow
    if (total_vertices_ > kMaxGltfVertices) {
        fail(what + ": the file's primitives have more than " + std::to_string(kMaxGltfVertices) + " vertices in all");
    }
    geometry->setVertexArray(positions);

    // glTF requires unit normals and tangents; exporters round, so they are renormalised.
    osg::ref_ptr<osg::Vec3Array> normals;
    if (attribute("NORMAL") >= 0) normals = readArray<osg::Vec3Array>(attribute("NORMAL"), what + " NORMAL", count);
    if (normals) {
        for (osg::Vec3& n : *normals) n.normalize();
    }
    std::vector<osg::ref_ptr<osg::Vec2Array>> uvs;
    for (int set = 0; set < 8; ++set) {
        const std::string name = "TEXCOORD_" + std::to_string(set);
        if (attribute(name.c_str()) < 0) break;
        osg::ref_ptr<osg::Vec2Array> uv = readArray<osg::Vec2Array>(attribute(name.c_str()), what + " " + name, count);
        geometry->setTexCoordArray(static_cast<unsigned>(set), uv, osg::Array::BIND_PER_VERTEX);
        uvs.push_back(uv);
    }
    osg::ref_ptr<osg::Vec4Array> tangents;
    if (attribute("TANGENT") >= 0 && normals) { // glTF: without normals, given tangents are ignored
        tangents = readArray<osg::Vec4Array>(attribute("TANGENT"), what + " TANGENT", count);
    }
    if (tangents) {
        for (osg::Vec4& t : *tangents) {
            osg::Vec3 xyz(t.x(), t.y(), t.z());
            xyz.normalize();
            t = osg::Vec4(xyz, t.w() < 0.0f ? -1.0f : 1.0f);
        }
    }

    std::vector<std::uint32_t> indices;
    if (primitive.indices >= 0) {
        int component_type = 0;
        indices = readIndices(primitive.indices, count, what + " indices", component_type);
        total_indices_ += indices.size();
        if (total_indices_ > kMaxGltfIndices) {
            fail(what + ": the file's primitives have more than " + std::to_string(kMaxGltfIndices) + " indices in all");
        }
        geometry->addPrimitiveSet(drawElements(gl_mode, indices, component_type));
    } else {
        indices.reserve(count);
        for (std::size_t i = 0; i < count; ++i) indices.push_back(static_cast<std::uint32_t>(i));
        geometry->addPrimitiveSet(new osg::DrawArrays(gl_mode, 0, static_cast<int>(count)));
    }

    const std::vector<Triangle> triangles = trianglesOf(gl_mode, indices);
    if (!normals && !triangles.empty()) normals = computeSmoothNormals(*positions, triangles);
    if (normals) geometry->setNormalArray(normals, osg::Array::BIND_PER_VERTEX);
    if (!tangents && normals && options_.generate_tangents && !uvs.empty() && !triangles.empty()) {
        tangents = computeTangents(*positions, *normals, *uvs.front(), triangles);
    }
    if (tangents) geometry->setVertexAttribArray(kTangentAttribute, tangents, osg::Array::BIND_PER_VERTEX);

    if (primitive.material >= static_cast<int>(model_.materials.size())) {
        fail(what + " refers to material " + std::to_string(primitive.material) + ", which does not exist");
    }
    geometry->setStateSet(materialStateSet(primitive.material < 0 ? -1 : primitive.material));
    return geometry;
}

osg::ref_ptr<osg::Texture2D> Converter::texture(int index, bool srgb, const std::string& what) {
    if (index < 0) return nullptr;
    const tinygltf::Texture* source = element(model_.textures, index);
    if (source == nullptr) fail(what + " refers to texture " + std::to_string(index) + ", which does not exist");
    auto& cached = textures_[{index, srgb}];
    if (cached) return cached;
    const tinygltf::Image* found = element(model_.images, source->source);
    if (found == nullptr) {
        warn(what + ": texture " + std::to_string(index) + " has no usable image; ignored");
        return nullptr;
    }
    const tinygltf::Image& decoded = *found;
    const bool valid = decoded.width > 0 && decoded.height > 0 && decoded.component >= 1 && decoded.component <= 4 &&
                       (decoded.bits == 8 || decoded.bits == 16);
    const std::size_t needed = !valid ? 0
                                      : static_cast<std::size_t>(decoded.width) * static_cast<std::size_t>(decoded.height) *
                                            static_cast<std::size_t>(decoded.component * decoded.bits / 8);
    if (!valid || decoded.image.size() < needed) {
        warn(what + ": image " + std::to_string(source->source) + " was not decoded; ignored");
        return nullptr;
    }
    // Pixel rows go up in the order stb decoded them (top row first), so glTF's uv (0, 0) — the
    // top-left corner — lands on GL's t = 0: no flip of either the image or the UVs is needed.
    // Colour textures are sRGB in glTF.
    osg::ref_ptr<osg::Texture2D> texture2d = material_detail::makeTexture2D(
        decoded.width, decoded.height, decoded.component, decoded.bits, decoded.image.data(), srgb,
        decoded.uri.rfind("data:", 0) == 0 ? decoded.name : decoded.uri);
    // No sampler: glTF's defaults (repeat; filters up to us: trilinear).
    const tinygltf::Sampler* given = element(model_.samplers, source->sampler);
    const tinygltf::Sampler sampler = given != nullptr ? *given : tinygltf::Sampler{};
    const auto wrap = [](int gl) {
        if (gl == TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE) return osg::Texture::CLAMP_TO_EDGE;
        return gl == TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT ? osg::Texture::MIRROR : osg::Texture::REPEAT;
    };
    texture2d->setWrap(osg::Texture::WRAP_S, wrap(sampler.wrapS));
    texture2d->setWrap(osg::Texture::WRAP_T, wrap(sampler.wrapT));
    // glTF's filter values are the GL enums, which osg::Texture::FilterMode also is.
    const int min = sampler.minFilter, mag = sampler.magFilter;
    const bool min_ok =
        min == GL_NEAREST || min == GL_LINEAR || (min >= GL_NEAREST_MIPMAP_NEAREST && min <= GL_LINEAR_MIPMAP_LINEAR);
    texture2d->setFilter(osg::Texture::MIN_FILTER,
                         min_ok ? static_cast<osg::Texture::FilterMode>(min) : osg::Texture::LINEAR_MIPMAP_LINEAR);
    texture2d->setFilter(osg::Texture::MAG_FILTER, mag == GL_NEAREST ? osg::Texture::NEAREST : osg::Texture::LINEAR);
    cached = texture2d;
    return cached;
}

// What a material gives shaders (see docs/rendering.md, "glTF models"): uniforms u_base_color
// (vec4, linear), u_metallic, u_roughness (float); textures base colour (sRGB), normal and
// metallic-roughness on the units of lumis/scene/materials/shader_interface.hpp, with their sampler
// uniforms; and an osg::Material for the fixed-function path.
osg::ref_ptr<osg::StateSet> Converter::materialStateSet(int index) {
    auto& cached = materials_[index];
    if (cached) return cached;
    static const tinygltf::Material kDefault; // glTF's default: white, metallic 1, roughness 1
    const tinygltf::Material& material = index < 0 ? kDefault : *element(model_.materials, index);
    const std::string what = "material " + std::to_string(index) + " '" + material.name + "'";
    const tinygltf::PbrMetallicRoughness& pbr = material.pbrMetallicRoughness;
    osg::Vec4 base(1.0f, 1.0f, 1.0f, 1.0f);
    if (pbr.baseColorFactor.size() == 4) {
        for (int c = 0; c < 4; ++c) base[c] = static_cast<float>(pbr.baseColorFactor[static_cast<std::size_t>(c)]);
    }

    osg::ref_ptr<osg::StateSet> state = new osg::StateSet;
    state->setName(material.name);
    state->addUniform(new osg::Uniform(kBaseColorUniform, base));
    state->addUniform(new osg::Uniform(kMetallicUniform, static_cast<float>(pbr.metallicFactor)));
    state->addUniform(new osg::Uniform(kRoughnessUniform, static_cast<float>(pbr.roughnessFactor)));
    osg::ref_ptr<osg::Material> fixed = new osg::Material;
    fixed->setDiffuse(osg::Material::FRONT_AND_BACK, base);
    fixed->setAmbient(osg::Material::FRONT_AND_BACK, base * 0.2f);
    state->setAttributeAndModes(fixed);
    if (material.alphaMode == "BLEND") {
        state->setAttributeAndModes(new osg::BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA));
        state->setRenderingHint(osg::StateSet::TRANSPARENT_BIN);
    }
    const auto bind = [&](unsigned unit, const char* sampler, osg::Texture2D* t) {
        state->setTextureAttributeAndModes(unit, t);
        state->addUniform(new osg::Uniform(sampler, static_cast<int>(unit)));
    };
    if (auto t = texture(pbr.baseColorTexture.index, true, what)) bind(kBaseColorTextureUnit, kBaseColorSampler, t);
    if (auto t = texture(material.normalTexture.index, false, what)) bind(kNormalMapTextureUnit, kNormalMapSampler, t);
    if (auto t = texture(pbr.metallicRoughnessTexture.index, false, what)) {
        bind(kMetallicRoughnessTextureUnit, kMetallicRoughnessSampler, t);
    }
    cached = state;
    return cached;
}

osg::ref_ptr<osg::Geode> Converter::convertMesh(int index) {
    const tinygltf::Mesh* found = element(model_.meshes, index);
    if (found == nullptr) fail("a node refers to mesh " + std::to_string(index) + ", which does not exist");
    auto& cached = meshes_[index];
    if (cached) return cached;
    const tinygltf::Mesh& mesh = *found;
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->setName(mesh.name);
    for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
        const std::string what = "mesh " + std::to_string(index) + " '" + mesh.name + "' primitive " + std::to_string(p);
        if (auto geometry = convertPrimitive(mesh.primitives[p], what)) {
            geometry->setName(mesh.primitives.size() == 1 ? mesh.name : mesh.name + "#" + std::to_string(p));
            geode->addDrawable(geometry);
        }
    }
    cached = geode;
    return cached;
}

osg::ref_ptr<osg::Node> Converter::convertNode(int index, int depth) {
    const tinygltf::Node* found = element(model_.nodes, index);
    if (found == nullptr) fail("node " + std::to_string(index) + " is referenced but does not exist");
    if (nodes_on_path_.count(index) != 0) fail("node " + std::to_string(index) + " is its own ancestor (a cycle)");
    if (depth >= kMaxGltfNodeDepth) {
        fail("node " + std::to_string(index) + " is deeper than the limit of " + std::to_string(kMaxGltfNodeDepth) +
             " levels of the node hierarchy");
    }
    // checkHierarchy made every node the child of one parent at most: reaching one twice is a bug.
    if (!nodes_done_.insert(index).second) fail("node " + std::to_string(index) + " is reached twice");
    const tinygltf::Node& node = *found;

    osg::ref_ptr<osg::MatrixTransform> transform = new osg::MatrixTransform;
    transform->setName(node.name.empty() ? "node" + std::to_string(index) : node.name);
    if (node.matrix.size() == 16) {
        // glTF stores column-major for column vectors; OSG's Matrixd(ptr) reads row-major for row
        // vectors. The two transpositions cancel: the array is OSG's matrix as it is.
        transform->setMatrix(osg::Matrixd(node.matrix.data()));
    } else {
        // glTF: M = T · R · S on column vectors, i.e. S · R · T on OSG's row vectors.
        osg::Matrixd m;
        if (node.scale.size() == 3) m = osg::Matrixd::scale(node.scale[0], node.scale[1], node.scale[2]);
        if (node.rotation.size() == 4) { // glTF quaternions are (x, y, z, w), like osg::Quat
            m *= osg::Matrixd::rotate(osg::Quat(node.rotation[0], node.rotation[1], node.rotation[2], node.rotation[3]));
        }
        if (node.translation.size() == 3) {
            m *= osg::Matrixd::translate(node.translation[0], node.translation[1], node.translation[2]);
        }
        transform->setMatrix(m);
    }
    if (node.mesh >= 0) transform->addChild(convertMesh(node.mesh));
    if (node.skin >= 0 || !node.weights.empty()) warn("node '" + node.name + "': skins and morph targets are ignored");

    nodes_on_path_.insert(index);
    for (int child : node.children) transform->addChild(convertNode(child, depth + 1));
    nodes_on_path_.erase(index);
    return transform;
}

// glTF 2.0 §3.5.3: the nodes form disjoint trees; a node has at most one parent and a scene's
// nodes are roots. Sharing a node between parents would let a few hundred bytes of JSON describe
// 2^30 paths through the OSG graph, so it is refused rather than instanced.
void Converter::checkHierarchy(const std::vector<int>& roots) const {
    if (model_.nodes.size() > kMaxGltfNodes) {
        fail("has " + std::to_string(model_.nodes.size()) + " nodes, more than the limit of " + std::to_string(kMaxGltfNodes));
    }
    std::vector<int> parent(model_.nodes.size(), -1);
    for (std::size_t p = 0; p < model_.nodes.size(); ++p) {
        for (int child : model_.nodes[p].children) {
            if (element(model_.nodes, child) == nullptr) {
                fail("node " + std::to_string(child) + " is referenced by node " + std::to_string(p) + " but does not exist");
            }
            int& known = parent[static_cast<std::size_t>(child)];
            if (known >= 0) {
                const tinygltf::Node& node = model_.nodes[static_cast<std::size_t>(child)];
                fail("node " + std::to_string(child) + " '" + node.name + "' has two parents (nodes " + std::to_string(known) +
                     " and " + std::to_string(p) + "); glTF allows one");
            }
            known = static_cast<int>(p);
        }
    }
    std::set<int> listed;
    for (int root : roots) {
        if (element(model_.nodes, root) == nullptr) fail("node " + std::to_string(root) + " is referenced but does not exist");
        if (!listed.insert(root).second) fail("the scene lists node " + std::to_string(root) + " twice");
        if (parent[static_cast<std::size_t>(root)] >= 0) {
            fail("node " + std::to_string(root) + " is a root of the scene but also a child of node " +
                 std::to_string(parent[static_cast<std::size_t>(root)]));
        }
    }
}

// The vertex and index counts of all primitives, added up before any is converted: a file of
// many primitives, each under the per-primitive limits, fails before it allocates.
void Converter::checkTotals() const {
    std::size_t vertices = 0, indices = 0;
    // The count of an accessor, refused above `limit` (so the sums below cannot overflow).
    const auto countOf = [&](int accessor, std::size_t limit, const char* what) -> std::size_t {
        const tinygltf::Accessor* found = element(model_.accessors, accessor);
        if (found == nullptr) return 0; // reported when the primitive is converted
        if (found->count > limit) {
            fail(std::string(what) + " (accessor " + std::to_string(accessor) + ") has " + std::to_string(found->count) +
                 " elements, more than the limit of " + std::to_string(limit));
        }
        return found->count;
    };
    for (const tinygltf::Mesh& mesh : model_.meshes) {
        for (const tinygltf::Primitive& primitive : mesh.primitives) {
            const auto position = primitive.attributes.find("POSITION");
            if (position != primitive.attributes.end()) {
                vertices += countOf(position->second, kMaxGltfVerticesPerPrimitive, "POSITION");
            }
            indices += countOf(primitive.indices, kMaxGltfIndicesPerPrimitive, "indices");
            if (vertices > kMaxGltfVertices) {
                fail("its primitives have more than " + std::to_string(kMaxGltfVertices) + " vertices in all (the limit)");
            }
            if (indices > kMaxGltfIndices) {
                fail("its primitives have more than " + std::to_string(kMaxGltfIndices) + " indices in all (the limit)");
            }
        }
    }
}

osg::ref_ptr<osg::Node> Converter::convert() {
    for (const std::string& extension : model_.extensionsRequired) {
        fail("requires the extension " + extension + ", which lumis does not support");
    }
    osg::ref_ptr<osg::MatrixTransform> root = new osg::MatrixTransform;
    root->setName(std::filesystem::path(path_).filename().string());
    // +90° about X: glTF up (+Y) becomes +Z and glTF front (+Z) becomes −Y.
    if (options_.z_up) root->setMatrix(osg::Matrixd::rotate(osg::PI_2, osg::X_AXIS));

    std::vector<int> roots;
    if (!model_.scenes.empty()) {
        const tinygltf::Scene* scene = element(model_.scenes, model_.defaultScene >= 0 ? model_.defaultScene : 0);
        if (scene == nullptr) fail("the default scene does not exist");
        roots = scene->nodes;
        if (!scene->name.empty()) root->setName(scene->name);
    } else { // no scene: show every node that is nobody's child
        std::set<int> children;
        for (const tinygltf::Node& node : model_.nodes) children.insert(node.children.begin(), node.children.end());
        for (int i = 0; i < static_cast<int>(model_.nodes.size()); ++i) {
            if (children.count(i) == 0) roots.push_back(i);
        }
    }
    checkHierarchy(roots);
    checkTotals();
    for (int node : roots) root->addChild(convertNode(node, 0));
    return root;
}

std::uint32_t littleEndian32(const std::string& bytes, std::size_t at) {
    std::uint32_t value = 0;
    for (std::size_t k = 0; k < 4; ++k) value |= std::uint32_t{static_cast<unsigned char>(bytes[at + k])} << (8 * k);
    return value;
}

// How tinygltf reaches files: through these checks instead of its own fopen (which would block
// on a FIFO and read anything a URI names).
struct ResourceAccess {
    std::string asset_folder;
    bool allow_outside = false;
    std::string refused; // the first refusal, reported as the load's error
    std::uint64_t image_pixels = 0; // declared so far, against max_image_pixels
    std::uint64_t max_image_pixels = kMaxGltfTotalImagePixels;
    const tinygltf::Model* model = nullptr;
    std::string file;    // for messages

    void refuse(const std::string& why) {
        if (refused.empty()) refused = why;
    }
};

bool resourceExists(const std::string& path, void*) {
    std::error_code ec;
    return std::filesystem::exists(path, ec); // stat only: opening a FIFO would block
}

std::string resourcePathAsIs(const std::string& path, void*) { return path; }

bool readResource(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
    auto& access = *static_cast<ResourceAccess*>(user);
    std::string checked = path;
    if (!access.allow_outside) {
        const std::optional<std::string> inside = insideFolder(access.asset_folder, path);
        if (!inside) {
            access.refuse("the URI '" + path + "' leads outside the asset's folder '" + access.asset_folder +
                          "' (GltfLoadOptions::allow_outside_asset_folder allows it)");
            if (err != nullptr) *err = access.refused;
            return false;
        }
        checked = *inside;
    }
    try {
        const std::string bytes = readFileBytes(checked, kMaxGltfResourceBytes, "glTF resource");
        out->assign(bytes.begin(), bytes.end());
        return true;
    } catch (const Error& e) {
        access.refuse(e.what());
        if (err != nullptr) *err = e.what();
        return false;
    }
}

bool refuseWriting(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
    if (err != nullptr) *err = "the glTF loader writes no files";
    return false;
}

// Checks an image's declared size before stb decodes it (a 3 MB PNG can declare 4 GB of pixels),
// and an image's bufferView range, which tinygltf hands over unchecked.
bool loadCheckedImage(tinygltf::Image* image, const int index, std::string* err, std::string* warn, int width, int height,
                      const unsigned char* bytes, int size, void* user) {
    auto& access = *static_cast<ResourceAccess*>(user);
    const std::string name = "image " + std::to_string(index);
    const auto refuse = [&](const std::string& why) {
        access.refuse(name + " " + why);
        if (err != nullptr) *err += access.refused + "\n";
        return false;
    };
    if (image->bufferView >= 0) {
        const tinygltf::BufferView* view = element(access.model->bufferViews, image->bufferView);
        const tinygltf::Buffer* buffer = view == nullptr ? nullptr : element(access.model->buffers, view->buffer);
        if (buffer == nullptr || view->byteOffset > buffer->data.size() ||
            view->byteLength > buffer->data.size() - view->byteOffset) {
            return refuse("lies in bufferView " + std::to_string(image->bufferView) + ", which runs past its buffer");
        }
    }
    if (bytes == nullptr || size <= 0) return refuse("is empty");
    ImageDimensions declared;
    try {
        declared = readImageDimensions({reinterpret_cast<const char*>(bytes), static_cast<std::size_t>(size)}, name);
    } catch (const Error&) {
        declared.format = "";
    }
    if (std::string_view(declared.format) != "PNG" && std::string_view(declared.format) != "JPEG")
        return refuse("is neither PNG nor JPEG (the image types glTF allows)");
    if (declared.width == 0 || declared.height == 0 || declared.width > kMaxGltfImageSide ||
        declared.height > kMaxGltfImageSide ||
        declared.width * declared.height > kMaxGltfImagePixels) {
        return refuse("declares " + std::to_string(declared.width) + "x" + std::to_string(declared.height) +
                      " pixels, more than the limit (" + std::to_string(kMaxGltfImageSide) + " a side, " +
                      std::to_string(kMaxGltfImagePixels) + " in all)");
    }
    // A PNG of 8192² black pixels compresses to a few hundred KB: the images of a small file
    // could otherwise add up to many gigabytes.
    access.image_pixels += declared.width * declared.height;
    if (access.image_pixels > access.max_image_pixels) {
        return refuse("brings the images' pixels to more than the limit of " + std::to_string(access.max_image_pixels) +
                      " in all (GltfLoadOptions::max_total_image_pixels)");
    }
    return tinygltf::LoadImageData(image, index, err, warn, width, height, bytes, size, nullptr);
}

} // namespace

osg::ref_ptr<osg::Node> loadGltf(const std::string& path, const GltfLoadOptions& options) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) throw Error("glTF file '" + path + "': does not exist");
    const std::string bytes = readFileBytes(path, kMaxGltfFileBytes, "glTF file");
    std::string extension = std::filesystem::path(path).extension().string();
    for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    // GLB by its magic bytes, whatever the name says; ".glb" without them is reported as such.
    const bool glb_magic = bytes.size() >= 12 && bytes.compare(0, 4, "glTF") == 0;
    const bool binary = glb_magic || extension == ".glb";
    std::string_view json = bytes;
    if (glb_magic) {
        const std::uint64_t declared = littleEndian32(bytes, 8);
        if (declared > bytes.size()) {
            throw Error("glTF file '" + path + "' is truncated: its GLB header says " + std::to_string(declared) +
                        " bytes, the file has " + std::to_string(bytes.size()));
        }
        // The JSON chunk (its length and type are tinygltf's to check; only its depth is ours).
        const std::size_t json_length = bytes.size() >= 20 ? littleEndian32(bytes, 12) : 0;
        json = std::string_view(bytes).substr(std::min<std::size_t>(20, bytes.size()), json_length);
    }
    if (jsonNestingDepth(json, kMaxGltfJsonDepth) > kMaxGltfJsonDepth) {
        throw Error("glTF file '" + path + "': its JSON nests arrays and objects deeper than the limit of " +
                    std::to_string(kMaxGltfJsonDepth) + " levels");
    }

    tinygltf::TinyGLTF parser;
    tinygltf::Model model;
    ResourceAccess access;
    access.asset_folder = std::filesystem::path(path).parent_path().string();
    if (access.asset_folder.empty()) access.asset_folder = ".";
    access.allow_outside = options.allow_outside_asset_folder;
    access.max_image_pixels = options.max_total_image_pixels;
    access.model = &model;
    access.file = path;
    parser.SetFsCallbacks(tinygltf::FsCallbacks{&resourceExists, &resourcePathAsIs, &readResource, &refuseWriting, &access});
    parser.SetImageLoader(&loadCheckedImage, &access);
    std::string error, warning;
    bool ok = false;
    try {
        const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
        const auto size = static_cast<unsigned int>(bytes.size()); // ≤ kMaxGltfFileBytes
        ok = binary ? parser.LoadBinaryFromMemory(&model, &error, &warning, data, size, access.asset_folder)
                    : parser.LoadASCIIFromString(&model, &error, &warning, bytes.data(), size, access.asset_folder);
    } catch (const std::exception& e) { // tinygltf's JSON parser may throw on malformed input
        error = e.what();
        ok = false;
    }
    if (!access.refused.empty()) throw Error("glTF file '" + path + "': " + access.refused);
    if (!ok) {
        throw Error("glTF file '" + path + "' could not be read as " + (binary ? "binary glTF (.glb)" : "glTF JSON") +
                    ": " + (error.empty() ? "unknown tinygltf error" : trimmed(error)));
    }
    if (!warning.empty()) OSG_WARN << "lumis: glTF file '" << path << "': " << trimmed(warning) << std::endl;
    if (!error.empty()) OSG_WARN << "lumis: glTF file '" << path << "': " << trimmed(error) << std::endl;
    return Converter(path, model, options).convert();
}

} // namespace lumis
