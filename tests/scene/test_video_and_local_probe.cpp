// The video background and the local probe on the GPU path.
#include <lumis/core/error.hpp>
#include <lumis/scene/gltf/gltf_loader.hpp>
#include <lumis/scene/materials/material_program.hpp>
#include <lumis/scene/nodes/local_probe.hpp>
#include <lumis/scene/nodes/video_background.hpp>
#include <lumis/scene/render/offscreen_renderer.hpp>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <osg/Group>

#include <cmath>

namespace {

TEST(VideoBackground, TheFrameFillsTheViewRowForRow)
{
    cv::Mat frame(90, 160, CV_8UC3, cv::Scalar(200, 30, 30)); // R, G, B
    frame(cv::Rect(80, 0, 80, 90)).setTo(cv::Scalar(20, 40, 220));
    frame(cv::Rect(0, 0, 160, 10)).setTo(cv::Scalar(250, 250, 0)); // a yellow band at the top
    osg::ref_ptr<lumis::VideoBackground> video = new lumis::VideoBackground;
    video->update(frame);
    osg::ref_ptr<osg::Group> root = new osg::Group;
    root->addChild(video);
    lumis::OffscreenRenderer renderer(160, 90);
    renderer.setScene(root.get());
    const cv::Mat out = renderer.renderRgba8();
    for (const cv::Point p : {cv::Point(20, 50), cv::Point(140, 50), cv::Point(70, 3), cv::Point(100, 80)}) {
        const cv::Vec3b want = frame.at<cv::Vec3b>(p);
        const cv::Vec4b got = out.at<cv::Vec4b>(p);
        for (int k = 0; k < 3; ++k)
            EXPECT_NEAR(got[k], want[k], 1) << p << " channel " << k;
    }
    // Updated in place: the next frame shows the new image.
    frame.setTo(cv::Scalar(10, 200, 10));
    video->update(frame);
    EXPECT_NEAR(renderer.renderRgba8().at<cv::Vec4b>(45, 80)[1], 200, 1);
    EXPECT_THROW(video->update(cv::Mat()), lumis::Error);
}

TEST(LocalProbe, IblLocalMaterialsSeeTheLocalSample)
{
    const auto library = lumis::loadMaterialLibrary(std::string(LUMIS_SOURCE_DIR) + "/materials");
    const lumis::MaterialDefinition& refraction = library.at("refraction");
    osg::ref_ptr<osg::Node> sphere = lumis::loadGltf(std::string(LUMIS_DATA_DIR) + "/models/sphere.glb");
    osg::StateSet* state = sphere->getOrCreateStateSet();
    state->setAttributeAndModes(lumis::buildProgram(refraction, {"IBL_LOCAL"}));
    lumis::applyParameters(*state, refraction, lumis::resolveParameters(refraction, {{"ior", {1.0}}}, "test"));
    const osg::Vec3 eye(0.0f, -1.0f, 0.15f);
    state->addUniform(new osg::Uniform("u_camera_position", eye));
    lumis::LocalSample sample;
    sample.texture = cv::Mat(16, 16, CV_32FC3, cv::Scalar(0.2, 0.5, 0.8));
    lumis::LocalProbe probe;
    probe.update(&sample);
    probe.apply(*state);
    lumis::OffscreenRenderer renderer(64, 64);
    renderer.setScene(sphere.get());
    renderer.setCamera(osg::Matrixd::lookAt(eye, osg::Vec3(0.0f, 0.0f, 0.15f), osg::Vec3(0.0f, 0.0f, 1.0f)),
                       osg::Matrixd::perspective(30.0, 1.0, 0.05, 10.0));
    const cv::Vec4b centre = renderer.renderRgba8().at<cv::Vec4b>(32, 32);
    const auto srgb8 = [](double c) { return 255.0 * (1.055 * std::pow(c, 1.0 / 2.4) - 0.055); };
    EXPECT_NEAR(centre[0], srgb8(0.2), 3);
    EXPECT_NEAR(centre[1], srgb8(0.5), 3);
    EXPECT_NEAR(centre[2], srgb8(0.8), 3);
    sample.texture = cv::Mat();
    EXPECT_THROW(probe.update(&sample), lumis::Error);
}

} // namespace
