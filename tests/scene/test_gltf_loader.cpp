// lumis::loadGltf and the osgdb_gltf plug-in: the shipped models, a hand-written glTF whose world
// positions and tangents are known in closed form, and broken files that must give lumis::Error.
#include "core/error.hpp"
#include "scene/gltf/gltf_loader.hpp"

#include <gtest/gtest.h>
#include <osg/ComputeBoundsVisitor>
#include <osg/Geometry>
#include <osg/Material>
#include <osg/NodeVisitor>
#include <osg/Texture2D>
#include <osg/Transform>
#include <osgDB/ReadFile>
#include <osgDB/Registry>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

std::string modelPath(const std::string& name) { return std::string(LUMIS_DATA_DIR) + "/models/" + name; }

std::vector<char> readBytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void writeBytes(const fs::path& path, const std::vector<char>& bytes) {
    std::ofstream out(path, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

void writeText(const fs::path& path, const std::string& text) { writeBytes(path, {text.begin(), text.end()}); }

// A fresh directory per test, removed afterwards.
class TempDir {
public:
    TempDir() {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        path_ = fs::temp_directory_path() / ("lumis_gltf_" + std::string(info->name()) + "_" +
                                             std::to_string(std::random_device{}()));
        fs::create_directories(path_);
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(path_, ec);
    }
    fs::path operator/(const std::string& name) const { return path_ / name; }

private:
    fs::path path_;
};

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

template <class ArrayT> const ArrayT& arrayAs(const osg::Array* array) {
    const auto* typed = dynamic_cast<const ArrayT*>(array);
    if (typed == nullptr) throw std::runtime_error("missing array, or not of the expected type");
    return *typed;
}

std::vector<PlacedGeometry> geometriesOf(osg::Node& root) {
    GeometryCollector collector;
    root.accept(collector);
    return collector.found;
}

const PlacedGeometry& underNode(const std::vector<PlacedGeometry>& all, const std::string& name) {
    for (const PlacedGeometry& g : all) {
        for (const std::string& n : g.path_names) {
            if (n == name) return g;
        }
    }
    throw std::runtime_error("no geometry under a node named " + name);
}

std::string base64(const std::vector<unsigned char>& bytes) {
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

template <class T> void append(std::vector<unsigned char>& out, std::initializer_list<T> values) {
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

void expectNear(const osg::Vec3d& actual, const osg::Vec3d& expected, double tolerance, const std::string& what) {
    EXPECT_NEAR(actual.x(), expected.x(), tolerance) << what;
    EXPECT_NEAR(actual.y(), expected.y(), tolerance) << what;
    EXPECT_NEAR(actual.z(), expected.z(), tolerance) << what;
}

// Loading `path` must throw lumis::Error whose message names the file (and `detail`, if given).
void expectErrorNaming(const fs::path& path, const std::string& detail = "") {
    try {
        lumis::loadGltf(path.string());
        ADD_FAILURE() << "no error for " << path;
    } catch (const lumis::Error& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find(path.filename().string()), std::string::npos) << message;
        if (!detail.empty()) {
            EXPECT_NE(message.find(detail), std::string::npos) << message;
        }
    }
}

// ---------------------------------------------------------------------------------------------
// The shipped models.

struct ModelCase {
    const char* file;
    std::size_t vertices;
    osg::Vec3d size;   // bounding box size in lumis axes (Z up), metres
    double min_z;      // where the model's lowest point sits
};

// glTF extents from the files' accessor min/max, turned to Z-up: lumis (x, y, z) = (x, −z, y).
// Suzanne's lowest vertex is 4.2 mm above her node's origin (0.15 − 0.14577 m): the asset
// itself floats that much; sphere and torus touch the ground.
const ModelCase kModels[] = {
    {"sphere.glb", 2143, {0.3, 0.3, 0.3}, 0.0},
    {"torus.glb", 637, {0.4, 0.4, 0.1}, 0.0},
    {"suzanne.glb", 8157, {0.3984558, 0.2401061, 0.2866588}, 0.0042267},
};

class ShippedModel : public ::testing::TestWithParam<ModelCase> {};

TEST_P(ShippedModel, RestsOnTheGroundInZUpWithThePlausibleSize) {
    const ModelCase& model = GetParam();
    osg::ref_ptr<osg::Node> root = lumis::loadGltf(modelPath(model.file));
    ASSERT_TRUE(root);
    osg::ComputeBoundsVisitor bounds;
    root->accept(bounds);
    const osg::BoundingBox& box = bounds.getBoundingBox();
    ASSERT_TRUE(box.valid());
    EXPECT_NEAR(box.zMin(), model.min_z, 1e-3);
    EXPECT_GE(box.zMin(), -1e-3); // nothing sinks into the floor
    expectNear(osg::Vec3d(box.xMax() - box.xMin(), box.yMax() - box.yMin(), box.zMax() - box.zMin()), model.size, 1e-3,
               std::string(model.file) + " size");
    // Centred on the vertical axis, as exported.
    EXPECT_NEAR(box.center().x(), 0.0, 1e-3);
}

TEST_P(ShippedModel, EveryGeometryHasUnitNormalsAndTangentsPerVertex) {
    const ModelCase& model = GetParam();
    osg::ref_ptr<osg::Node> root = lumis::loadGltf(modelPath(model.file));
    const auto geometries = geometriesOf(*root);
    ASSERT_FALSE(geometries.empty());
    std::size_t total = 0;
    for (const PlacedGeometry& placed : geometries) {
        const osg::Geometry& g = *placed.geometry;
        const auto* positions = dynamic_cast<const osg::Vec3Array*>(g.getVertexArray());
        const auto* normals = dynamic_cast<const osg::Vec3Array*>(g.getNormalArray());
        const auto* tangents = dynamic_cast<const osg::Vec4Array*>(g.getVertexAttribArray(lumis::kTangentAttribute));
        ASSERT_TRUE(positions && normals && tangents);
        ASSERT_EQ(normals->size(), positions->size());
        ASSERT_EQ(tangents->size(), positions->size());
        EXPECT_EQ(g.getNormalArray()->getBinding(), osg::Array::BIND_PER_VERTEX);
        EXPECT_EQ(tangents->getBinding(), osg::Array::BIND_PER_VERTEX);
        ASSERT_TRUE(g.getTexCoordArray(0));
        EXPECT_EQ(g.getTexCoordArray(0)->getNumElements(), positions->size());
        for (std::size_t i = 0; i < positions->size(); ++i) {
            const osg::Vec3& n = (*normals)[i];
            const osg::Vec4& t = (*tangents)[i];
            ASSERT_NEAR(n.length(), 1.0f, 1e-4f) << "vertex " << i;
            ASSERT_NEAR(osg::Vec3(t.x(), t.y(), t.z()).length(), 1.0f, 1e-4f) << "vertex " << i;
            ASSERT_EQ(std::fabs(t.w()), 1.0f) << "vertex " << i;
        }
        ASSERT_GT(g.getNumPrimitiveSets(), 0u);
        EXPECT_EQ(g.getPrimitiveSet(0)->getMode(), static_cast<GLenum>(GL_TRIANGLES));
        total += positions->size();
    }
    EXPECT_EQ(total, model.vertices);
}

// The generator agrees with Blender's exported tangents (the same glTF convention, w included)
// once the file's TANGENT attribute is renamed away ("_ANGENT": same length, so the GLB's chunk
// sizes stay right, and an underscore attribute is one that loaders ignore).
TEST_P(ShippedModel, GeneratedTangentsMatchTheExportedOnes) {
    const ModelCase& model = GetParam();
    std::vector<char> bytes = readBytes(modelPath(model.file));
    const std::string needle = "\"TANGENT\"";
    const auto at = std::search(bytes.begin(), bytes.end(), needle.begin(), needle.end());
    ASSERT_NE(at, bytes.end());
    *(at + 1) = '_';
    TempDir dir;
    writeBytes(dir / model.file, bytes);

    const auto exported = geometriesOf(*lumis::loadGltf(modelPath(model.file)));
    const auto generated = geometriesOf(*lumis::loadGltf((dir / model.file).string()));
    ASSERT_EQ(exported.size(), generated.size());
    std::size_t agree = 0, same_handedness = 0, count = 0;
    for (std::size_t g = 0; g < exported.size(); ++g) {
        const auto& a = arrayAs<osg::Vec4Array>(exported[g].geometry->getVertexAttribArray(lumis::kTangentAttribute));
        const auto* b =
            dynamic_cast<const osg::Vec4Array*>(generated[g].geometry->getVertexAttribArray(lumis::kTangentAttribute));
        ASSERT_TRUE(b);
        ASSERT_EQ(a.size(), b->size());
        for (std::size_t i = 0; i < a.size(); ++i, ++count) {
            const osg::Vec4& u = a[i];
            const osg::Vec4& v = (*b)[i];
            if (u.x() * v.x() + u.y() * v.y() + u.z() * v.z() > 0.95f) ++agree;
            if (u.w() == v.w()) ++same_handedness;
        }
    }
    EXPECT_GT(static_cast<double>(agree) / static_cast<double>(count), 0.99);
    EXPECT_GT(static_cast<double>(same_handedness) / static_cast<double>(count), 0.995);
}

INSTANTIATE_TEST_SUITE_P(GltfLoader, ShippedModel, ::testing::ValuesIn(kModels),
                         [](const auto& test) { return fs::path(test.param.file).stem().string(); });

TEST(GltfLoader, MaterialFactorsBecomeUniformsAndAnOsgMaterial) {
    const auto geometries = geometriesOf(*lumis::loadGltf(modelPath("sphere.glb")));
    ASSERT_EQ(geometries.size(), 1u);
    const osg::StateSet* state = geometries[0].geometry->getStateSet();
    ASSERT_TRUE(state);
    osg::Vec4 base;
    float metallic = -1.0f, roughness = -1.0f;
    ASSERT_TRUE(state->getUniform("u_base_color") && state->getUniform("u_base_color")->get(base));
    ASSERT_TRUE(state->getUniform("u_metallic") && state->getUniform("u_metallic")->get(metallic));
    ASSERT_TRUE(state->getUniform("u_roughness") && state->getUniform("u_roughness")->get(roughness));
    expectNear(osg::Vec3d(base.r(), base.g(), base.b()), osg::Vec3d(0.6, 0.6, 0.6), 1e-6, "base colour");
    EXPECT_FLOAT_EQ(base.a(), 1.0f);
    EXPECT_FLOAT_EQ(metallic, 0.0f);
    EXPECT_NEAR(roughness, 0.9f, 1e-6f);
    const auto* material = dynamic_cast<const osg::Material*>(state->getAttribute(osg::StateAttribute::MATERIAL));
    ASSERT_TRUE(material);
    EXPECT_NEAR(material->getDiffuse(osg::Material::FRONT).r(), 0.6f, 1e-6f);
    // Root (the glTF scene), node, mesh (Geode) and primitive (Geometry), named as in the file.
    EXPECT_EQ(geometries[0].path_names, (std::vector<std::string>{"Scene", "Sphere", "Sphere", "Sphere"}));

    // The torus leaves metallicFactor out: glTF's default is 1.
    const auto torus = geometriesOf(*lumis::loadGltf(modelPath("torus.glb")));
    ASSERT_TRUE(torus[0].geometry->getStateSet()->getUniform("u_metallic")->get(metallic));
    EXPECT_FLOAT_EQ(metallic, 1.0f);
}

// ---------------------------------------------------------------------------------------------
// A hand-written file with closed-form answers.

TEST(GltfLoader, NodeMatricesTrsAndTheZUpTurnPlaceVerticesWhereExpected) {
    TempDir dir;
    writeText(dir / "triangle.gltf", TriangleAsset{}.json());
    osg::ref_ptr<osg::Node> root = lumis::loadGltf((dir / "triangle.gltf").string());
    const auto geometries = geometriesOf(*root);
    ASSERT_EQ(geometries.size(), 2u); // one mesh, instanced by two nodes
    EXPECT_EQ(geometries[0].geometry, geometries[1].geometry);

    const auto worldOf = [](const PlacedGeometry& g, unsigned i) {
        const auto& positions = arrayAs<osg::Vec3Array>(g.geometry->getVertexArray());
        return osg::Vec3d(positions[i]) * g.to_world; // OSG: row vectors, v' = v · M
    };
    // glTF world of "Child": Rz(90°) p + (0.5, 0, 0) + (1, 2, 3); then Z-up (x, y, z) → (x, −z, y):
    // glTF's +Y (up) becomes +Z and its +Z (front) becomes −Y.
    const PlacedGeometry& child = underNode(geometries, "Child");
    expectNear(worldOf(child, 0), {1.5, -3.0, 2.0}, 1e-6, "Child p0");
    expectNear(worldOf(child, 1), {1.5, -3.0, 3.0}, 1e-6, "Child p1");
    expectNear(worldOf(child, 2), {0.5, -3.0, 2.0}, 1e-6, "Child p2");
    // "Trs": T · R · S with S = 3, R = 90° about +Y (x → −z), T = (0, 0, −2).
    const PlacedGeometry& trs = underNode(geometries, "Trs");
    expectNear(worldOf(trs, 0), {0.0, 2.0, 0.0}, 1e-6, "Trs p0");
    expectNear(worldOf(trs, 1), {0.0, 5.0, 0.0}, 1e-6, "Trs p1");
    expectNear(worldOf(trs, 2), {0.0, 2.0, 3.0}, 1e-6, "Trs p2");
    EXPECT_EQ(root->getName(), "TriangleScene");

    // Without the turn the glTF world comes out as it is.
    lumis::GltfLoadOptions y_up;
    y_up.z_up = false;
    const auto raw = geometriesOf(*lumis::loadGltf((dir / "triangle.gltf").string(), y_up));
    expectNear(worldOf(underNode(raw, "Child"), 1), {1.5, 3.0, 3.0}, 1e-6, "Child p1, Y up");
}

TEST(GltfLoader, MissingNormalsAndTangentsAreComputedInClosedForm) {
    TempDir dir;
    writeText(dir / "triangle.gltf", TriangleAsset{}.json());
    const auto geometries = geometriesOf(*lumis::loadGltf((dir / "triangle.gltf").string()));
    const osg::Geometry& g = *geometries[0].geometry;
    const auto* normals = dynamic_cast<const osg::Vec3Array*>(g.getNormalArray());
    const auto* tangents = dynamic_cast<const osg::Vec4Array*>(g.getVertexAttribArray(lumis::kTangentAttribute));
    ASSERT_TRUE(normals && tangents);
    ASSERT_EQ(normals->size(), 3u);
    ASSERT_EQ(tangents->size(), 3u);
    // Counter-clockwise in the xy plane: n = +Z. With UVs (0,0), (1,1), (−1,1):
    // dP/du = (1/2, −1/2, 0), dP/dv = (1/2, 1/2, 0). The tangent is dP/du normalised; glTF's
    // bitangent cross(n, t) · w = (1, 1, 0)/√2 · w must point along −dP/dv, so w = −1.
    const float r = static_cast<float>(1.0 / std::sqrt(2.0));
    for (unsigned i = 0; i < 3; ++i) {
        expectNear((*normals)[i], {0.0, 0.0, 1.0}, 1e-6, "normal");
        expectNear(osg::Vec3((*tangents)[i].x(), (*tangents)[i].y(), (*tangents)[i].z()), {r, -r, 0.0}, 1e-6, "tangent");
        EXPECT_EQ((*tangents)[i].w(), -1.0f);
    }

    lumis::GltfLoadOptions no_tangents;
    no_tangents.generate_tangents = false;
    const auto plain = geometriesOf(*lumis::loadGltf((dir / "triangle.gltf").string(), no_tangents));
    EXPECT_EQ(plain[0].geometry->getVertexAttribArray(lumis::kTangentAttribute), nullptr);
}

// Interleaved vertices (byteStride 16): float positions and normalized u16 UVs; u8 indices.
TEST(GltfLoader, ReadsStridedNormalizedAccessorsAndByteIndices) {
    std::vector<unsigned char> buffer;
    const std::uint16_t half = 32768, full = 65535;
    append<float>(buffer, {0, 0, 0});
    append<std::uint16_t>(buffer, {0, 0});
    append<float>(buffer, {1, 0, 0});
    append<std::uint16_t>(buffer, {full, half});
    append<float>(buffer, {0, 0, 1});
    append<std::uint16_t>(buffer, {half, full});
    append<std::uint8_t>(buffer, {0, 2, 1, 0});
    const std::string json = R"({"asset": {"version": "2.0"}, "scenes": [{"nodes": [0]}],
  "nodes": [{"mesh": 0}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "indices": 2}]}],
  "accessors": [
    {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"},
    {"bufferView": 0, "byteOffset": 12, "componentType": 5123, "normalized": true, "count": 3, "type": "VEC2"},
    {"bufferView": 1, "componentType": 5121, "count": 3, "type": "SCALAR"}],
  "bufferViews": [{"buffer": 0, "byteLength": 48, "byteStride": 16}, {"buffer": 0, "byteOffset": 48, "byteLength": 3}],
  "buffers": [{"byteLength": 52, "uri": "data:application/octet-stream;base64,)" +
                             base64(buffer) + R"("}]})";
    TempDir dir;
    writeText(dir / "strided.gltf", json);
    lumis::GltfLoadOptions y_up;
    y_up.z_up = false;
    const auto geometries = geometriesOf(*lumis::loadGltf((dir / "strided.gltf").string(), y_up));
    ASSERT_EQ(geometries.size(), 1u);
    const osg::Geometry& g = *geometries[0].geometry;
    const auto& positions = arrayAs<osg::Vec3Array>(g.getVertexArray());
    const auto& uvs = arrayAs<osg::Vec2Array>(g.getTexCoordArray(0));
    expectNear(positions[2], {0.0, 0.0, 1.0}, 0.0, "p2");
    EXPECT_FLOAT_EQ(uvs[1].x(), 1.0f);
    EXPECT_FLOAT_EQ(uvs[1].y(), 32768.0f / 65535.0f);
    EXPECT_FLOAT_EQ(uvs[2].y(), 1.0f);
    const auto* elements = dynamic_cast<const osg::DrawElementsUByte*>(g.getPrimitiveSet(0));
    ASSERT_TRUE(elements);
    ASSERT_EQ(elements->size(), 3u);
    EXPECT_EQ((*elements)[1], 2u);
    // (0,0,0), (0,0,1), (1,0,0) counter-clockwise seen from +Y: the computed normal is +Y.
    expectNear(arrayAs<osg::Vec3Array>(g.getNormalArray())[0], {0.0, 1.0, 0.0}, 1e-6, "normal");
}

