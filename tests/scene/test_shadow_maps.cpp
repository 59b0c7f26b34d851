// ShadowMaps (nodes/shadow_maps.hpp) rendered: two lights give two shadows, each along its own
// light; a disc light's penumbra is as wide as its angular radius makes it; a map is drawn once
// and then reused until its light, its tile or the casters change. Seen from straight above with
// an orthographic camera, so that every floor pixel covers the same area.
#include <lumis/core/error.hpp>
#include <lumis/core/lights/light_estimate.hpp>
#include <lumis/scene/gltf/gltf_loader.hpp>
#include <lumis/scene/materials/material_definition.hpp>
#include <lumis/scene/materials/material_program.hpp>
#include <lumis/scene/nodes/horizontal_plane.hpp>
#include <lumis/scene/nodes/light_rig.hpp>
#include <lumis/scene/nodes/shadow_maps.hpp>
#include <lumis/scene/render/offscreen_renderer.hpp>
#include "support/ar_measures.hpp"
#include "support/synthetic_panorama.hpp"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/trigonometric.hpp>
#include <opencv2/core.hpp>
#include <osg/ComputeBoundsVisitor>
#include <osg/Geode>
#include <osg/MatrixTransform>
#include <osg/ShapeDrawable>
#include <osgViewer/Viewer>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <set>
#include <string>
#include <vector>

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kSphereRadius = 0.15; // sphere.glb
constexpr double kAlbedo = 0.6;

using lumis::test::directionFromDegrees;

const lumis::MaterialDefinition& lambert()
{
    static const auto library = lumis::loadMaterialLibrary(std::string(LUMIS_SOURCE_DIR) + "/materials");
    return library.at("lambert");
}

void shade(osg::Node& node, const std::set<std::string>& defines, double albedo)
{
    osg::StateSet* state = node.getOrCreateStateSet();
    state->setAttributeAndModes(lumis::buildProgram(lambert(), defines));
    lumis::applyParameters(*state, lambert(),
                           lumis::resolveParameters(lambert(), {{"albedo", {albedo, albedo, albedo}}}, "test"));
}

// The rig, its ShadowMaps, a floor at z = 0 that receives (and casts nothing) and whatever casts.
struct Scene {
    osg::ref_ptr<lumis::LightRig> rig;
    osg::ref_ptr<lumis::ShadowMaps> shadows;
    osg::ref_ptr<osg::MatrixTransform> caster;
};

Scene makeScene(osg::ref_ptr<osg::Node> caster_model, const std::set<std::string>& defines = {"SHADOWS"})
{
    Scene s;
    s.rig = new lumis::LightRig;
    s.rig->getOrCreateStateSet()->addUniform(new osg::Uniform("u_camera_position", osg::Vec3(0.0f, 0.0f, 5.0f)));
    s.rig->getOrCreateStateSet()->addUniform(new osg::Uniform("u_linear_output", true));
    s.shadows = new lumis::ShadowMaps(s.rig.get());
    s.rig->addChild(s.shadows);
    osg::ref_ptr<osg::Geode> floor = lumis::makeHorizontalPlane(0.0, 4.0);
    floor->setNodeMask(lumis::kReceivesShadowMask);
    shade(*floor, defines, kAlbedo);
    s.shadows->addChild(floor);
    s.caster = new osg::MatrixTransform;
    s.caster->addChild(caster_model);
    shade(*s.caster, defines, 0.8);
    s.shadows->addChild(s.caster);
    return s;
}

// sphere.glb resting on the floor at the origin; it casts and receives.
osg::ref_ptr<osg::Node> restingSphere()
{
    osg::ref_ptr<osg::Node> sphere = lumis::loadGltf(std::string(LUMIS_DATA_DIR) + "/models/sphere.glb");
    osg::ComputeBoundsVisitor bounds;
    sphere->accept(bounds);
    const osg::BoundingBox box = bounds.getBoundingBox();
    EXPECT_NEAR(box.xMax() - box.xMin(), 2.0 * kSphereRadius, 0.01);
    osg::ref_ptr<osg::MatrixTransform> place =
        new osg::MatrixTransform(osg::Matrixd::translate(-box.center().x(), -box.center().y(), -box.zMin()));
    place->addChild(sphere);
    place->setNodeMask(lumis::kCastsShadowMask | lumis::kReceivesShadowMask);
    return place;
}

