// Virtual lights (the document's lamps) as the light rig's lights: a directional light shines
// along its node's −Z; a point or spot light is a positioned rig light at its node, whose
// intensity (faded to 0 at its range and, for a spot, cut by its cone, both at the lit objects'
// centre) the rig hands to the shaders, which light each fragment by I / d² from where the lamp
// is (the per-fragment falloff itself: test_point_lights.cpp). They are merged into the estimate
// strongest first, and the scene view recomputes them when a light, a move or visibility changes
// them. No GL context (SceneView and LightRig build OSG state only).
#include <lumis/scene/document/commands.hpp>
#include <lumis/scene/nodes/light_rig.hpp>
#include <lumis/scene/view/scene_view.hpp>
#include <lumis/scene/view/virtual_lights.hpp>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <osgUtil/UpdateVisitor>

#include <cmath>
#include <string>

namespace {

const std::string kMaterials = std::string(LUMIS_SOURCE_DIR) + "/materials";
const std::string kSphere = std::string(LUMIS_DATA_DIR) + "/models/sphere.glb";

lumis::VirtualLightComponent lamp(lumis::VirtualLightKind kind, double intensity)
{
    lumis::VirtualLightComponent l;
    l.kind = kind;
    l.intensity = intensity;
    l.colour.rgb = {1.0, 0.5, 0.25};
    return l;
}

// Boxes of models are float (osg::BoundingBox): directions from their centre agree to ~1e-7.
void expectDirection(const glm::dvec3& actual, const glm::dvec3& expected)
{
    EXPECT_NEAR(actual.x, expected.x, 1e-6);
    EXPECT_NEAR(actual.y, expected.y, 1e-6);
    EXPECT_NEAR(actual.z, expected.z, 1e-6);
}

// What the rig hands the shaders for `light`: u_light_position and u_light_irradiance of its slot.
struct RigUniforms {
    osg::Vec4 position;
    osg::Vec3 irradiance;
};
RigUniforms drawnBy(const lumis::Light& light)
{
    osg::ref_ptr<lumis::LightRig> rig = new lumis::LightRig;
    lumis::LightEstimate estimate;
    estimate.lights = {light};
    rig->setEstimate(estimate);
    osgUtil::UpdateVisitor update;
    rig->accept(update);
    RigUniforms u;
    rig->getStateSet()->getUniform(lumis::kLightPositionUniform)->getElement(0, u.position);
    rig->getStateSet()->getUniform(lumis::kLightIrradianceUniform)->getElement(0, u.irradiance);
    return u;
}

TEST(VirtualLights, ADirectionalLightShinesAlongItsMinusZ)
{
    lumis::VirtualLightPose pose;
    pose.forward = glm::normalize(glm::dvec3(1.0, 0.0, -1.0)); // down and towards +X
    const auto l = lumis::rigLight(lamp(lumis::VirtualLightKind::Directional, 2.0), pose, glm::dvec3(5.0), 7);
    ASSERT_TRUE(l.has_value());
    expectDirection(l->direction, -pose.forward); // towards the light
    EXPECT_NEAR(l->elevation_deg, 45.0, 1e-9);
    EXPECT_NEAR(l->irradiance_rgb.x, 2.0, 1e-12); // where the objects are does not matter
    EXPECT_NEAR(l->irradiance_rgb.y, 1.0, 1e-12);
    EXPECT_NEAR(l->color.x, 1.0, 1e-12);
    EXPECT_NEAR(l->color.z, 0.25, 1e-12);
    EXPECT_EQ(l->id, lumis::kVirtualLightIdBase + 7);
    EXPECT_GT(l->irradiance, 0.0);
    EXPECT_EQ(l->placement, lumis::LightPlacement::None);
    EXPECT_EQ(drawnBy(*l).position.w(), 0.0f);
}

TEST(VirtualLights, APointLightFallsWithTheSquareOfTheDistanceAndEndsAtItsRange)
{
    lumis::VirtualLightComponent point = lamp(lumis::VirtualLightKind::Point, 4.0);
    point.range = 100.0;
    lumis::VirtualLightPose pose;
    pose.position = {0.0, 0.0, 2.0};
    const auto near = lumis::rigLight(point, pose, glm::dvec3(0.0), 1);
    ASSERT_TRUE(near.has_value());
    expectDirection(near->direction, {0.0, 0.0, 1.0});
    EXPECT_NEAR(near->irradiance_rgb.x, 4.0 / 4.0, 1e-6); // the range window is ~1 at 2 m of 100
    // Positioned at the lamp: the rig gives the shaders the lamp's intensity there, and they
    // divide by each fragment's own d².
    EXPECT_EQ(near->placement, lumis::LightPlacement::Pinned);
    EXPECT_NEAR(near->distance_m, 2.0, 1e-12);
    EXPECT_LT(glm::length(near->position - pose.position), 1e-12);
    const RigUniforms drawn = drawnBy(*near);
    EXPECT_EQ(drawn.position, osg::Vec4(0.0f, 0.0f, 2.0f, 1.0f));
    EXPECT_NEAR(drawn.irradiance.x(), 4.0 * std::pow(1.0 - std::pow(0.02, 4.0), 2.0), 1e-5);
    EXPECT_NEAR(drawn.irradiance.z(), 1.0 * std::pow(1.0 - std::pow(0.02, 4.0), 2.0), 1e-5); // colour 0.25
    pose.position = {0.0, 4.0, 0.0};
    const auto far = lumis::rigLight(point, pose, glm::dvec3(0.0), 1);
    ASSERT_TRUE(far.has_value());
    expectDirection(far->direction, {0.0, 1.0, 0.0});
    EXPECT_NEAR(far->irradiance_rgb.x / near->irradiance_rgb.x, 0.25, 1e-4);
    // Halfway to its range the window is (1 − 0.5⁴)²; at its range nothing.
    point.range = 8.0;
    const auto half = lumis::rigLight(point, pose, glm::dvec3(0.0), 1);
    ASSERT_TRUE(half.has_value());
    EXPECT_NEAR(half->irradiance_rgb.x, 4.0 / 16.0 * std::pow(1.0 - 0.0625, 2.0), 1e-9);
    point.range = 4.0;
    EXPECT_FALSE(lumis::rigLight(point, pose, glm::dvec3(0.0), 1).has_value());
    // Through the objects: taken at kMinVirtualLightDistance, not infinite.
    point.range = 10.0;
    pose.position = {0.0, 0.0, 1e-6};
    const auto inside = lumis::rigLight(point, pose, glm::dvec3(0.0), 1);
    ASSERT_TRUE(inside.has_value());
    EXPECT_NEAR(inside->irradiance_rgb.x, 4.0 / (lumis::kMinVirtualLightDistance * lumis::kMinVirtualLightDistance), 1e-3);
    // Its intensity is still the lamp's: the clamp is the shaders' (kMinLightDistanceMm), taken
    // at the distance irradiance_rgb was measured at.
    EXPECT_NEAR(inside->distance_m, lumis::kMinVirtualLightDistance, 1e-12);
    EXPECT_NEAR(drawnBy(*inside).irradiance.x(), 4.0, 1e-5);
}

TEST(VirtualLights, ASpotLightsOnlyWhatIsInsideItsCone)
{
    lumis::VirtualLightComponent spot = lamp(lumis::VirtualLightKind::Spot, 1.0);
    spot.spot_angle_deg = 20.0;
    lumis::VirtualLightPose pose;
    pose.position = {0.0, 0.0, 2.0};
    pose.forward = {0.0, 0.0, -1.0}; // straight down at the origin
    const auto on_axis = lumis::rigLight(spot, pose, glm::dvec3(0.0), 1);
    ASSERT_TRUE(on_axis.has_value());
    EXPECT_NEAR(on_axis->irradiance_rgb.x, 0.25, 1e-3);
    // The objects 30° off the axis: outside the 20° cone.
    const glm::dvec3 off = {2.0 * std::tan(30.0 * 3.14159265358979 / 180.0), 0.0, 0.0};
    EXPECT_FALSE(lumis::rigLight(spot, pose, off, 1).has_value());
    // 18° off: on the soft edge (the outer fifth), dimmer than on the axis but lit.
    const glm::dvec3 edge = {2.0 * std::tan(18.0 * 3.14159265358979 / 180.0), 0.0, 0.0};
    const auto dim = lumis::rigLight(spot, pose, edge, 1);
    ASSERT_TRUE(dim.has_value());
    EXPECT_LT(dim->irradiance_rgb.x, on_axis->irradiance_rgb.x * 0.9);
    // The cone is taken at the lit centre and folded into the intensity the fragments get: on
    // the axis the whole intensity, on the edge the same fraction as the centre's irradiance.
    EXPECT_EQ(on_axis->placement, lumis::LightPlacement::Pinned);
    EXPECT_NEAR(drawnBy(*on_axis).irradiance.x(), std::pow(1.0 - std::pow(2.0 / spot.range, 4.0), 2.0), 1e-5); // 1 · the range window
    EXPECT_NEAR(drawnBy(*dim).irradiance.x(), dim->irradiance_rgb.x * glm::dot(edge - pose.position, edge - pose.position), 1e-5);
}

TEST(VirtualLights, SwitchedOffOrBlackGivesNothing)
{
    lumis::VirtualLightComponent off = lamp(lumis::VirtualLightKind::Directional, 1.0);
    off.enabled = false;
    EXPECT_FALSE(lumis::rigLight(off, {}, glm::dvec3(0.0), 1).has_value());
    lumis::VirtualLightComponent black = lamp(lumis::VirtualLightKind::Directional, 1.0);
    black.colour.rgb = glm::dvec3(0.0);
    EXPECT_FALSE(lumis::rigLight(black, {}, glm::dvec3(0.0), 1).has_value());
}

TEST(VirtualLights, MergedStrongestFirstTheEstimateFirstOnATie)
{
    std::vector<lumis::Light> real(2), virtual_lights(2), merged;
    real[0].id = 1, real[0].irradiance = 5.0;
    real[1].id = 2, real[1].irradiance = 1.0;
    virtual_lights[0].id = 10, virtual_lights[0].irradiance = 5.0;
    virtual_lights[1].id = 11, virtual_lights[1].irradiance = 0.5;
    lumis::mergeLights(real, virtual_lights, merged);
    ASSERT_EQ(merged.size(), 4u);
    EXPECT_EQ(merged[0].id, 1);
    EXPECT_EQ(merged[1].id, 10);
    EXPECT_EQ(merged[2].id, 2);
    EXPECT_EQ(merged[3].id, 11);
    lumis::mergeLights(real, {}, merged);
    ASSERT_EQ(merged.size(), 2u);
    EXPECT_EQ(merged[1].id, 2);
}

TEST(SceneView, VirtualLightsFollowTheDocument)
{
    lumis::SceneDocument document(lumis::loadMaterialLibrary(kMaterials), kMaterials);
    document.setAssetsOutsideFolderAllowed(true);
    lumis::CommandStack stack(document);
    lumis::Node sphere;
    sphere.model = lumis::ModelComponent{kSphere};
    sphere.material = lumis::MaterialComponent{};
    stack.execute(std::make_unique<lumis::AddNode>(sphere));
    // A lamp holder turned 90° about X: its −Z points along +Y, so the lamp shines along +Y and
    // the direction towards it is −Y.
    lumis::Node holder;
    holder.name = "holder";
    holder.transform.rotation_deg = {90.0, 0.0, 0.0};
    auto add_holder = std::make_unique<lumis::AddNode>(holder);
    lumis::AddNode* holder_command = add_holder.get();
    stack.execute(std::move(add_holder));
    const lumis::NodeId holder_id = holder_command->id();
    lumis::Node sun;
    sun.name = "sun";
    sun.light = lamp(lumis::VirtualLightKind::Directional, 3.0);
    auto add_sun = std::make_unique<lumis::AddNode>(sun, holder_id);
    lumis::AddNode* sun_command = add_sun.get();
    stack.execute(std::move(add_sun));
    const lumis::NodeId sun_id = sun_command->id();

    lumis::SceneView view(document);
    ASSERT_EQ(view.virtualLights().size(), 1u);
    expectDirection(view.virtualLights()[0].direction, {0.0, -1.0, 0.0});
    EXPECT_EQ(view.virtualLights()[0].id, lumis::kVirtualLightIdBase + static_cast<int>(sun_id));
    unsigned long long version = view.lightsVersion();

    // Turning the holder turns the lamp (the hierarchy), and the version says so.
    lumis::Transform up;
    stack.execute(std::make_unique<lumis::SetTransform>(holder_id, up));
    EXPECT_NE(view.lightsVersion(), version);
    expectDirection(view.virtualLights()[0].direction, {0.0, 0.0, 1.0});
    // A point lamp 1 m above the sphere's centre (sphere.glb: radius 0.15 resting on the origin).
    lumis::VirtualLightComponent bulb = lamp(lumis::VirtualLightKind::Point, 2.0);
    stack.execute(std::make_unique<lumis::SetLight>(sun_id, bulb));
    lumis::Transform above;
    above.position = {0.0, 0.0, 1.15};
    stack.execute(std::make_unique<lumis::SetTransform>(sun_id, above));
    ASSERT_EQ(view.virtualLights().size(), 1u);
    expectDirection(view.virtualLights()[0].direction, {0.0, 0.0, 1.0});
    EXPECT_NEAR(view.virtualLights()[0].irradiance_rgb.x, 2.0 * std::pow(1.0 - 1e-4, 2.0), 1e-3);
    EXPECT_EQ(view.virtualLights()[0].placement, lumis::LightPlacement::Pinned);
    EXPECT_NEAR(view.virtualLights()[0].position.z, 1.15, 1e-6); // where the lamp is, in the world
    // Hidden (its holder hidden): no light. Shown again: back.
    stack.execute(std::make_unique<lumis::SetVisible>(holder_id, false));
    EXPECT_TRUE(view.virtualLights().empty());
    stack.undo();
    EXPECT_EQ(view.virtualLights().size(), 1u);
    // A parameter edit does not recompute the lights.
    version = view.lightsVersion();
    stack.execute(std::make_unique<lumis::SetParameter>(document.roots()[0], "albedo", std::vector<double>{0.2, 0.2, 0.2}));
    EXPECT_EQ(view.lightsVersion(), version);
    // Removing the lamp removes its light.
    stack.execute(std::make_unique<lumis::RemoveNode>(sun_id));
    EXPECT_TRUE(view.virtualLights().empty());
}

} // namespace