// A 2×1 PNG (red, green) as base colour and as normal map: decoded pixels in OSG images, the
// colour texture sRGB on unit 0, the normal map linear on unit 1.
TEST(GltfLoader, TexturesCarryTheDecodedPixels) {
    cv::Mat pixels(1, 2, CV_8UC3);
    pixels.at<cv::Vec3b>(0, 0) = {0, 0, 255}; // OpenCV is BGR: red
    pixels.at<cv::Vec3b>(0, 1) = {0, 255, 0}; // green
    std::vector<unsigned char> png;
    ASSERT_TRUE(cv::imencode(".png", pixels, png));
    std::string json = TriangleAsset{}.json();
    json.insert(json.find("\"meshes\""), R"("materials": [{"name": "painted",
    "pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}, "normalTexture": {"index": 1}}],
  "textures": [{"source": 0, "sampler": 0}, {"source": 0}],
  "samplers": [{"magFilter": 9728, "wrapS": 33071}],
  "images": [{"uri": "data:image/png;base64,)" + base64(png) + R"("}],
  )");
    json.insert(json.find("\"indices\": 2"), R"("material": 0, )");
    TempDir dir;
    writeText(dir / "painted.gltf", json);
    const auto geometries = geometriesOf(*lumis::loadGltf((dir / "painted.gltf").string()));
    const osg::StateSet* state = geometries[0].geometry->getStateSet();
    ASSERT_TRUE(state);
    EXPECT_EQ(state->getName(), "painted");
    const auto* colour = dynamic_cast<const osg::Texture2D*>(state->getTextureAttribute(0, osg::StateAttribute::TEXTURE));
    const auto* normal = dynamic_cast<const osg::Texture2D*>(state->getTextureAttribute(1, osg::StateAttribute::TEXTURE));
    ASSERT_TRUE(colour && normal && colour->getImage() && normal->getImage());
    const osg::Image& image = *colour->getImage();
    ASSERT_EQ(image.s(), 2);
    ASSERT_EQ(image.t(), 1);
    const unsigned char* first = image.data(0, 0);
    const unsigned char* second = image.data(1, 0);
    EXPECT_EQ(first[0], 255);
    EXPECT_EQ(first[1], 0);
    EXPECT_EQ(second[1], 255);
    EXPECT_EQ(colour->getInternalFormat(), static_cast<GLint>(GL_SRGB8_ALPHA8));
    EXPECT_NE(normal->getInternalFormat(), static_cast<GLint>(GL_SRGB8_ALPHA8));
    EXPECT_EQ(colour->getFilter(osg::Texture::MAG_FILTER), osg::Texture::NEAREST);
    EXPECT_EQ(colour->getWrap(osg::Texture::WRAP_S), osg::Texture::CLAMP_TO_EDGE);
}

