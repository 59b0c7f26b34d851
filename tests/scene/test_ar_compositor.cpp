// The AR composite rendered for real: the catcher floor (real model) and a glTF sphere (virtual)
// through the material library, composited over a camera frame by differential rendering.
#include <lumis/scene/composite/ar_compositor.hpp>
#include <lumis/scene/gltf/gltf_loader.hpp>
#include <lumis/scene/materials/material_program.hpp>
#include <lumis/scene/nodes/horizontal_plane.hpp>
#include <lumis/scene/nodes/light_rig.hpp>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdlib>
#include <osg/Geode>
#include <osg/Geometry>

namespace {

struct ArScene {
    osg::ref_ptr<lumis::LightRig> rig = new lumis::LightRig;
    osg::ref_ptr<osg::Node> sphere;
    osg::ref_ptr<osg::Geode> floor;
    lumis::OffscreenRenderer renderer{160, 120};

    ArScene()
    {
        const auto library = lumis::loadMaterialLibrary(std::string(LUMIS_SOURCE_DIR) + "/materials");
        const lumis::MaterialDefinition& lambert = library.at("lambert");
        osg::StateSet* root = rig->getOrCreateStateSet();
        root->setAttributeAndModes(lumis::buildProgram(lambert, {}));
        lumis::applyParameters(*root, lambert, lumis::resolveParameters(lambert, {}, "test"));
        root->addUniform(new osg::Uniform("u_linear_output", true));
        const osg::Vec3 eye(0.6f, -1.2f, 0.8f);
        root->addUniform(new osg::Uniform("u_camera_position", eye));
        floor = lumis::makeHorizontalPlane(0.0, 4.0);
        rig->addChild(floor);
        sphere = lumis::loadGltf(std::string(LUMIS_DATA_DIR) + "/models/sphere.glb");
        rig->addChild(sphere);
        lumis::LightEstimate estimate;
        lumis::Light light;
        light.direction = {0.3, -0.4, 0.866};
        light.irradiance_rgb = glm::dvec3(2.0);
        estimate.lights = {light};
        estimate.ambient_sh.coefficients[0] = glm::dvec3(0.3 * 3.5449);
        rig->setEstimate(estimate);
        renderer.setScene(rig.get());
        renderer.setCamera(osg::Matrixd::lookAt(eye, osg::Vec3(0.0f, 0.0f, 0.1f), osg::Vec3(0.0f, 0.0f, 1.0f)),
                           osg::Matrixd::perspective(40.0, 160.0 / 120.0, 0.05, 20.0));
    }
};

cv::Mat cameraFrame()
{
    cv::Mat camera(120, 160, CV_32FC3);
    cv::theRNG().state = 7;
    cv::randu(camera, cv::Scalar::all(0.05), cv::Scalar::all(0.9));
    return camera;
}

TEST(ArCompositor, WithoutVirtualObjectsTheCompositeIsTheCameraFrameExactly)
{
    ArScene scene;
    scene.sphere->setNodeMask(0); // no virtual object in the frame
    lumis::ArCompositor compositor(scene.renderer, scene.floor.get(), scene.sphere.get());
    const cv::Mat camera = cameraFrame();
    const lumis::ArFrame frame = compositor.render(camera);
    EXPECT_EQ(cv::norm(frame.composite, camera, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::countNonZero(frame.mask), 0);
    RecordProperty("render_ms", std::to_string(frame.render_ms));
}

TEST(ArCompositor, TheVirtualObjectReplacesItsPixelsAndLeavesTheRestAlone)
{
    ArScene scene;
    lumis::ArCompositor compositor(scene.renderer, scene.floor.get(), scene.sphere.get());
    const cv::Mat camera = cameraFrame();
    const lumis::ArFrame frame = compositor.render(camera);
    const int covered = cv::countNonZero(frame.mask > 0.5f);
    EXPECT_GT(covered, 200); // the sphere is in view
    int checked = 0;
    for (int y = 0; y < camera.rows; ++y)
        for (int x = 0; x < camera.cols; ++x) {
            const float a = frame.mask.at<float>(y, x);
            if (a > 0.99f) {
                EXPECT_EQ(frame.composite.at<cv::Vec3f>(y, x), frame.with_virtual.at<cv::Vec3f>(y, x));
                ++checked;
            } else if (a == 0.0f && frame.with_virtual.at<cv::Vec3f>(y, x) == frame.real_only.at<cv::Vec3f>(y, x)) {
                EXPECT_EQ(frame.composite.at<cv::Vec3f>(y, x), camera.at<cv::Vec3f>(y, x));
            }
        }
    EXPECT_EQ(checked, cv::countNonZero(frame.mask > 0.99f));
    EXPECT_GT(cv::mean(frame.with_virtual, frame.mask > 0.5f)[0], 0.05); // the sphere is lit
    if (const char* dir = std::getenv("LUMIS_TEST_IMAGES")) { // to look at: LUMIS_TEST_IMAGES=/tmp
        cv::Mat bgr;
        cv::cvtColor(frame.composite, bgr, cv::COLOR_RGB2BGR);
        cv::imwrite(std::string(dir) + "/ar_composite.png", bgr * 255.0);
    }
}

} // namespace