// Straight down on the square [cx ± half] × [cy ± half] of the floor, image x = +X, rows = −Y.
cv::Mat renderFromAbove(lumis::OffscreenRenderer& renderer, double cx, double cy, double half)
{
    renderer.setCamera(osg::Matrixd::lookAt(osg::Vec3d(cx, cy, 5.0), osg::Vec3d(cx, cy, 0.0), osg::Vec3d(0.0, 1.0, 0.0)),
                       osg::Matrixd::ortho(-half, half, -half, half, 1.0, 10.0));
    return renderer.renderRgbaFloat();
}

lumis::LightEstimate estimateOf(const std::vector<lumis::Light>& lights)
{
    lumis::LightEstimate estimate;
    estimate.lights = lights;
    return estimate;
}

lumis::Light colouredLight(const glm::dvec3& direction, const glm::dvec3& rgb, int id)
{
    lumis::Light l = lumis::test::makeLight(direction, 1.0);
    l.irradiance_rgb = rgb;
    l.id = id;
    return l;
}

double angleDeg(glm::dvec2 a, glm::dvec2 b)
{
    return std::acos(std::clamp(glm::dot(glm::normalize(a), glm::normalize(b)), -1.0, 1.0)) * 180.0 / kPi;
}

TEST(ShadowMaps, TwoLightsCastTwoShadowsEachAlongItsLight)
{
    // A red and a green light: each channel of the floor is one light's visibility.
    const glm::dvec3 l1 = directionFromDegrees(30.0, 50.0), l2 = directionFromDegrees(-100.0, 35.0);
    Scene scene = makeScene(restingSphere());
    scene.rig->setEstimate(estimateOf({colouredLight(l1, {3.0, 0.0, 0.0}, 1), colouredLight(l2, {0.0, 2.5, 0.0}, 2)}));
    lumis::OffscreenRenderer renderer(512, 512);
    renderer.setScene(scene.rig.get());
    constexpr double kHalf = 0.8;
    const cv::Mat image = renderFromAbove(renderer, 0.0, 0.0, kHalf);
    ASSERT_EQ(scene.shadows->mapCount(), 2);
    EXPECT_EQ(scene.shadows->tileSize(), 1024);

    const double lit[2] = {kAlbedo / kPi * 3.0 * l1.z, kAlbedo / kPi * 2.5 * l2.z};
    const glm::dvec3 lights[2] = {l1, l2};
    for (int k = 0; k < 2; ++k) {
        SCOPED_TRACE(k == 0 ? "light (50°, 30°)" : "light (35°, -100°)");
        glm::dvec2 sum(0.0);
        int shadow = 0, floor = 0, brighter = 0;
        for (int y = 0; y < image.rows; ++y)
            for (int x = 0; x < image.cols; ++x) {
                const glm::dvec2 p((x + 0.5) / image.cols * 2.0 * kHalf - kHalf, kHalf - (y + 0.5) / image.rows * 2.0 * kHalf);
                if (glm::length(p) < kSphereRadius * 1.03)
                    continue; // the sphere seen from above
                ++floor;
                const double value = image.at<cv::Vec4f>(y, x)[k];
                brighter += value > lit[k] * 1.01 ? 1 : 0;
                if (value < 0.5 * lit[k]) {
                    ++shadow;
                    sum += p;
                }
            }
        ASSERT_GT(shadow, 0);
        const glm::dvec2 centroid = sum / static_cast<double>(shadow);
        const glm::dvec2 predicted(-lights[k].x, -lights[k].y);
        const double error = angleDeg(centroid, predicted);
        std::printf("light %d: %d shadow pixels of %d, centroid (%.4f, %.4f) m, %.3f° from the predicted\n", k, shadow,
                    floor, centroid.x, centroid.y, error);
        // The sphere's shadow: an ellipse of area π r² / sin(elevation), less the disc the sphere
        // hides from above (the pixels are (1.6 m / 512)² each).
        const double pixel_area = std::pow(2.0 * kHalf / image.cols, 2.0);
        const double expected = (kPi * kSphereRadius * kSphereRadius / lights[k].z) / pixel_area;
        EXPECT_GT(shadow, 0.4 * expected);
        EXPECT_LT(shadow, expected);
        EXPECT_LT(error, 2.0);
        EXPECT_EQ(brighter, 0) << "no floor pixel is brighter than the lit floor";
    }
}