// ---------------------------------------------------------------------------------------------
// Broken input: lumis::Error naming the file, never a crash or an out-of-bounds read.

TEST(GltfLoaderErrors, MissingFile) {
    TempDir dir;
    expectErrorNaming(dir / "nowhere.glb", "does not exist");
}

TEST(GltfLoaderErrors, GlbTruncatedToHalf) {
    std::vector<char> bytes = readBytes(modelPath("sphere.glb"));
    ASSERT_GT(bytes.size(), 1000u);
    bytes.resize(bytes.size() / 2);
    TempDir dir;
    writeBytes(dir / "half_sphere.glb", bytes);
    expectErrorNaming(dir / "half_sphere.glb", "truncated");
}

TEST(GltfLoaderErrors, RandomBytesAsGlbAndAsGltf) {
    std::mt19937 random(1234);
    std::vector<char> bytes(4096);
    for (char& b : bytes) b = static_cast<char>(random() & 0xffu);
    TempDir dir;
    writeBytes(dir / "noise.glb", bytes);
    writeBytes(dir / "noise.gltf", bytes);
    expectErrorNaming(dir / "noise.glb");
    expectErrorNaming(dir / "noise.gltf");
    // Random bytes behind a valid GLB header and JSON chunk length.
    std::memcpy(bytes.data(), "glTF", 4);
    writeBytes(dir / "noise_magic.glb", bytes);
    expectErrorNaming(dir / "noise_magic.glb");
}

