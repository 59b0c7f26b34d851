#include <lumis/scene/composite/ar_compositor.hpp>

#include <lumis/core/error.hpp>
#include <lumis/scene/materials/material_program.hpp>
#include <lumis/scene/materials/shader_interface.hpp>
#include <lumis/scene/nodes/video_background.hpp>

#include <opencv2/core.hpp>
#include <osg/BlendFunc>

#include <algorithm>
#include <chrono>

namespace lumis {
namespace {

// Drawn before the objects (the default bin, 0) and after the background camera (nested, −1):
// the objects then depth-test against the real surfaces, so real geometry hides what is behind it.
constexpr int kReceiverBin = -1;
// The background's node mask: neither casts nor receives, so no shadow camera draws it.
constexpr unsigned kBackgroundMask = 0x4;

} // namespace

ArCompositor::ArCompositor(OffscreenRenderer& renderer, const MaterialDefinition& catcher) : renderer_(renderer)
{
    const auto& defines = catcher.defines;
    if (std::find(defines.begin(), defines.end(), "COMPOSITE") == defines.end())
        throw Error("AR compositor: the material '" + catcher.name + "' (" + catcher.file +
                    ") has no COMPOSITE variant to draw the real surfaces with");
    background_ = new VideoBackground(0.0f);
    background_->setNodeMask(kBackgroundMask);
    // The frame is drawn at its own size: nearest texels keep every pixel exact.
    background_->texture()->setFilter(osg::Texture::MIN_FILTER, osg::Texture::NEAREST);
    background_->texture()->setFilter(osg::Texture::MAG_FILTER, osg::Texture::NEAREST);
    receivers_ = new osg::Group;
    receivers_->setName("lumis AR receivers");

    // What the real surfaces draw with in the composite: the catcher's COMPOSITE program and the
    // frame, over their own state (OVERRIDE), multiplying the frame's colour and keeping alpha.
    composite_state_ = new osg::StateSet;
    std::map<std::string, ParameterValue> values;
    for (const MaterialParameter& p : catcher.parameters)
        values[p.name] = p.default_value;
    applyParameters(*composite_state_, catcher, values);
    // The surface's own u_albedo (the floor's: the catcher albedo of the settings) is the one.
    composite_state_->removeUniform(std::string(kParameterUniformPrefix) + "albedo");
    constexpr auto forced = osg::StateAttribute::ON | osg::StateAttribute::OVERRIDE;
    composite_state_->setAttributeAndModes(buildProgram(catcher, {"SHADOWS", "COMPOSITE"}), forced);
    // On a unit of its own: the surfaces' materials bind PROTECTED defaults on unit 0.
    composite_state_->setTextureAttributeAndModes(kCompositeFrameTextureUnit, background_->texture(), forced);
    composite_state_->addUniform(new osg::Uniform(kCompositeFrameSampler, static_cast<int>(kCompositeFrameTextureUnit)));
    composite_state_->setAttributeAndModes(new osg::BlendFunc(GL_DST_COLOR, GL_ZERO, GL_ZERO, GL_ONE), forced);
    composite_state_->setMode(GL_BLEND, forced);
    composite_state_->setRenderBinDetails(kReceiverBin, "RenderBin", osg::StateSet::OVERRIDE_RENDERBIN_DETAILS);
    differential_ = new osg::Uniform((std::string(kParameterUniformPrefix) + "differential").c_str(), form_ == CompositeForm::Differential);
    viewport_size_ = new osg::Uniform(kViewportSizeUniform, osg::Vec2(static_cast<float>(renderer.width()),
                                                                      static_cast<float>(renderer.height())));
    composite_state_->addUniform(differential_);
    composite_state_->addUniform(viewport_size_);
    setEnabled(false);
}

ArCompositor::~ArCompositor() = default;

osg::Node* ArCompositor::background() { return background_.get(); }
osg::Group* ArCompositor::receivers() { return receivers_.get(); }

void ArCompositor::setForm(CompositeForm form)
{
    form_ = form;
    differential_->set(form == CompositeForm::Differential);
}

void ArCompositor::setEnabled(bool enabled)
{
    background_->setNodeMask(enabled ? kBackgroundMask : 0u);
    receivers_->setStateSet(enabled ? composite_state_.get() : nullptr);
}

ArFrame ArCompositor::render(const cv::Mat& camera)
{
    if (camera.type() != CV_32FC3 || camera.cols != renderer_.width() || camera.rows != renderer_.height())
        throw Error("AR compositor: the camera frame must be linear float RGB of " + std::to_string(renderer_.width()) +
                    "x" + std::to_string(renderer_.height()));
    const auto start = std::chrono::steady_clock::now();
    background_->update(camera);
    setEnabled(true);
    cv::Mat rgba = renderer_.renderRgbaFloat();
    setEnabled(false);
    ArFrame frame;
    frame.render_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    const auto split_start = std::chrono::steady_clock::now();
    cv::Mat channels[4];
    cv::split(rgba, channels);
    cv::merge(channels, 3, frame.composite);
    frame.mask = channels[3];
    frame.composite_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - split_start).count();
    return frame;
}

} // namespace lumis
