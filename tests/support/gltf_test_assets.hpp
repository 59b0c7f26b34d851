#pragma once
// Shared by the glTF loader tests (header-only): the shipped models' paths, file bytes in and
// out, every geometry under a node with its world matrix, base64 and binary buffers, and
// TriangleAsset, a hand-written glTF whose answers are known in closed form.
#include <gtest/gtest.h>
#include <osg/Array>
#include <osg/Geometry>
#include <osg/Matrixd>
#include <osg/NodeVisitor>
#include <osg/Transform>
#include <osg/Vec3d>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

namespace lumis::test {

namespace fs = std::filesystem;

inline std::string modelPath(const std::string& name) { return std::string(LUMIS_DATA_DIR) + "/models/" + name; }

inline std::vector<char> readBytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void writeBytes(const fs::path& path, const std::vector<char>& bytes) {
    std::ofstream out(path, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

inline void writeText(const fs::path& path, const std::string& text) { writeBytes(path, {text.begin(), text.end()}); }

// Every geometry under a node, with its local-to-world matrix and the names on its path.
struct PlacedGeometry {
    osg::ref_ptr<osg::Geometry> geometry;
    osg::Matrixd to_world;
    std::vector<std::string> path_names;
};

class GeometryCollector : public osg::NodeVisitor {
public:
    GeometryCollector() : osg::NodeVisitor(TRAVERSE_ALL_CHILDREN) {}
    void apply(osg::Geometry& geometry) override {
        PlacedGeometry placed{&geometry, osg::computeLocalToWorld(getNodePath()), {}};
        for (const osg::Node* node : getNodePath()) placed.path_names.push_back(node->getName());
        found.push_back(placed);
    }
    std::vector<PlacedGeometry> found;
};

template <class ArrayT> inline const ArrayT& arrayAs(const osg::Array* array) {
    const auto* typed = dynamic_cast<const ArrayT*>(array);
    if (typed == nullptr) throw std::runtime_error("missing array, or not of the expected type");
    return *typed;
}

inline std::vector<PlacedGeometry> geometriesOf(osg::Node& root) {
    GeometryCollector collector;
    root.accept(collector);
    return collector.found;
}

inline const PlacedGeometry& underNode(const std::vector<PlacedGeometry>& all, const std::string& name) {
    for (const PlacedGeometry& g : all) {
        for (const std::string& n : g.path_names) {
            if (n == name) return g;
        }
    }
    throw std::runtime_error("no geometry under a node named " + name);
}

inline std::string base64(const std::vector<unsigned char>& bytes) {
    static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (std::size_t i = 0; i < bytes.size(); i += 3) {
        const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
        std::uint32_t chunk = 0;
        for (std::size_t k = 0; k < 3; ++k) chunk = (chunk << 8) | (k < n ? bytes[i + k] : 0u);
        for (std::size_t k = 0; k < 4; ++k) out += k <= n ? kAlphabet[(chunk >> (18 - 6 * k)) & 63u] : '=';
    }
    return out;
}

template <class T> inline void append(std::vector<unsigned char>& out, std::initializer_list<T> values) {
    for (T v : values) {
        unsigned char bytes[sizeof(T)];
        std::memcpy(bytes, &v, sizeof(T));
        out.insert(out.end(), bytes, bytes + sizeof(T));
    }
}

// One triangle p0 = (0,0,0), p1 = (1,0,0), p2 = (0,1,0) with UVs (0,0), (1,1), (−1,1) and no
// normals, drawn by node "Child" (a column-major matrix: 90° about glTF +Z, then +0.5 along x)
// under node "Parent" (translation (1,2,3)), and instanced by node "Trs" (scale 3, 90° about
// +Y, translation (0,0,−2)). The arguments break it on purpose.
struct TriangleAsset {
    std::size_t position_count = 3;
    std::uint16_t last_index = 2;
    std::size_t view0_length = 36;
    std::string child_children = "";

    std::string json() const {
        std::vector<unsigned char> buffer;
        append<float>(buffer, {0, 0, 0, 1, 0, 0, 0, 1, 0});
        append<float>(buffer, {0, 0, 1, 1, -1, 1});
        append<std::uint16_t>(buffer, {0, 1, last_index, 0});
        return R"({
  "asset": {"version": "2.0"},
  "scene": 0,
  "scenes": [{"name": "TriangleScene", "nodes": [0, 2]}],
  "nodes": [
    {"name": "Parent", "translation": [1, 2, 3], "children": [1]},
    {"name": "Child", "mesh": 0, "matrix": [0,1,0,0, -1,0,0,0, 0,0,1,0, 0.5,0,0,1])" +
               child_children + R"(},
    {"name": "Trs", "mesh": 0, "translation": [0, 0, -2], "rotation": [0, 0.70710678118, 0, 0.70710678118],
     "scale": [3, 3, 3]}
  ],
  "meshes": [{"name": "Triangle", "primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "indices": 2}]}],
  "accessors": [
    {"bufferView": 0, "componentType": 5126, "count": )" +
               std::to_string(position_count) + R"(, "type": "VEC3", "min": [0,0,0], "max": [1,1,0]},
    {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC2"},
    {"bufferView": 2, "componentType": 5123, "count": 3, "type": "SCALAR"}
  ],
  "bufferViews": [
    {"buffer": 0, "byteOffset": 0, "byteLength": )" +
               std::to_string(view0_length) + R"(},
    {"buffer": 0, "byteOffset": 36, "byteLength": 24},
    {"buffer": 0, "byteOffset": 60, "byteLength": 6}
  ],
  "buffers": [{"byteLength": )" +
               std::to_string(buffer.size()) + R"(, "uri": "data:application/octet-stream;base64,)" + base64(buffer) +
               R"("}]
})";
    }
};

// Hostile glTF, written small: each asks for a lot with a few bytes (tests/scene/test_gltf_hostile.cpp).

// One triangle-less mesh whose POSITION accessor has no bufferView (glTF: all zeros) and
// `count` elements, and optionally indices likewise (`index_count` > 0).
inline std::string zeroAccessorAsset(std::uint64_t count, std::uint64_t index_count = 0) {
    std::string primitive = R"({"attributes": {"POSITION": 0})";
    std::string accessors = R"({"componentType": 5126, "count": )" + std::to_string(count) + R"(, "type": "VEC3"})";
    if (index_count > 0) {
        primitive += R"(, "indices": 1)";
        accessors += R"(, {"componentType": 5125, "count": )" + std::to_string(index_count) + R"(, "type": "SCALAR"})";
    }
    return R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
  "meshes": [{"primitives": [)" + primitive + R"(}]}], "accessors": [)" + accessors + "]}";
}