TEST(GltfLoaderErrors, AccessorPastTheEndOfItsBufferView) {
    TriangleAsset asset;
    asset.position_count = 100;
    TempDir dir;
    writeText(dir / "long_accessor.gltf", asset.json());
    expectErrorNaming(dir / "long_accessor.gltf", "accessor 0");
}

TEST(GltfLoaderErrors, BufferViewPastTheEndOfItsBuffer) {
    TriangleAsset asset;
    asset.view0_length = 1000;
    asset.position_count = 80;
    TempDir dir;
    writeText(dir / "long_view.gltf", asset.json());
    expectErrorNaming(dir / "long_view.gltf", "past the end of its buffer");
}

TEST(GltfLoaderErrors, IndexOutOfRange) {
    TriangleAsset asset;
    asset.last_index = 7;
    TempDir dir;
    writeText(dir / "bad_index.gltf", asset.json());
    expectErrorNaming(dir / "bad_index.gltf", "index 2 is 7");
}

TEST(GltfLoaderErrors, NodeCycleAndMissingChild) {
    TriangleAsset cycle;
    cycle.child_children = R"(, "children": [0])";
    TempDir dir;
    writeText(dir / "cycle.gltf", cycle.json());
    expectErrorNaming(dir / "cycle.gltf", "cycle");
    TriangleAsset dangling;
    dangling.child_children = R"(, "children": [42])";
    writeText(dir / "dangling.gltf", dangling.json());
    expectErrorNaming(dir / "dangling.gltf", "node 42");
}

