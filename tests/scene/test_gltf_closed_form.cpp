// lumis::loadGltf on hand-written files with closed-form answers: node matrices, TRS and the Z-up
// turn, computed normals and tangents, strided normalized accessors, and decoded textures.
#include <lumis/scene/gltf/gltf_loader.hpp>
#include <lumis/scene/materials/shader_interface.hpp>
#include "support/gltf_test_assets.hpp"
#include "support/temp_dir.hpp"

#include <gtest/gtest.h>
#include <osg/Geometry>
#include <osg/Texture2D>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace {

using namespace lumis::test;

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
// colour texture sRGB on kBaseColorTextureUnit, the normal map linear on kNormalMapTextureUnit.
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
    const auto* colour = dynamic_cast<const osg::Texture2D*>(state->getTextureAttribute(lumis::kBaseColorTextureUnit, osg::StateAttribute::TEXTURE));
    const auto* normal = dynamic_cast<const osg::Texture2D*>(state->getTextureAttribute(lumis::kNormalMapTextureUnit, osg::StateAttribute::TEXTURE));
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

} // namespace
