// The one-pass AR composite rendered for real: the camera frame, the catcher floor multiplying it
// (COMPOSITE), a glTF sphere (virtual) over both; held against the closed form of
// lumis/core/composite/shadow_ratio.hpp on every floor pixel.
#include <lumis/core/composite/shadow_ratio.hpp>
#include <lumis/scene/composite/ar_compositor.hpp>
#include <lumis/scene/composite/occluder_spheres.hpp>
#include <lumis/scene/gltf/gltf_loader.hpp>
#include <lumis/scene/materials/material_program.hpp>
#include <lumis/scene/nodes/horizontal_plane.hpp>
#include <lumis/scene/nodes/light_rig.hpp>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <osg/Geode>
#include <osg/Geometry>

#include <cstdlib>
#include <numbers>

namespace {

constexpr int kWidth = 160, kHeight = 120;
const glm::dvec3 kLightDirection = glm::normalize(glm::dvec3(0.3, -0.4, 0.866));
constexpr double kLightIrradiance = 2.0;
constexpr double kShL00 = 0.3 * 3.5449; // uniform ambient radiance 0.3: L = 0.282095 · L00
constexpr double kSphereAlbedo = 0.6;   // the sphere's lambert albedo (its u_albedo)
const glm::dvec3 kSphereCentre{0.0, 0.0, 0.15};
constexpr double kSphereRadius = 0.15; // data/models/sphere.glb, resting on the floor

struct CompositeScene {
    const std::map<std::string, lumis::MaterialDefinition> library = lumis::loadMaterialLibrary(std::string(LUMIS_SOURCE_DIR) + "/materials");
    osg::ref_ptr<lumis::LightRig> rig = new lumis::LightRig;
    osg::ref_ptr<osg::Node> sphere;
    osg::ref_ptr<osg::Geode> floor;
    lumis::OffscreenRenderer renderer{kWidth, kHeight};
    lumis::ArCompositor compositor{renderer, library.at("shadow_catcher")};
    osg::Matrixd view, projection;

    explicit CompositeScene(double floor_albedo = 0.5)
    {
        const lumis::MaterialDefinition& lambert = library.at("lambert");
        osg::StateSet* root = rig->getOrCreateStateSet();
        root->setAttributeAndModes(lumis::buildProgram(lambert, {}));
        lumis::applyParameters(*root, lambert, lumis::resolveParameters(lambert, {{"albedo", {kSphereAlbedo, kSphereAlbedo, kSphereAlbedo}}}, "test"));
        root->addUniform(new osg::Uniform("u_linear_output", true));
        const osg::Vec3 eye(0.6f, -1.2f, 0.8f);
        root->addUniform(new osg::Uniform("u_camera_position", eye));
        floor = lumis::makeHorizontalPlane(0.0, 4.0);
        // The floor as SceneView makes it: lambert with the catcher's albedo.
        lumis::applyParameters(*floor->getOrCreateStateSet(), lambert,
                               lumis::resolveParameters(lambert, {{"albedo", {floor_albedo, floor_albedo, floor_albedo}}}, "floor"));
        compositor.receivers()->addChild(floor);
        rig->addChild(compositor.receivers());
        sphere = lumis::loadGltf(std::string(LUMIS_DATA_DIR) + "/models/sphere.glb");
        rig->addChild(sphere);
        lumis::LightEstimate estimate;
        lumis::Light light;
        light.direction = kLightDirection;
        light.irradiance_rgb = glm::dvec3(kLightIrradiance);
        estimate.lights = {light};
        estimate.ambient_sh.coefficients[0] = glm::dvec3(kShL00);
        rig->setEstimate(estimate);
        rig->applyPending();
        // No shadow map in this scene: the light is unshadowed (its visibility 1), the sphere
        // changes the floor through the ambient occlusion alone.
        osg::ref_ptr<osg::Uniform> no_maps = new osg::Uniform(osg::Uniform::FLOAT, "u_light_shadow", lumis::kMaxLights);
        for (unsigned k = 0; k < static_cast<unsigned>(lumis::kMaxLights); ++k)
            no_maps->setElement(k, 0.0f);
        rig->getStateSet()->addUniform(no_maps);
        // From the rig, so that the sphere gets the albedo its material has there (the floor's own
        // sphere holds every floor point: the floor is not occluded by it).
        lumis::setOccluderUniforms(*root, lumis::occluderSpheres(*rig, lumis::kMaxOccluders));
        renderer.setScene(rig.get());
        view = osg::Matrixd::lookAt(eye, osg::Vec3(0.0f, 0.0f, 0.1f), osg::Vec3(0.0f, 0.0f, 1.0f));
        projection = osg::Matrixd::perspective(40.0, double(kWidth) / kHeight, 0.05, 20.0);
        renderer.setCamera(view, projection);
    }