TEST(GltfLoaderErrors, MissingExternalBuffer) {
    const std::string json = R"({"asset": {"version": "2.0"}, "scenes": [{"nodes": []}],
  "buffers": [{"byteLength": 64, "uri": "absent.bin"}]})";
    TempDir dir;
    writeText(dir / "external.gltf", json);
    expectErrorNaming(dir / "external.gltf", "absent.bin");
}

// Digits of the JSON chunk changed at random keep the JSON valid but point offsets, counts,
// indices and strides anywhere: each file must load or throw lumis::Error (run under ASan, this
// is also the out-of-bounds check).
TEST(GltfLoaderErrors, RandomlyRenumberedFilesLoadOrThrowLumisError) {
    const std::vector<char> original = readBytes(modelPath("torus.glb"));
    std::uint32_t json_length = 0;
    std::memcpy(&json_length, original.data() + 12, 4);
    ASSERT_LT(20 + json_length, original.size());
    std::vector<std::size_t> digits;
    for (std::size_t i = 20; i < 20 + json_length; ++i) {
        if (original[i] >= '0' && original[i] <= '9') digits.push_back(i);
    }
    std::mt19937 random(42);
    TempDir dir;
    int errors = 0;
    for (int trial = 0; trial < 300; ++trial) {
        std::vector<char> bytes = original;
        for (int k = 0; k < 1 + trial % 3; ++k) {
            bytes[digits[random() % digits.size()]] = static_cast<char>('0' + random() % 10);
        }
        writeBytes(dir / "renumbered.glb", bytes);
        try {
            lumis::loadGltf((dir / "renumbered.glb").string());
        } catch (const lumis::Error&) {
            ++errors;
        }
    }
    EXPECT_GT(errors, 30); // most changes hit lengths, offsets or counts
}

