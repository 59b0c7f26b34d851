#pragma once
// The AR frame: the modelled real scene (node mask kRealSceneMask: the catcher floor, later the
// reconstructed mesh) and the virtual objects (kVirtualObjectMask) rendered in linear float,
// once with and once without the virtual objects, then composited over the camera frame by
// differential rendering (core/composite/differential_composite.hpp).
#include "scene/render/offscreen_renderer.hpp"

#include <opencv2/core/mat.hpp>

namespace lumis {

inline constexpr unsigned kRealSceneMask = 0x1;
inline constexpr unsigned kVirtualObjectMask = 0x2;

struct ArFrame {
    cv::Mat with_virtual; // CV_32FC3 linear: real model + virtual objects
    cv::Mat real_only;    // CV_32FC3 linear: the real model alone
    cv::Mat mask;         // CV_32FC1 coverage of the virtual objects
    cv::Mat composite;    // CV_32FC3 linear: the final AR frame
    double render_ms = 0, composite_ms = 0;
};

class ArCompositor {
public:
    // Renders through `renderer` (its scene must hold both kinds of nodes, with u_linear_output
    // set so the shaders write linear radiance).
    explicit ArCompositor(OffscreenRenderer& renderer) : renderer_(renderer) {}

    // `camera` is the AR camera frame, linear RGB CV_32FC3 of the renderer's size.
    ArFrame render(const cv::Mat& camera);

private:
    OffscreenRenderer& renderer_;
};

} // namespace lumis
