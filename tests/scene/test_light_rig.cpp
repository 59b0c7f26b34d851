// The live light rig: stable slots as lights move, vanished lights switched off, and a lit glTF
// sphere rendered through the material library that follows the rig on the next frame.
#include <lumis/core/lights/light_estimate.hpp>
#include <lumis/scene/gltf/gltf_loader.hpp>
#include <lumis/scene/materials/material_definition.hpp>
#include <lumis/scene/materials/material_program.hpp>
#include <lumis/scene/nodes/light_rig.hpp>
#include <lumis/scene/render/offscreen_renderer.hpp>
#include "support/synthetic_panorama.hpp"

#include <gtest/gtest.h>
#include <osg/NodeVisitor>
#include <osgUtil/UpdateVisitor>

#include <cmath>

namespace {

using lumis::test::directionFromDegrees;

using lumis::test::makeLight;

void update(osg::Node& node)
{
    osgUtil::UpdateVisitor visitor;
    node.accept(visitor);
}

TEST(LightRig, SlotsFollowTheLightsAndVanishedLightsSwitchOff)
{
    osg::ref_ptr<lumis::LightRig> rig = new lumis::LightRig;
    lumis::LightEstimate a;
    a.lights = {makeLight(directionFromDegrees(0, 45), 3.0), makeLight(directionFromDegrees(90, 20), 1.0)};
    rig->setEstimate(a);
    update(*rig);
    ASSERT_EQ(rig->slotsOfLastEstimate().size(), 2u);
    const int first = rig->slotsOfLastEstimate()[0], second = rig->slotsOfLastEstimate()[1];
    EXPECT_NE(first, second);
    EXPECT_EQ(rig->mainSlot(), first);
    EXPECT_TRUE(rig->slotActive(first) && rig->slotActive(second));

    // Both move a little and swap strength: each keeps its slot.
    lumis::LightEstimate b;
    b.lights = {makeLight(directionFromDegrees(92, 22), 5.0), makeLight(directionFromDegrees(4, 43), 2.0)};
    rig->setEstimate(b);
    update(*rig);
    EXPECT_EQ(rig->slotsOfLastEstimate()[0], second);
    EXPECT_EQ(rig->slotsOfLastEstimate()[1], first);
    EXPECT_EQ(rig->mainSlot(), second); // shadows now come from the stronger one

    // The first light vanishes: its slot and its osg::LightSource switch off.
    lumis::LightEstimate c;
    c.lights = {makeLight(directionFromDegrees(93, 22), 5.0)};
    rig->setEstimate(c);
    update(*rig);
    EXPECT_EQ(rig->slotsOfLastEstimate()[0], second);
    EXPECT_FALSE(rig->slotActive(first));
    EXPECT_EQ(rig->lightSource(first)->getNodeMask(), 0u);
    EXPECT_NE(rig->lightSource(second)->getNodeMask(), 0u);
    osg::Vec3 e;
    rig->getStateSet()->getUniform("u_light_irradiance")->getElement(static_cast<unsigned>(first), e);
    EXPECT_EQ(e, osg::Vec3(0, 0, 0));
    // Without a new estimate nothing changes.
    update(*rig);
    EXPECT_EQ(rig->slotsOfLastEstimate()[0], second);
}

TEST(LightRig, LitSphereFollowsTheLightOnTheNextFrame)
{
    const auto library = lumis::loadMaterialLibrary(std::string(LUMIS_SOURCE_DIR) + "/materials");
    const lumis::MaterialDefinition& lambert = library.at("lambert");
    osg::ref_ptr<lumis::LightRig> rig = new lumis::LightRig;
    osg::ref_ptr<osg::Node> sphere = lumis::loadGltf(std::string(LUMIS_DATA_DIR) + "/models/sphere.glb");
    rig->addChild(sphere);
    osg::StateSet* state = sphere->getOrCreateStateSet();
    state->setAttributeAndModes(lumis::buildProgram(lambert, {}));
    lumis::applyParameters(*state, lambert, lumis::resolveParameters(lambert, {{"albedo", {0.8, 0.8, 0.8}}}, "test"));
    const osg::Vec3 eye(0.0f, -1.0f, 0.15f);
    state->addUniform(new osg::Uniform("u_camera_position", eye));

    // One light from the camera, irradiance π: the sphere's centre reflects ρ/π · π = ρ = 0.8.
    lumis::LightEstimate estimate;
    estimate.lights = {makeLight({0.0, -1.0, 0.0}, 3.14159265358979)};
    rig->setEstimate(estimate);

    lumis::OffscreenRenderer renderer(256, 256);
    renderer.setScene(rig.get());
    renderer.setCamera(osg::Matrixd::lookAt(eye, osg::Vec3(0.0f, 0.0f, 0.15f), osg::Vec3(0.0f, 0.0f, 1.0f)),
                       osg::Matrixd::perspective(30.0, 1.0, 0.1, 10.0));
    cv::Mat lit = renderer.renderRgba8();
    const cv::Vec4b centre = lit.at<cv::Vec4b>(128, 128);
    // sRGB(0.8) = 0.906 → 231.
    EXPECT_NEAR(centre[0], 231, 3);
    EXPECT_NEAR(centre[1], 231, 3);
    // Towards the limb the cosine falls: a point halfway to the edge is darker than the centre.
    EXPECT_LT(lit.at<cv::Vec4b>(128, 128 + 40)[0], centre[0]);

    // The light moves behind the sphere: the next frame shows its dark side.
    estimate.lights = {makeLight({0.0, 1.0, 0.0}, 3.14159265358979)};
    rig->setEstimate(estimate);
    const cv::Mat dark = renderer.renderRgba8();
    EXPECT_LE(dark.at<cv::Vec4b>(128, 128)[0], 2);
}

} // namespace