// ---------------------------------------------------------------------------------------------
// The osgDB plug-in: `osgviewer model.glb` (with OSG_LIBRARY_PATH=<build>/osgPlugins).

std::string pluginFile(const std::string& extension) {
    // OSG asks for "osgPlugins-<version>/osgdb_<ext>.so" and, failing that, the bare file name.
    const fs::path name = osgDB::Registry::instance()->createLibraryNameForExtension(extension);
    return (fs::path(LUMIS_OSG_PLUGIN_DIR) / name.filename()).string();
}

void usePluginDir() {
    auto& paths = osgDB::Registry::instance()->getLibraryFilePathList();
    if (paths.empty() || paths.front() != LUMIS_OSG_PLUGIN_DIR) paths.push_front(LUMIS_OSG_PLUGIN_DIR);
}

TEST(GltfPlugin, ReadsGlbAndGltfByExtension) {
    if (!fs::exists(pluginFile("gltf"))) GTEST_SKIP() << "plug-in not built: " << pluginFile("gltf");
    usePluginDir();
    // OSG looks for osgdb_<extension>.so: .glb needs its own name for the plug-in (a link to
    // osgdb_gltf.so), or a fresh `osgviewer model.glb` finds nothing.
    EXPECT_TRUE(fs::exists(pluginFile("glb"))) << pluginFile("glb") << " is missing";
    osg::ref_ptr<osg::Node> sphere = osgDB::readRefNodeFile(modelPath("sphere.glb"));
    ASSERT_TRUE(sphere);
    osg::ComputeBoundsVisitor bounds;
    sphere->accept(bounds);
    EXPECT_NEAR(bounds.getBoundingBox().zMin(), 0.0, 1e-3);

    TempDir dir;
    writeText(dir / "triangle.gltf", TriangleAsset{}.json());
    EXPECT_TRUE(osgDB::readRefNodeFile((dir / "triangle.gltf").string()));
}

TEST(GltfPlugin, CorruptFileGivesNullAndAMessageNotACrash) {
    if (!fs::exists(pluginFile("gltf"))) GTEST_SKIP() << "plug-in not built: " << pluginFile("gltf");
    usePluginDir();
    TempDir dir;
    writeText(dir / "broken.gltf", "{ this is not json");
    EXPECT_FALSE(osgDB::readRefNodeFile((dir / "broken.gltf").string()));
    const osgDB::ReaderWriter::ReadResult result =
        osgDB::Registry::instance()->readNode((dir / "broken.gltf").string(), nullptr);
    EXPECT_FALSE(result.success());
    EXPECT_NE(result.message().find("broken.gltf"), std::string::npos) << result.message();

    TriangleAsset asset;
    asset.last_index = 9;
    writeText(dir / "bad_index.gltf", asset.json());
    EXPECT_FALSE(osgDB::readRefNodeFile((dir / "bad_index.gltf").string()));
}

} // namespace
