// Golden images: a glTF sphere in each material, lit by one light, the SH ambient and the cube
// map of forest.exr, rendered headless and compared with data/golden/<material>.png (mean and max
// difference). Regenerate (then look at them!) with LUMIS_UPDATE_GOLDENS=1.
#include <lumis/core/environment/cube_map_builder.hpp>
#include <lumis/core/environment/specular_prefilter.hpp>
#include <lumis/core/environment/spherical_harmonics.hpp>
#include <lumis/core/image/image_io.hpp>
#include <lumis/scene/gltf/gltf_loader.hpp>
#include <lumis/scene/materials/material_program.hpp>
#include <lumis/scene/nodes/environment_probe.hpp>
#include <lumis/scene/nodes/light_rig.hpp>
#include <lumis/scene/nodes/shadow_catcher.hpp>
#include <lumis/scene/nodes/shadow_maps.hpp>
#include <lumis/scene/render/offscreen_renderer.hpp>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <osg/Geode>
#include <osg/Geometry>

#include <cstdlib>
#include <filesystem>

namespace {

class MaterialGolden : public ::testing::TestWithParam<const char*> {};

TEST_P(MaterialGolden, SphereMatchesTheGoldenImage)
{
    const std::string name = GetParam();
    const auto library = lumis::loadMaterialLibrary(std::string(LUMIS_SOURCE_DIR) + "/materials");
    const lumis::MaterialDefinition& material = library.at(name);

    // The environment: forest.exr as SH ambient, a 64² cube and its GGX chain.
    const lumis::Panorama forest = lumis::loadPanorama(std::string(LUMIS_DATA_DIR) + "/environments/forest.exr");
    lumis::CubeMapBuilder builder;
    lumis::CubeMap cube;
    builder.build(forest, 64, lumis::CubeMapFormat::Float, cube);
    lumis::SpecularPrefilter prefilter;
    lumis::PrefilteredCubeMap chain;
    prefilter.build(cube, lumis::SpecularPrefilterOptions{5, 16}, chain);
    lumis::LightEstimate estimate;
    lumis::Light sun;
    sun.direction = glm::normalize(glm::dvec3(-0.4, -0.5, 0.77));
    sun.irradiance_rgb = {3.0, 2.8, 2.5};
    sun.shadow_softness = 0.1;
    estimate.lights = {sun};
    estimate.ambient_sh = lumis::projectToSh(forest.rgb);

    osg::ref_ptr<lumis::LightRig> rig = new lumis::LightRig;
    rig->setEstimate(estimate);
    lumis::EnvironmentProbe probe;
    probe.update(cube, &chain);
    probe.apply(*rig->getOrCreateStateSet());
    const osg::Vec3 eye(0.55f, -0.8f, 0.45f);
    rig->getOrCreateStateSet()->addUniform(new osg::Uniform("u_camera_position", eye));

    osg::ref_ptr<osg::Node> sphere = lumis::loadGltf(std::string(LUMIS_DATA_DIR) + "/models/sphere.glb");
    const lumis::MaterialDefinition& lambert = library.at("lambert");
    osg::ref_ptr<lumis::ShadowMaps> shadows = new lumis::ShadowMaps(rig.get());
    rig->addChild(shadows);
    if (name == "shadow_catcher") {
        // The catcher is the floor: the sphere (lambert) casts its shadow on it.
        shadows->addChild(lumis::makeShadowCatcher(material, 0.0, 3.0));
        sphere->getOrCreateStateSet()->setAttributeAndModes(lumis::buildProgram(lambert, {"SHADOWS"}));
        lumis::applyParameters(*sphere->getOrCreateStateSet(), lambert, {});
    } else {
        sphere->getOrCreateStateSet()->setAttributeAndModes(lumis::buildProgram(material, {}));
        lumis::applyParameters(*sphere->getOrCreateStateSet(), material, {});
    }
    sphere->setNodeMask(lumis::kCastsShadowMask | lumis::kReceivesShadowMask);
    shadows->addChild(sphere);

    lumis::OffscreenRenderer renderer(192, 192);
    renderer.setClearColor(osg::Vec4(0.25f, 0.25f, 0.3f, 1.0f));
    renderer.setScene(rig.get());
    renderer.setCamera(osg::Matrixd::lookAt(eye, osg::Vec3(0.0f, 0.0f, 0.12f), osg::Vec3(0.0f, 0.0f, 1.0f)),
                       osg::Matrixd::perspective(35.0, 1.0, 0.05, 10.0));
    renderer.renderRgba8(); // the shadow map of the first frame settles
    cv::Mat rgba = renderer.renderRgba8();
    cv::Mat bgr;
    cv::cvtColor(rgba, bgr, cv::COLOR_RGBA2BGR);

    const std::string golden = std::string(LUMIS_DATA_DIR) + "/golden/" + name + ".png";
    if (std::getenv("LUMIS_UPDATE_GOLDENS")) {
        cv::imwrite(golden, bgr);
        GTEST_SKIP() << "wrote " << golden;
    }
    const cv::Mat expected = cv::imread(golden, cv::IMREAD_COLOR);
    ASSERT_FALSE(expected.empty()) << "missing golden image " << golden;
    ASSERT_EQ(expected.size(), bgr.size());
    cv::Mat diff;
    cv::absdiff(expected, bgr, diff);
    double max_difference = 0.0;
    cv::minMaxLoc(diff.reshape(1), nullptr, &max_difference);
    const double mean_difference = cv::mean(diff.reshape(1))[0];
    RecordProperty("mean_difference", std::to_string(mean_difference));
    RecordProperty("max_difference", std::to_string(max_difference));
    // Rasterisers differ a little at edges and in PCF; the shading itself must match.
    EXPECT_LE(mean_difference, 1.5) << name;
    EXPECT_LE(max_difference, 64.0) << name;
    // Not a blank image: the sphere differs from the background.
    cv::Scalar mean, deviation;
    cv::meanStdDev(bgr, mean, deviation);
    EXPECT_GT(deviation[0] + deviation[1] + deviation[2], 10.0) << name;
}

INSTANTIATE_TEST_SUITE_P(Materials, MaterialGolden,
                         ::testing::Values("lambert", "blinn_phong", "fresnel", "refraction", "anisotropic", "shadow_catcher"));

} // namespace
