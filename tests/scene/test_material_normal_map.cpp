// The normal map reaches the shader (issue 11: NORMAL_MAP read unit 0, the base colour, because
// u_normal_map was never set, and the loader put the normal texture on the shadow map's unit).
// data/models/normal_mapped.glb (data/models/normal_mapped_generator.py) is a tile of 4 x 4
// bumps with a red/green checkerboard base colour, lit by a grazing light, rendered in lambert
// with NORMAL_MAP and compared with data/golden/normal_mapped.png (LUMIS_UPDATE_GOLDENS=1
// rewrites it; look at it). Then, without a golden: the bumps change the shading; without the
// base colour texture nothing changes; without the normal texture it is the flat tile.
#include <lumis/core/environment/spherical_harmonics.hpp>
#include <lumis/core/lights/light_estimate.hpp>
#include <lumis/scene/gltf/gltf_loader.hpp>
#include <lumis/scene/materials/material_program.hpp>
#include <lumis/scene/materials/shader_interface.hpp>
#include <lumis/scene/nodes/light_rig.hpp>
#include <lumis/scene/render/offscreen_renderer.hpp>
#include "support/gltf_test_assets.hpp"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdlib>
#include <set>
#include <string>

namespace {

using lumis::test::geometriesOf;
using lumis::test::modelPath;

enum class Strip { Nothing, BaseColorTexture, NormalTexture };

// The tile rendered in lambert (192², BGR), with `defines`, after removing `strip` from it.
cv::Mat renderTile(const std::set<std::string>& defines, Strip strip = Strip::Nothing)
{
    const auto library = lumis::loadMaterialLibrary(std::string(LUMIS_SOURCE_DIR) + "/materials");
    const lumis::MaterialDefinition& lambert = library.at("lambert");

    lumis::LightEstimate estimate;
    lumis::Light light; // low, from −x: bumps are lit on one side, dark on the other
    light.direction = glm::normalize(glm::dvec3(-1.0, 0.25, 0.45));
    light.irradiance_rgb = {2.5, 2.5, 2.5};
    estimate.lights = {light};
    estimate.ambient_sh.coefficients[0] = glm::dvec3(0.15); // a dim uniform ambient
    osg::ref_ptr<lumis::LightRig> rig = new lumis::LightRig;
    rig->setEstimate(estimate);
    const osg::Vec3 eye(0.0f, -0.32f, 0.5f);
    rig->getOrCreateStateSet()->addUniform(new osg::Uniform("u_camera_position", eye));

    osg::ref_ptr<osg::Node> tile = lumis::loadGltf(modelPath("normal_mapped.glb"));
    for (const auto& placed : geometriesOf(*tile)) {
        osg::StateSet* state = placed.geometry->getStateSet();
        if (strip == Strip::BaseColorTexture) state->removeTextureAttribute(lumis::kBaseColorTextureUnit, osg::StateAttribute::TEXTURE);
        if (strip == Strip::NormalTexture) state->removeTextureAttribute(lumis::kNormalMapTextureUnit, osg::StateAttribute::TEXTURE);
    }
    tile->getOrCreateStateSet()->setAttributeAndModes(lumis::buildProgram(lambert, defines));
    lumis::applyParameters(*tile->getOrCreateStateSet(), lambert, {});
    rig->addChild(tile);

    lumis::OffscreenRenderer renderer(192, 192);
    renderer.setClearColor(osg::Vec4(0.25f, 0.25f, 0.3f, 1.0f));
    renderer.setScene(rig.get());
    renderer.setCamera(osg::Matrixd::lookAt(eye, osg::Vec3(0.0f, 0.0f, 0.0f), osg::Vec3(0.0f, 0.0f, 1.0f)),
                       osg::Matrixd::perspective(40.0, 1.0, 0.05, 10.0));
    const cv::Mat rgba = renderer.renderRgba8();
    cv::Mat bgr;
    cv::cvtColor(rgba, bgr, cv::COLOR_RGBA2BGR);
    return bgr;
}

double meanDifference(const cv::Mat& a, const cv::Mat& b)
{
    cv::Mat diff;
    cv::absdiff(a, b, diff);
    return cv::mean(diff.reshape(1))[0];
}

// The centre of the image, all on the tile.
cv::Mat centre(const cv::Mat& image) { return image(cv::Rect(64, 64, 64, 64)); }

TEST(NormalMap, BumpyTileMatchesTheGoldenImage)
{
    const cv::Mat bgr = renderTile({"NORMAL_MAP"});
    const std::string golden = std::string(LUMIS_DATA_DIR) + "/golden/normal_mapped.png";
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
    // The same tolerances as the material goldens (rasterisers differ a little at edges).
    EXPECT_LE(mean_difference, 1.5);
    EXPECT_LE(max_difference, 64.0);
}

TEST(NormalMap, BumpsChangeTheShadingAndTheBaseColourDoesNot)
{
    const cv::Mat bumpy = renderTile({"NORMAL_MAP"});
    const cv::Mat flat = renderTile({});
    // Flat: one normal, one colour over the centre. Bumpy: lit and shaded sides of each bump.
    cv::Scalar mean, flat_deviation, bumpy_deviation;
    cv::meanStdDev(centre(flat), mean, flat_deviation);
    cv::meanStdDev(centre(bumpy), mean, bumpy_deviation);
    EXPECT_LT(flat_deviation[1], 2.0);
    EXPECT_GT(bumpy_deviation[1], 15.0);
    EXPECT_GT(meanDifference(centre(bumpy), centre(flat)), 5.0);

    // The base colour (a red/green checkerboard) is not what the shader reads as its normal:
    // taking it away changes nothing (lambert's colour is u_albedo).
    EXPECT_LT(meanDifference(renderTile({"NORMAL_MAP"}, Strip::BaseColorTexture), bumpy), 0.5);
    // Without its normal texture the tile reads the flat normal applyParameters binds: the same
    // image as without NORMAL_MAP, not whatever another unit holds.
    EXPECT_LT(meanDifference(renderTile({"NORMAL_MAP"}, Strip::NormalTexture), flat), 0.5);
}

TEST(NormalMap, EveryTextureHasItsOwnUnitAndSampler)
{
    const std::set<unsigned> units = {lumis::kBaseColorTextureUnit, lumis::kShadowMapTextureUnit,
                                      lumis::kNormalMapTextureUnit, lumis::kMetallicRoughnessTextureUnit,
                                      lumis::kEnvironmentTextureUnit, lumis::kLocalSampleTextureUnit};
    EXPECT_EQ(units.size(), 6u);
    osg::ref_ptr<osg::Node> tile = lumis::loadGltf(modelPath("normal_mapped.glb"));
    const auto all = geometriesOf(*tile);
    ASSERT_EQ(all.size(), 1u);
    const osg::StateSet* state = all[0].geometry->getStateSet();
    ASSERT_NE(state, nullptr);
    EXPECT_NE(state->getTextureAttribute(lumis::kBaseColorTextureUnit, osg::StateAttribute::TEXTURE), nullptr);
    EXPECT_NE(state->getTextureAttribute(lumis::kNormalMapTextureUnit, osg::StateAttribute::TEXTURE), nullptr);
    EXPECT_EQ(state->getTextureAttribute(lumis::kShadowMapTextureUnit, osg::StateAttribute::TEXTURE), nullptr);
    int unit = -1;
    ASSERT_NE(state->getUniform("u_normal_map"), nullptr);
    state->getUniform("u_normal_map")->get(unit);
    EXPECT_EQ(unit, static_cast<int>(lumis::kNormalMapTextureUnit));
    ASSERT_NE(state->getUniform("u_base_color_map"), nullptr);
    state->getUniform("u_base_color_map")->get(unit);
    EXPECT_EQ(unit, static_cast<int>(lumis::kBaseColorTextureUnit));
}

} // namespace