    // Where the pixel's ray meets the floor (z = 0), or false above the horizon.
    bool floorPoint(int x, int y, glm::dvec3& p) const
    {
        const osg::Matrixd to_world = osg::Matrixd::inverse(view * projection);
        const double nx = (x + 0.5) / kWidth * 2.0 - 1.0, ny = 1.0 - (y + 0.5) / kHeight * 2.0;
        const osg::Vec3d a = osg::Vec3d(nx, ny, -1.0) * to_world, b = osg::Vec3d(nx, ny, 1.0) * to_world;
        if (!(a.z() > 0.0 && b.z() < 0.0))
            return false;
        const double t = a.z() / (a.z() - b.z());
        const osg::Vec3d q = a + (b - a) * t;
        p = {q.x(), q.y(), q.z()};
        return true;
    }
};

cv::Mat cameraFrame()
{
    cv::Mat camera(kHeight, kWidth, CV_32FC3);
    cv::theRNG().state = 7;
    cv::randu(camera, cv::Scalar::all(0.05), cv::Scalar::all(0.9));
    return camera;
}

// The closed form on a floor point: the light (unshadowed here) and the uniform ambient πL, less
// what the sphere hides of the ambient and plus what it reflects (ρ_s·L towards the floor).
glm::dvec3 expectedFactor(lumis::CompositeForm form, const glm::dvec3& p, double floor_albedo, const glm::dvec3& camera)
{
    const glm::dvec3 up{0.0, 0.0, 1.0};
    const double l = 0.282095 * kShL00;
    const double direct = kLightIrradiance * glm::dot(up, kLightDirection);
    const double f = lumis::sphereFormFactor(p, up, kSphereCentre, kSphereRadius);
    const double unoccluded = direct + std::numbers::pi * l;
    const double occluded = direct + std::numbers::pi * l - std::numbers::pi * f * (l - kSphereAlbedo * l);
    return lumis::shadowFactor(form, glm::dvec3(unoccluded), glm::dvec3(occluded), glm::dvec3(floor_albedo), camera);
}

TEST(OccluderSpheres, TheSphereModelIsItsOwnSphereWithItsAlbedo)
{
    CompositeScene scene;
    const std::vector<lumis::OccluderSphere> spheres = lumis::occluderSpheres(*scene.rig, lumis::kMaxOccluders);
    ASSERT_EQ(spheres.size(), 2u); // the floor plane is a leaf too: under the rig, not under the sphere
    const lumis::OccluderSphere& s = spheres[1].radius < spheres[0].radius ? spheres[1] : spheres[0];
    EXPECT_NEAR(glm::length(s.centre - kSphereCentre), 0.0, 1e-3);
    EXPECT_NEAR(s.radius, kSphereRadius, 1e-3);
    EXPECT_NEAR(s.albedo, kSphereAlbedo, 1e-6);
    scene.sphere->setNodeMask(0);
    EXPECT_EQ(lumis::occluderSpheres(*scene.rig, lumis::kMaxOccluders).size(), 1u) << "a hidden leaf has no sphere";
}

TEST(ArCompositor, WithoutVirtualObjectsTheCompositeIsTheCameraFrameExactly)
{
    for (const lumis::CompositeForm form : {lumis::CompositeForm::Ratio, lumis::CompositeForm::Differential}) {
        CompositeScene scene;
        scene.sphere->setNodeMask(0); // no virtual object in the frame, and no occluder
        lumis::setOccluderUniforms(*scene.rig->getStateSet(), {});
        scene.compositor.setForm(form);
        const cv::Mat camera = cameraFrame();
        const lumis::ArFrame frame = scene.compositor.render(camera);
        EXPECT_EQ(cv::norm(frame.composite, camera, cv::NORM_INF), 0.0) << lumis::toString(form);
        EXPECT_EQ(cv::countNonZero(frame.mask), 0) << lumis::toString(form);
    }
}

TEST(ArCompositor, TheFloorFollowsTheClosedFormAndTheObjectReplacesItsPixels)
{
    for (const lumis::CompositeForm form : {lumis::CompositeForm::Ratio, lumis::CompositeForm::Differential}) {
        CompositeScene scene;
        scene.compositor.setForm(form);
        const cv::Mat camera = cameraFrame();
        const lumis::ArFrame frame = scene.compositor.render(camera);
        const cv::Mat model = [&] { // the same view without the composite: the object's own pixels
            cv::Mat rgb;
            cv::cvtColor(scene.renderer.renderRgbaFloat(), rgb, cv::COLOR_RGBA2RGB);
            return rgb;
        }();
        int covered = 0, floor = 0, near_contact = 0;
        double worst = 0.0, worst_f = 0.0;
        glm::dvec3 worst_p{0.0};
        for (int y = 0; y < kHeight; ++y)
            for (int x = 0; x < kWidth; ++x) {
                const float a = frame.mask.at<float>(y, x);
                const cv::Vec3f got = frame.composite.at<cv::Vec3f>(y, x);
                if (a > 0.99f) {
                    EXPECT_EQ(got, model.at<cv::Vec3f>(y, x));
                    ++covered;
                    continue;
                }
                glm::dvec3 p;
                if (a != 0.0f || !scene.floorPoint(x, y, p) || std::abs(p.x) > 1.9 || std::abs(p.y) > 1.9)
                    continue;
                const cv::Vec3f c = camera.at<cv::Vec3f>(y, x);
                const glm::dvec3 camera_rgb{c[0], c[1], c[2]};
                const glm::dvec3 want = expectedFactor(form, p, 0.5, camera_rgb);
                // Near the contact the factor changes fast: allow what it changes over one pixel.
                double slack = 0.0;
                for (const auto& [dx, dy] : {std::pair{1, 0}, std::pair{-1, 0}, std::pair{0, 1}, std::pair{0, -1}}) {
                    glm::dvec3 q;
                    if (scene.floorPoint(x + dx, y + dy, q))
                        slack = std::max(slack, glm::length(expectedFactor(form, q, 0.5, camera_rgb) - want));
                }
                for (int k = 0; k < 3; ++k) {
                    const double error = std::abs(got[k] - want[k] * c[k]) - slack * c[k];
                    if (error > worst) {
                        worst = error;
                        worst_p = p;
                        worst_f = want[k];
                    }
                }
                ++floor;
                if (lumis::sphereFormFactor(p, {0, 0, 1}, kSphereCentre, kSphereRadius) > 0.2)
                    ++near_contact;
            }
        EXPECT_GT(covered, 200) << "the sphere is in view";
        EXPECT_GT(floor, 10000);
        EXPECT_GT(near_contact, 20) << "pixels near the contact, where the occlusion is strong";
        EXPECT_LT(worst, 2e-3) << lumis::toString(form) << ": largest difference from the closed form on the floor (beyond one pixel's change), at ("
                              << worst_p.x << ", " << worst_p.y << ") where the factor should be " << worst_f;
        RecordProperty(std::string("worst_") + lumis::toString(form), std::to_string(worst));
        if (const char* dir = std::getenv("LUMIS_TEST_IMAGES")) { // to look at: LUMIS_TEST_IMAGES=/tmp
            cv::Mat bgr;
            cv::cvtColor(frame.composite, bgr, cv::COLOR_RGB2BGR);
            cv::imwrite(std::string(dir) + "/ar_composite_" + lumis::toString(form) + ".png", bgr * 255.0);
        }
    }
}

TEST(ArCompositor, TheDifferentialDarkeningScalesWithTheCatcherAlbedo)
{
    const cv::Mat camera(kHeight, kWidth, CV_32FC3, cv::Scalar::all(0.4));
    cv::Mat darkening[2];
    const double albedo[2] = {0.5, 0.25};
    for (int i = 0; i < 2; ++i) {
        CompositeScene scene(albedo[i]);
        scene.compositor.setForm(lumis::CompositeForm::Differential);
        const lumis::ArFrame frame = scene.compositor.render(camera);
        darkening[i] = cv::Scalar::all(0.4) - frame.composite;
        if (const char* dir = std::getenv("LUMIS_TEST_IMAGES")) // the darkening ×20, to look at
            cv::imwrite(std::string(dir) + "/ar_darkening_" + std::to_string(i) + ".png", darkening[i] * 20.0 * 255.0);
        cv::Mat floor_only = frame.mask == 0.0f;
        darkening[i].setTo(cv::Scalar::all(0.0), ~floor_only);
    }
    cv::Mat strong;
    cv::extractChannel(darkening[0], strong, 1);
    strong = strong > 0.02f;
    ASSERT_GT(cv::countNonZero(strong), 20);
    const double ratio = cv::mean(darkening[1], strong)[1] / cv::mean(darkening[0], strong)[1];
    EXPECT_NEAR(ratio, albedo[1] / albedo[0], 1e-3);
}

} // namespace
