// The smallest useful embedding of lumis: estimate the lights of a panorama and render one glTF
// object lit by them, offscreen. Usage: lit_object PANORAMA MODEL.glb OUT.png
#include <lumis/core/error.hpp>
#include <lumis/core/image/image_io.hpp>
#include <lumis/core/lights/detect_incident_lights.hpp>
#include <lumis/scene/gltf/gltf_loader.hpp>
#include <lumis/scene/materials/material_program.hpp>
#include <lumis/scene/nodes/light_rig.hpp>
#include <lumis/scene/render/offscreen_renderer.hpp>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdio>

int main(int argc, char** argv)
{
    if (argc != 4) {
        std::fprintf(stderr, "usage: lit_object PANORAMA MODEL.glb OUT.png\n");
        return 2;
    }
    try {
        const lumis::LightEstimate estimate = lumis::detectIncidentLights(lumis::loadPanorama(argv[1]));

        osg::ref_ptr<lumis::LightRig> rig = new lumis::LightRig; // lights + ambient SH as uniforms
        rig->setEstimate(estimate);
        osg::ref_ptr<osg::Node> model = lumis::loadGltf(argv[2]);
        rig->addChild(model);

        const auto materials = lumis::loadMaterialLibrary(LUMIS_MATERIALS_DIR);
        const lumis::MaterialDefinition& lambert = materials.at("lambert");
        osg::StateSet* state = model->getOrCreateStateSet();
        state->setAttributeAndModes(lumis::buildProgram(lambert, {}));
        lumis::applyParameters(*state, lambert, {});
        const osg::Vec3 eye(0.0f, -1.0f, 0.4f);
        state->addUniform(new osg::Uniform("u_camera_position", eye));

        lumis::OffscreenRenderer renderer(320, 240); // EGL, no display needed
        renderer.setScene(rig.get());
        renderer.setCamera(osg::Matrixd::lookAt(eye, osg::Vec3(0.0f, 0.0f, 0.15f), osg::Vec3(0.0f, 0.0f, 1.0f)),
                           osg::Matrixd::perspective(40.0, 320.0 / 240.0, 0.05, 10.0));
        cv::Mat bgr;
        cv::cvtColor(renderer.renderRgba8(), bgr, cv::COLOR_RGBA2BGR);
        if (!cv::imwrite(argv[3], bgr))
            throw lumis::Error(std::string("cannot write '") + argv[3] + "'");
        std::printf("%s: %zu light(s)\n", argv[3], estimate.lights.size());
        return 0;
    } catch (const lumis::Error& e) {
        std::fprintf(stderr, "lit_object: %s\n", e.what());
        return 1;
    }
}