// The 10–90 % width of a straight edge's penumbra under a disc light: the blocked fraction of a
// disc of radius ρ whose centre is s·ρ from the edge is (acos s − s·√(1 − s²)) / π; it is 10 %
// at s = s10, and the 10–90 % width is 2·s10·ρ, with ρ = h·tanθ.
double discPenumbraWidth(double height, double theta)
{
    double lo = 0.0, hi = 1.0;
    for (int i = 0; i < 60; ++i) {
        const double s = 0.5 * (lo + hi);
        ((std::acos(s) - s * std::sqrt(1.0 - s * s)) / kPi > 0.1 ? lo : hi) = s;
    }
    return 2.0 * lo * height * std::tan(theta);
}

TEST(ShadowMaps, ThePenumbraWidensWithTheLightsAngularRadius)
{
    // A 1 mm slab, its edge at x = 0, 0.2 m above the floor, under a light straight above.
    constexpr double kHeight = 0.2, kThickness = 0.001;
    osg::ref_ptr<osg::Geode> slab = new osg::Geode;
    slab->addDrawable(new osg::ShapeDrawable(new osg::Box(osg::Vec3(-0.05f, 0.0f, static_cast<float>(kHeight + kThickness / 2)),
                                                          0.1f, 0.2f, static_cast<float>(kThickness))));
    slab->setNodeMask(lumis::kCastsShadowMask); // the camera above sees the floor through it
    Scene scene = makeScene(slab);
    lumis::OffscreenRenderer renderer(512, 64);
    renderer.viewer().getCamera()->setCullMask(lumis::kReceivesShadowMask);
    renderer.setScene(scene.rig.get());
    for (const double theta_deg : {0.5, 5.0}) {
        SCOPED_TRACE(testing::Message() << "theta " << theta_deg << "°");
        lumis::Light light = lumis::test::makeLight({0.0, 0.0, 1.0}, 1.0);
        light.angular_radius_deg = theta_deg;
        scene.rig->setEstimate(estimateOf({light}));
        const double analytic = discPenumbraWidth(kHeight, glm::radians(theta_deg));
        const double half = 3.0 * analytic; // the view spans ±3 widths about the edge
        renderer.setCamera(osg::Matrixd::lookAt(osg::Vec3d(0.0, 0.0, 5.0), osg::Vec3d(0.0, 0.0, 0.0), osg::Vec3d(0.0, 1.0, 0.0)),
                           osg::Matrixd::ortho(-half, half, -half / 8.0, half / 8.0, 1.0, 10.0));
        const cv::Mat image = renderer.renderRgbaFloat();
        std::vector<double> profile;
        for (int x = 0; x < image.cols; ++x) {
            double sum = 0.0;
            for (int y = 24; y < 40; ++y)
                sum += image.at<cv::Vec4f>(y, x)[0];
            profile.push_back(sum / 16.0);
        }
        const double lit = kAlbedo / kPi;
        EXPECT_LT(profile.front(), 0.02 * lit) << "the umbra under the slab";
        EXPECT_NEAR(profile.back(), lit, 0.01 * lit) << "the lit floor";
        const double measured = lumis::test::penumbraWidth(profile, 2.0 * half / image.cols);
        std::printf("theta %.1f°: 10-90 %% width %.2f mm, analytic %.2f mm (%+.1f %%); map %d², %.3f mm per texel\n",
                    theta_deg, measured * 1e3, analytic * 1e3, (measured / analytic - 1.0) * 100.0,
                    scene.shadows->tileSize(), scene.shadows->texelSize(0) * 1e3);
        EXPECT_NEAR(measured, analytic, 0.25 * analytic);
    }
}

