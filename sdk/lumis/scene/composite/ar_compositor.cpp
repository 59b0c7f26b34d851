#include <lumis/scene/composite/ar_compositor.hpp>

#include <lumis/core/error.hpp>
#include <lumis/scene/materials/material_program.hpp>
#include <lumis/scene/materials/shader_interface.hpp>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <osg/BlendFunc>
#include <osg/Scissor>

#include <algorithm>
#include <chrono>

namespace lumis {
namespace {

// Drawn before the objects (the default bin, 0): the objects then depth-test against the real
// surfaces, so real geometry hides what is behind it.
constexpr int kReceiverBin = -1;

} // namespace

ArCompositor::ArCompositor(OffscreenRenderer& renderer, const MaterialDefinition& catcher) : renderer_(renderer)
{
    const auto& defines = catcher.defines;
    if (std::find(defines.begin(), defines.end(), "COMPOSITE") == defines.end())
        throw Error("AR compositor: the material '" + catcher.name + "' (" + catcher.file +
                    ") has no COMPOSITE variant to draw the real surfaces with");
    receivers_ = new osg::Group;
    receivers_->setName("lumis AR receivers");

    // What the real surfaces draw with in the composite: the catcher's COMPOSITE program over
    // their own state (OVERRIDE), blended into the frame (alpha kept).
    composite_state_ = new osg::StateSet;
    std::map<std::string, ParameterValue> values;
    for (const MaterialParameter& p : catcher.parameters)
        values[p.name] = p.default_value;
    applyParameters(*composite_state_, catcher, values);
    // The surface's own u_albedo (the floor's: the catcher albedo of the settings) is the one.
    composite_state_->removeUniform(std::string(kParameterUniformPrefix) + "albedo");
    constexpr auto forced = osg::StateAttribute::ON | osg::StateAttribute::OVERRIDE;
    composite_state_->setAttributeAndModes(buildProgram(catcher, {"SHADOWS", "COMPOSITE"}), forced);
    blend_ = new osg::BlendFunc;
    composite_state_->setAttributeAndModes(blend_, forced);
    composite_state_->setMode(GL_BLEND, forced);
    composite_state_->setRenderBinDetails(kReceiverBin, "RenderBin", osg::StateSet::OVERRIDE_RENDERBIN_DETAILS);
    differential_ = new osg::Uniform((std::string(kParameterUniformPrefix) + "differential").c_str(), false);
    composite_state_->addUniform(differential_);
    scissor_ = new osg::Scissor(0, 0, renderer.width(), renderer.height());
    composite_state_->setAttributeAndModes(scissor_, forced);
    setForm(form_);
}

void ArCompositor::setRegion(const std::optional<ScreenRect>& region)
{
    if (region)
        scissor_->setScissor(region->x, region->y, region->width, region->height);
    else
        scissor_->setScissor(0, 0, renderer_.width(), renderer_.height());
}

ArCompositor::~ArCompositor() = default;

osg::Group* ArCompositor::receivers() { return receivers_.get(); }

void ArCompositor::setForm(CompositeForm form)
{
    form_ = form;
    differential_->set(form == CompositeForm::Differential);
    // ratio: frame × factor; differential: frame + (−ρ/π·change). Alpha stays the frame's.
    if (form == CompositeForm::Ratio)
        blend_->setFunction(GL_DST_COLOR, GL_ZERO, GL_ZERO, GL_ONE);
    else
        blend_->setFunction(GL_ONE, GL_ONE, GL_ZERO, GL_ONE);
}

void ArCompositor::setEnabled(bool enabled)
{
    receivers_->setStateSet(enabled ? composite_state_.get() : nullptr);
}

ArFrame ArCompositor::render(const cv::Mat& camera)
{
    if (camera.type() != CV_32FC3 || camera.cols != renderer_.width() || camera.rows != renderer_.height())
        throw Error("AR compositor: the camera frame must be linear float RGB of " + std::to_string(renderer_.width()) +
                    "x" + std::to_string(renderer_.height()));
    const auto start = std::chrono::steady_clock::now();
    renderer_.setFloatBackground(camera, 0.0f);
    setEnabled(true);
    cv::Mat rgba;
    try {
        rgba = renderer_.renderRgbaFloat();
    } catch (...) {
        setEnabled(false);
        renderer_.setFloatBackground(cv::Mat());
        throw;
    }
    setEnabled(false);
    renderer_.setFloatBackground(cv::Mat());
    ArFrame frame;
    frame.render_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    const auto split_start = std::chrono::steady_clock::now();
    // One pass: RGB (the differential form subtracts: where the model takes more light than the
    // camera saw, 0) and alpha apart.
    frame.composite.create(rgba.size(), CV_32FC3);
    frame.mask.create(rgba.size(), CV_32FC1);
    for (int y = 0; y < rgba.rows; ++y) {
        const float* in = rgba.ptr<float>(y);
        float* rgb = frame.composite.ptr<float>(y);
        float* coverage = frame.mask.ptr<float>(y);
        for (int x = 0; x < rgba.cols; ++x, in += 4, rgb += 3) {
            rgb[0] = std::max(in[0], 0.0f);
            rgb[1] = std::max(in[1], 0.0f);
            rgb[2] = std::max(in[2], 0.0f);
            coverage[x] = in[3];
        }
    }
    frame.composite_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - split_start).count();
    return frame;
}

} // namespace lumis
