#pragma once
// The AR frame in one pass (docs/rendering.md, "The composite"): the camera frame drawn first
// (VideoBackground, alpha 0), the modelled real surfaces over it with the shadow catcher's
// COMPOSITE program and a multiplying blend — each pixel of the frame times the factor the
// virtual objects' shadows and occlusion make there (lumis/core/composite/shadow_ratio.hpp) — and
// the virtual objects over both (alpha 1). One render, one readback: RGB is the composite, alpha
// the objects' coverage.
#include <lumis/core/composite/shadow_ratio.hpp>
#include <lumis/scene/materials/material_definition.hpp>
#include <lumis/scene/render/offscreen_renderer.hpp>

#include <opencv2/core/mat.hpp>
#include <osg/Group>
#include <osg/Node>
#include <osg/ref_ptr>

namespace lumis {

class VideoBackground;

struct ArFrame {
    cv::Mat mask;      // CV_32FC1 coverage of the virtual objects
    cv::Mat composite; // CV_32FC3 linear: the final AR frame
    double render_ms = 0, composite_ms = 0; // the pass (upload, draw, readback); splitting it
};

class ArCompositor {
public:
    // `catcher`: the shadow_catcher material (its COMPOSITE variant draws the real surfaces).
    // Put background() first under the scene root and the real surfaces under receivers(); the
    // materials there must have u_linear_output set. Throws lumis::Error when the material has no
    // COMPOSITE variant.
    ArCompositor(OffscreenRenderer& renderer, const MaterialDefinition& catcher);
    ~ArCompositor();
    ArCompositor(const ArCompositor&) = delete;
    ArCompositor& operator=(const ArCompositor&) = delete;

    osg::Node* background();
    osg::Group* receivers();

    void setForm(CompositeForm form);
    CompositeForm form() const { return form_; }

    // Off: no background, and the receivers draw with their own materials (an editor's free
    // camera: the modelled real scene, no frame to composite over). render() switches it on.
    void setEnabled(bool enabled);

    // `camera` is the AR camera frame, linear RGB CV_32FC3 of the renderer's size.
    ArFrame render(const cv::Mat& camera);

private:
    OffscreenRenderer& renderer_;
    osg::ref_ptr<VideoBackground> background_;
    osg::ref_ptr<osg::Group> receivers_;
    osg::ref_ptr<osg::StateSet> composite_state_;
    osg::ref_ptr<osg::Uniform> differential_, viewport_size_;
    CompositeForm form_ = CompositeForm::Ratio;
};

} // namespace lumis
