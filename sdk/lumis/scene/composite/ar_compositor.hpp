#pragma once
// The AR frame: the modelled real scene (the catcher floor, later the reconstructed mesh) and the
// virtual objects rendered in linear float, once with and once without the virtual objects, then
// composited over the camera frame by differential rendering (lumis/core/composite/differential_composite.hpp).
#include <lumis/scene/render/offscreen_renderer.hpp>

#include <opencv2/core/mat.hpp>
#include <osg/Node>
#include <osg/ref_ptr>

namespace lumis {

struct ArFrame {
    cv::Mat with_virtual; // CV_32FC3 linear: real model + virtual objects
    cv::Mat real_only;    // CV_32FC3 linear: the real model alone
    cv::Mat mask;         // CV_32FC1 coverage of the virtual objects
    cv::Mat composite;    // CV_32FC3 linear: the final AR frame
    double render_ms = 0, composite_ms = 0;
};

class ArCompositor {
public:
    // `real_root` and `virtual_root` are nodes of the renderer's scene (the materials there must
    // have u_linear_output set). The passes switch them on and off by node mask — not by the
    // camera's cull mask, which osgShadow's ViewDependentShadowMap combines with its own masks,
    // and which would leave hidden objects casting shadows.
    ArCompositor(OffscreenRenderer& renderer, osg::Node* real_root, osg::Node* virtual_root)
        : renderer_(renderer), real_root_(real_root), virtual_root_(virtual_root)
    {
    }

    // `camera` is the AR camera frame, linear RGB CV_32FC3 of the renderer's size.
    ArFrame render(const cv::Mat& camera);

private:
    OffscreenRenderer& renderer_;
    osg::ref_ptr<osg::Node> real_root_, virtual_root_;
};

} // namespace lumis
