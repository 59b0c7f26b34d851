#include <lumis/scene/composite/ar_compositor.hpp>

#include <lumis/core/composite/differential_composite.hpp>
#include <lumis/core/error.hpp>

#include <opencv2/imgproc.hpp>

#include <chrono>

namespace lumis {
namespace {

double msSince(std::chrono::steady_clock::time_point start)
{
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

// Shows or hides a node for one pass and restores its mask afterwards.
class NodeMaskScope {
public:
    NodeMaskScope(osg::Node* node, bool visible) : node_(node), mask_(node ? node->getNodeMask() : 0u)
    {
        if (node_ && !visible)
            node_->setNodeMask(0);
    }
    ~NodeMaskScope()
    {
        if (node_)
            node_->setNodeMask(mask_);
    }
    NodeMaskScope(const NodeMaskScope&) = delete;
    NodeMaskScope& operator=(const NodeMaskScope&) = delete;

private:
    osg::Node* node_;
    unsigned mask_;
};

} // namespace

ArFrame ArCompositor::render(const cv::Mat& camera)
{
    if (camera.type() != CV_32FC3 || camera.cols != renderer_.width() || camera.rows != renderer_.height())
        throw Error("AR compositor: the camera frame must be linear float RGB of " + std::to_string(renderer_.width()) +
                    "x" + std::to_string(renderer_.height()));
    const auto start = std::chrono::steady_clock::now();
    ArFrame frame;
    cv::cvtColor(renderer_.renderRgbaFloat(), frame.with_virtual, cv::COLOR_RGBA2RGB);
    {
        const NodeMaskScope hide_virtual(virtual_root_.get(), false);
        cv::cvtColor(renderer_.renderRgbaFloat(), frame.real_only, cv::COLOR_RGBA2RGB);
    }
    {
        // Coverage: the virtual objects alone over a transparent background (their alpha is 1).
        const NodeMaskScope hide_real(real_root_.get(), false);
        cv::extractChannel(renderer_.renderRgbaFloat(), frame.mask, 3);
    }
    frame.render_ms = msSince(start);
    const auto composite_start = std::chrono::steady_clock::now();
    frame.composite = differentialComposite(camera, frame.with_virtual, frame.real_only, frame.mask);
    frame.composite_ms = msSince(composite_start);
    return frame;
}

} // namespace lumis
