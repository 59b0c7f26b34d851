// The environment probe on the GPU path: a cube map uploaded as an osg::TextureCubeMap and looked
// up by the material shaders with the documented world → cube rotation.
#include <lumis/core/environment/cube_map.hpp>
#include <lumis/core/error.hpp>
#include <lumis/scene/gltf/gltf_loader.hpp>
#include <lumis/scene/materials/material_program.hpp>
#include <lumis/scene/nodes/environment_probe.hpp>
#include <lumis/scene/render/offscreen_renderer.hpp>

#include <gtest/gtest.h>
#include <osg/Group>

#include <cmath>

namespace {

// A cube whose six faces have six different constant colours.
lumis::CubeMap colouredCube(int n)
{
    const cv::Vec3f colours[6] = {{0.8f, 0.1f, 0.1f}, {0.1f, 0.8f, 0.1f}, {0.1f, 0.1f, 0.8f},
                                  {0.8f, 0.8f, 0.1f}, {0.1f, 0.8f, 0.8f}, {0.8f, 0.1f, 0.8f}};
    lumis::CubeMap cube;
    cube.size = n;
    for (int f = 0; f < 6; ++f)
        cube.faces[static_cast<std::size_t>(f)] = cv::Mat(n, n, CV_32FC3, cv::Scalar(colours[f][0], colours[f][1], colours[f][2]));
    return cube;
}

int srgb8(float linear) { return static_cast<int>(std::lround(255.0 * (linear <= 0.0031308f ? 12.92 * linear : 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055))); }

// A clear sphere (refraction, ior 1: light passes straight through) shows the environment
// behind it: the face the view direction hits.
cv::Vec4b seenThroughSphere(const lumis::CubeMap& cube, const osg::Vec3& eye)
{
    const auto library = lumis::loadMaterialLibrary(std::string(LUMIS_SOURCE_DIR) + "/materials");
    const lumis::MaterialDefinition& refraction = library.at("refraction");
    osg::ref_ptr<osg::Node> sphere = lumis::loadGltf(std::string(LUMIS_DATA_DIR) + "/models/sphere.glb");
    osg::ref_ptr<osg::Group> root = new osg::Group;
    root->addChild(sphere);
    lumis::EnvironmentProbe probe;
    probe.update(cube);
    probe.apply(*root->getOrCreateStateSet());
    osg::StateSet* state = sphere->getOrCreateStateSet();
    state->setAttributeAndModes(lumis::buildProgram(refraction, {}));
    lumis::applyParameters(*state, refraction, lumis::resolveParameters(refraction, {{"ior", {1.0}}}, "test"));
    state->addUniform(new osg::Uniform("u_camera_position", eye));
    lumis::OffscreenRenderer renderer(64, 64);
    renderer.setScene(root.get());
    const osg::Vec3 centre(0.0f, 0.0f, 0.15f);
    const osg::Vec3 up = std::abs(eye.z() - centre.z()) > 0.5f ? osg::Vec3(0.0f, 1.0f, 0.0f) : osg::Vec3(0.0f, 0.0f, 1.0f);
    renderer.setCamera(osg::Matrixd::lookAt(eye, centre, up), osg::Matrixd::perspective(30.0, 1.0, 0.05, 10.0));
    return renderer.renderRgba8().at<cv::Vec4b>(32, 32);
}

void expectColour(const cv::Vec4b& pixel, const cv::Mat& face)
{
    const cv::Vec3f c = face.at<cv::Vec3f>(0, 0);
    for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(pixel[k], srgb8(c[k]), 3) << "channel " << k;
}

TEST(EnvironmentProbe, ShadersLookUpTheCubeInWorldDirections)
{
    const lumis::CubeMap cube = colouredCube(16);
    // Looking along world +Y (the panorama's centre) the sphere shows the cube's −Z face.
    expectColour(seenThroughSphere(cube, {0.0f, -1.0f, 0.15f}), cube.face(lumis::CubeFace::NegativeZ));
    // Looking along world −X: the −X face. Looking up (+Z): the +Y face (the ceiling).
    expectColour(seenThroughSphere(cube, {1.0f, 0.0f, 0.15f}), cube.face(lumis::CubeFace::NegativeX));
    expectColour(seenThroughSphere(cube, {0.0f, 0.0f, -1.0f}), cube.face(lumis::CubeFace::PositiveY));
}

TEST(EnvironmentProbe, UploadsPrefilteredLevelsAsMipmapsAndRejectsBadCubes)
{
    lumis::PrefilteredCubeMap chain;
    for (int k = 0; k < 4; ++k)
        chain.levels.push_back(colouredCube(32 >> k));
    lumis::EnvironmentProbe probe;
    probe.update(chain.levels[0], &chain);
    EXPECT_EQ(probe.levels(), 4);
    ASSERT_NE(probe.texture()->getImage(0), nullptr);
    EXPECT_EQ(probe.texture()->getImage(0)->getNumMipmapLevels(), 4u);
    osg::ref_ptr<osg::StateSet> state = new osg::StateSet;
    probe.apply(*state);
    float max_lod = 0.0f;
    state->getUniform("u_environment_max_lod")->get(max_lod);
    EXPECT_EQ(max_lod, 3.0f);

    lumis::CubeMap bytes = colouredCube(8);
    for (cv::Mat& f : bytes.faces)
        f.convertTo(f, CV_8UC3, 255.0);
    EXPECT_THROW(probe.update(bytes), lumis::Error);
}

} // namespace