// The floor pixels (outside the sphere seen from above) where `shadowed` is under half of `lit`:
// their count and centroid (m).
struct ShadowRegion {
    int pixels = 0;
    glm::dvec2 centroid{0.0};
};
ShadowRegion shadowRegion(const cv::Mat& shadowed, const cv::Mat& lit, double half)
{
    ShadowRegion region;
    for (int y = 0; y < lit.rows; ++y)
        for (int x = 0; x < lit.cols; ++x) {
            const glm::dvec2 p((x + 0.5) / lit.cols * 2.0 * half - half, half - (y + 0.5) / lit.rows * 2.0 * half);
            if (glm::length(p) < kSphereRadius * 1.03 || shadowed.at<cv::Vec4f>(y, x)[0] >= 0.5 * lit.at<cv::Vec4f>(y, x)[0])
                continue;
            ++region.pixels;
            region.centroid += p;
        }
    if (region.pixels > 0)
        region.centroid /= static_cast<double>(region.pixels);
    return region;
}

TEST(ShadowMaps, APositionedLightCastsAPerspectiveShadow)
{
    constexpr double kHalf = 0.8;
    lumis::OffscreenRenderer renderer(512, 512);
    for (const glm::dvec3 position : {glm::dvec3(0.0, 0.0, 1.0), glm::dvec3(0.8, 0.0, 1.2)}) {
        SCOPED_TRACE(testing::Message() << "lamp at " << position.x << ", " << position.y << ", " << position.z);
        lumis::Light lamp = lumis::test::makeLight(glm::normalize(position - glm::dvec3(0.0, 0.0, kSphereRadius)), 2.0);
        lamp.placement = lumis::LightPlacement::Pinned;
        lamp.position = position;
        lamp.distance_m = glm::length(position - glm::dvec3(0.0, 0.0, kSphereRadius));
        cv::Mat images[2];
        for (int shadows = 0; shadows < 2; ++shadows) {
            Scene scene = makeScene(restingSphere(), shadows ? std::set<std::string>{"SHADOWS"} : std::set<std::string>{});
            scene.rig->setEstimate(estimateOf({lamp}));
            renderer.setScene(scene.rig.get());
            images[shadows] = renderFromAbove(renderer, 0.0, 0.0, kHalf).clone();
            if (shadows) {
                EXPECT_GT(scene.shadows->texelSize(0), 0.0);
            }
        }
        const ShadowRegion region = shadowRegion(images[1], images[0], kHalf);
        const double pixel_area = std::pow(2.0 * kHalf / 512.0, 2.0);
        std::printf("lamp at (%.1f, %.1f, %.1f): %d shadow pixels, centroid (%.4f, %.4f) m\n", position.x, position.y,
                    position.z, region.pixels, region.centroid.x, region.centroid.y);
        if (position.x == 0.0) {
            // Straight above: a disc of radius H·tan(asin(r / (H − r))) around the contact point,
            // less what the sphere hides from above.
            const double shadow_radius = position.z * std::tan(std::asin(kSphereRadius / (position.z - kSphereRadius)));
            const double hidden = kSphereRadius * 1.03;
            const double expected = kPi * (shadow_radius * shadow_radius - hidden * hidden) / pixel_area;
            EXPECT_NEAR(region.pixels, expected, 0.15 * expected);
            EXPECT_LT(glm::length(region.centroid), 0.005);
        } else {
            ASSERT_GT(region.pixels, 1000);
            EXPECT_LT(angleDeg(region.centroid, glm::dvec2(-position.x, -position.y)), 2.0);
        }
    }
}

