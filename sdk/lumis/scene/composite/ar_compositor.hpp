#pragma once
// The AR frame in one pass (docs/rendering.md, "The composite"): the camera frame is copied into
// the float colour buffer (OffscreenRenderer::setFloatBackground, alpha 0: no full-screen draw),
// the modelled real surfaces are drawn over it with the shadow catcher's COMPOSITE program and a
// blend that applies the change the virtual objects make to the light there
// (lumis/core/composite/shadow_ratio.hpp) — the frame times E_oc/E_un (ratio), or the frame less
// ρ/π·(E_un − E_oc) (differential) — and the virtual objects over both (alpha 1). One render, one
// readback: RGB is the composite, alpha the objects' coverage.
#include <lumis/core/composite/shadow_ratio.hpp>
#include <lumis/scene/composite/receiver_region.hpp>
#include <lumis/scene/materials/material_definition.hpp>
#include <lumis/scene/render/offscreen_renderer.hpp>

#include <opencv2/core/mat.hpp>
#include <osg/Group>
#include <osg/ref_ptr>

namespace osg {
class BlendFunc;
class Scissor;
}

namespace lumis {

struct ArFrame {
    cv::Mat mask;      // CV_32FC1 coverage of the virtual objects
    cv::Mat composite; // CV_32FC3 linear: the final AR frame
    double render_ms = 0;    // the pass: the frame's upload, the draw and the readback
    double composite_ms = 0; // splitting the readback into composite and mask
};

class ArCompositor {
public:
    // `catcher`: the shadow_catcher material (its COMPOSITE variant draws the real surfaces).
    // Put the real surfaces under receivers(); the materials in the scene must have
    // u_linear_output set. Throws lumis::Error when the material has no COMPOSITE variant.
    ArCompositor(OffscreenRenderer& renderer, const MaterialDefinition& catcher);
    ~ArCompositor();
    ArCompositor(const ArCompositor&) = delete;
    ArCompositor& operator=(const ArCompositor&) = delete;

    osg::Group* receivers();

    void setForm(CompositeForm form);
    CompositeForm form() const { return form_; }

    // Where the receivers are drawn (receiverRegion): a scissor rectangle, nullopt for the whole
    // view (the default). Beyond it the frame stays the camera's.
    void setRegion(const std::optional<ScreenRect>& region);

    // Off: the receivers draw with their own materials over the clear colour (an editor's free
    // camera: the modelled real scene, no frame to composite over). render() switches it on
    // for its pass.
    void setEnabled(bool enabled);

    // `camera` is the AR camera frame, linear RGB CV_32FC3 of the renderer's size.
    ArFrame render(const cv::Mat& camera);

private:
    OffscreenRenderer& renderer_;
    osg::ref_ptr<osg::Group> receivers_;
    osg::ref_ptr<osg::StateSet> composite_state_;
    osg::ref_ptr<osg::BlendFunc> blend_;
    osg::ref_ptr<osg::Scissor> scissor_;
    osg::ref_ptr<osg::Uniform> differential_;
    CompositeForm form_ = CompositeForm::Ratio;
};

} // namespace lumis
