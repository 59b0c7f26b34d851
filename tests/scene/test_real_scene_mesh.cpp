// The reconstructed real scene as a node: as a depth-only occluder it hides the virtual object
// behind it and draws nothing itself; coloured from the camera it shows the camera's colours
// where its vertices project; as a shadow receiver it carries the receive mask; bad triangles
// and frames are handled; a mesh written as .glb loads back in place.
#include <lumis/core/error.hpp>
#include <lumis/scene/gltf/gltf_loader.hpp>
#include <lumis/scene/gltf/gltf_mesh_writer.hpp>
#include <lumis/scene/materials/material_definition.hpp>
#include <lumis/scene/materials/material_program.hpp>
#include <lumis/scene/nodes/light_rig.hpp>
#include <lumis/scene/nodes/real_scene_mesh.hpp>
#include <lumis/scene/nodes/shadow_maps.hpp>
#include <lumis/scene/render/offscreen_renderer.hpp>
#include <lumis/scene/render/pinhole_projection.hpp>
#include "support/synthetic_panorama.hpp"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <osg/ComputeBoundsVisitor>
#include <osg/Group>
#include <osg/MatrixTransform>
#include <osg/Material>

#include <cmath>
#include <filesystem>
#include <string>

namespace {

const std::string kSphere = std::string(LUMIS_DATA_DIR) + "/models/sphere.glb";

// 128×96 camera at (0, −1.5, 0.15) looking along +Y (image up = +Z).
lumis::PinholeCamera frontCamera()
{
    lumis::PinholeCamera c;
    c.width = 128;
    c.height = 96;
    c.fx = c.fy = 120.0;
    c.cx = 63.5;
    c.cy = 47.5;
    // Rows of R (world → camera): x_cam = +X, y_cam (down) = −Z, z_cam (forward) = +Y.
    c.rotation = glm::transpose(glm::dmat3(glm::dvec3(1, 0, 0), glm::dvec3(0, 0, -1), glm::dvec3(0, 1, 0)));
    c.translation = -(c.rotation * glm::dvec3(0.0, -1.5, 0.15));
    return c;
}

// A vertical quad at y = y0 covering x ∈ [x0, x1], z ∈ [−1, 1], facing −Y (the camera).
lumis::Mesh wall(double x0, double x1, double y0)
{
    lumis::Mesh m;
    m.vertices = {{x0, y0, -1.0}, {x1, y0, -1.0}, {x1, y0, 1.0}, {x0, y0, 1.0}};
    m.triangles = {{{0, 1, 2}}, {{0, 2, 3}}};
    return m;
}

cv::Mat render(osg::Node* scene, const lumis::PinholeCamera& camera)
{
    lumis::OffscreenRenderer renderer(camera.width, camera.height);
    renderer.setScene(scene);
    osg::Matrixd view, projection;
    lumis::cameraMatrices(camera, camera.width, camera.height, view, projection);
    renderer.setCamera(view, projection);
    renderer.setClearColor(osg::Vec4(0.0f, 0.0f, 1.0f, 1.0f));
    return renderer.renderRgbaFloat();
}

int countNotClear(const cv::Mat& rgba, int x0, int x1)
{
    int n = 0;
    for (int y = 0; y < rgba.rows; ++y)
        for (int x = x0; x < x1; ++x) {
            const cv::Vec4f p = rgba.at<cv::Vec4f>(y, x);
            n += (std::abs(p[0]) > 1e-3f || std::abs(p[2] - 1.0f) > 1e-3f) ? 1 : 0;
        }
    return n;
}

TEST(RealSceneMesh, AnOccluderHidesTheVirtualObjectBehindItAndDrawsNothing)
{
    const lumis::PinholeCamera camera = frontCamera();
    osg::ref_ptr<osg::Group> scene = new osg::Group;
    scene->addChild(lumis::loadGltf(kSphere)); // radius 0.15 at the origin, fixed-function lit
    const cv::Mat alone = render(scene.get(), camera);
    const int left = countNotClear(alone, 0, 64), right = countNotClear(alone, 64, 128);
    ASSERT_GT(left, 200);
    ASSERT_GT(right, 200);

    // A real wall in front of the sphere's left half (x < 0, at y = −0.5).
    osg::ref_ptr<lumis::RealSceneMesh> occluder = new lumis::RealSceneMesh(lumis::RealMeshRole::Occluder);
    occluder->setMesh(wall(-1.0, 0.0, -0.5));
    EXPECT_EQ(occluder->triangleCount(), 2);
    scene->addChild(occluder);
    const cv::Mat hidden = render(scene.get(), camera);
    EXPECT_EQ(countNotClear(hidden, 0, 63), 0) << "the sphere behind the real wall, and the wall itself, must not be drawn";
    EXPECT_EQ(countNotClear(hidden, 65, 128), countNotClear(alone, 65, 128)); // the right half is untouched
}

TEST(RealSceneMesh, CameraColouredVerticesTakeTheFramesColours)
{
    const lumis::PinholeCamera camera = frontCamera();
    cv::Mat frame(camera.height, camera.width, CV_32FC3);
    for (int y = 0; y < frame.rows; ++y)
        for (int x = 0; x < frame.cols; ++x)
            frame.at<cv::Vec3f>(y, x) = cv::Vec3f(static_cast<float>(x) / 127.0f, static_cast<float>(y) / 95.0f, 0.25f);
    osg::ref_ptr<lumis::RealSceneMesh> mesh = new lumis::RealSceneMesh(lumis::RealMeshRole::CameraColoured);
    lumis::Mesh m;
    m.vertices = {{-0.3, 0.0, -0.15}, {0.3, 0.0, -0.15}, {0.3, 0.0, 0.45}, {-0.3, 0.0, 0.45}}; // inside the view
    m.triangles = {{{0, 1, 2}}, {{0, 2, 3}}};
    m.vertices.push_back({0.0, -3.0, 0.0}); // behind the camera: keeps its colour
    m.triangles.push_back({{0, 1, 4}});
    mesh->setMesh(m);
    EXPECT_EQ(mesh->colourFromCamera(frame, camera), 4);
    const cv::Mat image = render(mesh.get(), camera);
    // The quad's centre projects to the principal point: the frame's colour there.
    const cv::Vec4f centre = image.at<cv::Vec4f>(47, 63);
    EXPECT_NEAR(centre[0], 63.0f / 127.0f, 0.03f);
    EXPECT_NEAR(centre[1], 47.0f / 95.0f, 0.03f);
    EXPECT_NEAR(centre[2], 0.25f, 0.01f);

    EXPECT_THROW(mesh->colourFromCamera(cv::Mat(10, 10, CV_32FC3), camera), lumis::Error);
    EXPECT_THROW(mesh->colourFromCamera(cv::Mat(96, 128, CV_32FC1), camera), lumis::Error);
}

TEST(RealSceneMesh, ShadowReceiverMaskAndBadTriangles)
{
    osg::ref_ptr<lumis::RealSceneMesh> floor = new lumis::RealSceneMesh(lumis::RealMeshRole::ShadowReceiver);
    EXPECT_EQ(floor->getNodeMask(), lumis::kReceivesShadowMask);
    lumis::Mesh m = wall(0.0, 1.0, 0.0);
    m.triangles.push_back({{0, 1, 7}});   // index out of range
    m.triangles.push_back({{-1, 1, 2}});
    floor->setMesh(m);
    EXPECT_EQ(floor->triangleCount(), 2);
    EXPECT_EQ(floor->skippedTriangles(), 2);
    floor->setMesh(lumis::Mesh{}); // empty: nothing to draw, no crash
    EXPECT_EQ(floor->triangleCount(), 0);
    EXPECT_EQ(floor->vertexCount(), 0);
}

} // namespace