TEST(ShadowMaps, AMapIsDrawnOnceAndReusedUntilSomethingItShowsChanges)
{
    const glm::dvec3 l1 = directionFromDegrees(30.0, 50.0), l2 = directionFromDegrees(-100.0, 35.0);
    Scene scene = makeScene(restingSphere());
    lumis::OffscreenRenderer renderer(128, 128);
    renderer.setScene(scene.rig.get());
    const auto frame = [&] { renderFromAbove(renderer, 0.0, 0.0, 0.8); };
    const auto expectStats = [&](int map, unsigned long long rendered, unsigned long long reused) {
        EXPECT_EQ(scene.shadows->stats(map).rendered, rendered) << "map " << map;
        EXPECT_EQ(scene.shadows->stats(map).reused, reused) << "map " << map;
    };
    lumis::Light a = colouredLight(l1, {3.0, 3.0, 3.0}, 1), b = colouredLight(l2, {2.0, 2.0, 2.0}, 2);
    scene.rig->setEstimate(estimateOf({a, b}));
    for (int i = 0; i < 10; ++i)
        frame();
    ASSERT_EQ(scene.shadows->mapCount(), 2);
    expectStats(0, 1, 9);
    expectStats(1, 1, 9);

    // Moving the object draws both again, once.
    scene.caster->setMatrix(osg::Matrixd::translate(0.05, 0.0, 0.0));
    frame();
    frame();
    expectStats(0, 2, 10);
    expectStats(1, 2, 10);
    // So does the scene's casters' version (a change the box does not show: a turn in place).
    scene.shadows->setCastersVersion(1);
    frame();
    expectStats(0, 3, 10);
    expectStats(1, 3, 10);

    // Light a turned by 0.01°: kept; by 1°: drawn again (b's map is kept).
    a.direction = glm::dvec3(glm::rotate(glm::dmat4(1.0), glm::radians(0.01), glm::dvec3(0.0, 0.0, 1.0)) *
                             glm::dvec4(l1, 0.0));
    scene.rig->setEstimate(estimateOf({a, b}));
    frame();
    expectStats(0, 3, 11);
    a.direction = glm::dvec3(glm::rotate(glm::dmat4(1.0), glm::radians(1.0), glm::dvec3(0.0, 0.0, 1.0)) *
                             glm::dvec4(l1, 0.0));
    scene.rig->setEstimate(estimateOf({a, b}));
    frame();
    expectStats(0, 4, 11);
    expectStats(1, 3, 12);
    // θ by 2 %: kept; by 10 %: drawn again.
    a.angular_radius_deg = 2.0;
    scene.rig->setEstimate(estimateOf({a, b}));
    frame();
    expectStats(0, 5, 11);
    a.angular_radius_deg = 2.04;
    scene.rig->setEstimate(estimateOf({a, b}));
    frame();
    expectStats(0, 5, 12);
    a.angular_radius_deg = 2.2;
    scene.rig->setEstimate(estimateOf({a, b}));
    frame();
    expectStats(0, 6, 12);

    // The interactive tile size: 512² tiles (a 1024² atlas), every map drawn again.
    EXPECT_EQ(scene.shadows->atlasSize(), 2048);
    EXPECT_EQ(scene.shadows->tileSize(), 1024);
    scene.shadows->setTileSize(lumis::ShadowMaps::kInteractiveTileSize);
    frame();
    EXPECT_EQ(scene.shadows->tileSize(), 512);
    EXPECT_EQ(scene.shadows->atlasSize(), 1024);
    EXPECT_EQ(scene.shadows->camera(1)->getViewport()->width(), 512);
    EXPECT_EQ(scene.shadows->camera(1)->getViewport()->x(), 512);
    expectStats(0, 7, 12);
    expectStats(1, 4, 15);
    // Back to Full with one light: one 2048² tile.
    scene.shadows->setTileSize(0);
    scene.shadows->setMaxShadowedLights(1);
    frame();
    EXPECT_EQ(scene.shadows->mapCount(), 1);
    EXPECT_EQ(scene.shadows->tileSize(), 2048);
    EXPECT_EQ(scene.shadows->slotOfMap(0), scene.rig->slotOfId(1));
    EXPECT_THROW(scene.shadows->setTileSize(17), lumis::Error);
}

TEST(ShadowMaps, OnlyLightsWithAShareOfFivePercentCast)
{
    Scene scene = makeScene(restingSphere());
    lumis::OffscreenRenderer renderer(64, 64);
    renderer.setScene(scene.rig.get());
    lumis::LightEstimate estimate =
        estimateOf({colouredLight(directionFromDegrees(30.0, 50.0), glm::dvec3(3.0), 1),
                    colouredLight(directionFromDegrees(-100.0, 35.0), glm::dvec3(0.14), 2),   // 4.2 % of the total
                    colouredLight(directionFromDegrees(100.0, 60.0), glm::dvec3(0.2), 3)});   // 6.0 %
    scene.rig->setEstimate(estimate);
    scene.shadows->setMaxShadowedLights(4);
    renderFromAbove(renderer, 0.0, 0.0, 0.8);
    ASSERT_EQ(scene.shadows->mapCount(), 2);
    EXPECT_EQ(scene.shadows->slotOfMap(0), scene.rig->slotOfId(1));
    EXPECT_EQ(scene.shadows->slotOfMap(1), scene.rig->slotOfId(3));
}

} // namespace