// `levels` levels of two nodes each, both of which list both nodes of the next level as
// children: 2^levels paths from the root to the one mesh at the bottom.
inline std::string sharedNodesAsset(int levels) {
    std::string nodes;
    for (int level = 0; level < levels; ++level) {
        const std::string children = std::to_string(2 * level + 2) + ", " + std::to_string(2 * level + 3);
        for (int k = 0; k < 2; ++k) nodes += R"({"name": "L)" + std::to_string(level) + "_" + std::to_string(k) +
                                             R"(", "children": [)" + children + "]},\n";
    }
    nodes += R"({"name": "bottom_a", "mesh": 0}, {"name": "bottom_b", "mesh": 0})";
    std::vector<unsigned char> buffer;
    append<float>(buffer, {0, 0, 0, 1, 0, 0, 0, 1, 0});
    return R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [)" + nodes + R"(],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"}],
  "bufferViews": [{"buffer": 0, "byteLength": 36}],
  "buffers": [{"byteLength": 36, "uri": "data:application/octet-stream;base64,)" + base64(buffer) + R"("}]})";
}

// A chain of `length` nodes, each the only child of the one before.
inline std::string nodeChainAsset(int length) {
    std::string nodes;
    for (int k = 0; k < length; ++k) {
        nodes += k + 1 < length ? R"({"children": [)" + std::to_string(k + 1) + "]}," : std::string("{}");
    }
    return R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [)" + nodes + "]}";
}

// `depth` nested arrays in the asset's extras: [[[[ … ]]]].
inline std::string deepExtrasAsset(std::size_t depth) {
    return R"({"asset": {"version": "2.0", "extras": )" + std::string(depth, '[') + std::string(depth, ']') +
           R"(}, "scenes": [{"nodes": []}]})";
}

// A triangle whose buffer is the external file `uri`, of `byte_length` bytes.
inline std::string externalBufferAsset(const std::string& uri, std::size_t byte_length = 36) {
    return R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"}],
  "bufferViews": [{"buffer": 0, "byteLength": 36}],
  "buffers": [{"byteLength": )" + std::to_string(byte_length) + R"(, "uri": ")" + uri + R"("}]})";
}

// The 36 bytes of externalBufferAsset's triangle.
inline std::vector<char> triangleBufferBytes() {
    std::vector<unsigned char> buffer;
    append<float>(buffer, {0, 0, 0, 1, 0, 0, 0, 1, 0});
    return {buffer.begin(), buffer.end()};
}

// A material whose base colour texture is the image at `image_uri` (a file or a data: URI).
inline std::string texturedAsset(const std::string& image_uri) {
    std::vector<unsigned char> buffer;
    append<float>(buffer, {0, 0, 0, 1, 0, 0, 0, 1, 0});
    return R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "material": 0}]}],
  "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}],
  "textures": [{"source": 0}], "images": [{"uri": ")" + image_uri + R"("}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"}],
  "bufferViews": [{"buffer": 0, "byteLength": 36}],
  "buffers": [{"byteLength": 36, "uri": "data:application/octet-stream;base64,)" + base64(buffer) + R"("}]})";
}

// The first 33 bytes of a PNG (signature and IHDR chunk) declaring width × height RGBA pixels:
// all a decoder needs to ask for width · height · 4 bytes.
inline std::vector<unsigned char> pngHeader(std::uint32_t width, std::uint32_t height) {
    std::vector<unsigned char> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n', 0, 0, 0, 13, 'I', 'H', 'D', 'R'};
    for (std::uint32_t v : {width, height}) {
        for (int shift = 24; shift >= 0; shift -= 8) png.push_back(static_cast<unsigned char>(v >> shift));
    }
    png.insert(png.end(), {8, 6, 0, 0, 0, 0, 0, 0, 0}); // 8-bit RGBA, no interlace, (unchecked) CRC
    return png;
}

inline void expectNear(const osg::Vec3d& actual, const osg::Vec3d& expected, double tolerance, const std::string& what) {
    EXPECT_NEAR(actual.x(), expected.x(), tolerance) << what;
    EXPECT_NEAR(actual.y(), expected.y(), tolerance) << what;
    EXPECT_NEAR(actual.z(), expected.z(), tolerance) << what;
}

} // namespace lumis::test