namespace {

// A reconstructed mesh written as .glb reads back through the glTF loader where it was (Z up).
TEST(GltfMeshWriter, AWrittenMeshLoadsBackInPlace)
{
    lumis::Mesh m;
    m.vertices = {{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, {0.0, 2.0, 0.0}, {0.0, 0.0, 3.0}};
    m.triangles = {{{0, 2, 1}}, {{0, 1, 3}}, {{0, 3, 2}}, {{1, 2, 3}}};
    const std::string path = (std::filesystem::temp_directory_path() / "lumis_real_scene_test.glb").string();
    lumis::writeMeshGlb(path, m);
    osg::ref_ptr<osg::Node> node = lumis::loadGltf(path);
    osg::ComputeBoundsVisitor bounds;
    node->accept(bounds);
    const osg::BoundingBox& b = bounds.getBoundingBox();
    EXPECT_NEAR(b.xMax(), 1.0, 1e-6);
    EXPECT_NEAR(b.yMax(), 2.0, 1e-6); // +Y stays +Y, +Z stays +Z through the Y-up file
    EXPECT_NEAR(b.zMax(), 3.0, 1e-6);
    EXPECT_NEAR(b.zMin(), 0.0, 1e-6);
    std::filesystem::remove(path);

    m.triangles.push_back({{0, 1, 9}});
    EXPECT_THROW(lumis::writeMeshGlb(path, m), lumis::Error);
}

} // namespace

namespace {

// A reconstructed floor as a shadow receiver: the sphere resting on it, lit from 30° off the
// zenith towards +X, darkens it on the −X side (no ambient: the shadow is black).
TEST(RealSceneMesh, AReconstructedFloorReceivesTheVirtualObjectsShadow)
{
    const auto library = lumis::loadMaterialLibrary(std::string(LUMIS_SOURCE_DIR) + "/materials");
    const lumis::MaterialDefinition& lambert = library.at("lambert");
    osg::ref_ptr<lumis::LightRig> rig = new lumis::LightRig;
    osg::ref_ptr<lumis::ShadowMaps> shadows = new lumis::ShadowMaps(rig.get());
    shadows->setTileSize(1024);
    rig->addChild(shadows);
    rig->getOrCreateStateSet()->addUniform(new osg::Uniform("u_camera_position", osg::Vec3(0, 0, 3)));
    rig->getOrCreateStateSet()->addUniform(new osg::Uniform("u_linear_output", true));

    osg::ref_ptr<osg::MatrixTransform> sphere = new osg::MatrixTransform(osg::Matrixd::translate(0.0, 0.0, 0.15));
    sphere->addChild(lumis::loadGltf(kSphere));
    sphere->setNodeMask(lumis::kCastsShadowMask | lumis::kReceivesShadowMask);
    sphere->getOrCreateStateSet()->setAttributeAndModes(lumis::buildProgram(lambert, {"SHADOWS"}));
    lumis::applyParameters(*sphere->getOrCreateStateSet(), lambert, lumis::resolveParameters(lambert, {}, "test"));

    // The floor as reconstruction delivers it: a triangulated grid, not a hand-made quad.
    lumis::Mesh floor_mesh;
    const int n = 9;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
            floor_mesh.vertices.push_back({-1.0 + 2.0 * i / (n - 1), -1.0 + 2.0 * j / (n - 1), 0.0});
    for (int j = 0; j + 1 < n; ++j)
        for (int i = 0; i + 1 < n; ++i) {
            const int a = j * n + i;
            floor_mesh.triangles.push_back({{a, a + 1, a + n + 1}});
            floor_mesh.triangles.push_back({{a, a + n + 1, a + n}});
        }
    osg::ref_ptr<lumis::RealSceneMesh> floor = new lumis::RealSceneMesh(lumis::RealMeshRole::ShadowReceiver);
    floor->setMesh(floor_mesh);
    floor->getOrCreateStateSet()->setAttributeAndModes(lumis::buildProgram(lambert, {"SHADOWS"}));
    lumis::applyParameters(*floor->getOrCreateStateSet(), lambert, lumis::resolveParameters(lambert, {}, "test"));
    shadows->addChild(sphere);
    shadows->addChild(floor);
    lumis::LightEstimate estimate;
    estimate.lights = {lumis::test::makeLight(glm::normalize(glm::dvec3(0.5, 0.0, 0.866)), 3.0)};
    rig->setEstimate(estimate);

    // Straight down from 3 m: x_cam = +X, y_cam = −Y, z_cam = −Z.
    lumis::PinholeCamera camera;
    camera.width = 128;
    camera.height = 96;
    camera.fx = camera.fy = 200.0;
    camera.cx = 63.5;
    camera.cy = 47.5;
    camera.rotation = glm::transpose(glm::dmat3(glm::dvec3(1, 0, 0), glm::dvec3(0, -1, 0), glm::dvec3(0, 0, -1)));
    camera.translation = -(camera.rotation * glm::dvec3(0.0, 0.0, 3.0));
    const cv::Mat image = render(rig.get(), camera);
    const auto at = [&](double x) { // the floor point (x, 0, 0) in the image
        return image.at<cv::Vec4f>(48, static_cast<int>(std::lround(200.0 * x / 3.0 + 63.5)))[0];
    };
    const float lit = at(0.6), shadow = at(-0.21);
    EXPECT_GT(lit, 0.1f);
    EXPECT_LT(shadow, 0.2f * lit) << "the floor behind the sphere must be in its shadow";
    EXPECT_GT(at(0.3), 0.8f * lit); // the lit side of the sphere's foot is not
}

} // namespace
