// lumis::loadGltf on the shipped models (placement, normals and tangents per vertex, tangents
// against Blender's, materials) and the osgdb_gltf plug-in that lets `osgviewer model.glb` read them.
#include <lumis/scene/gltf/gltf_loader.hpp>
#include "support/gltf_test_assets.hpp"
#include "support/temp_dir.hpp"

#include <gtest/gtest.h>
#include <osg/ComputeBoundsVisitor>
#include <osg/Geometry>
#include <osg/Material>
#include <osgDB/ReadFile>
#include <osgDB/Registry>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

using namespace lumis::test;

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
