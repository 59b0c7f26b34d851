#include "scene/composite/ar_compositor.hpp"

#include "core/composite/differential_composite.hpp"
#include "core/error.hpp"

#include <opencv2/imgproc.hpp>
#include <osgViewer/Viewer>

#include <chrono>

namespace lumis {
namespace {

double msSince(std::chrono::steady_clock::time_point start)
{
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

} // namespace

ArFrame ArCompositor::render(const cv::Mat& camera)
{
    if (camera.type() != CV_32FC3 || camera.cols != renderer_.width() || camera.rows != renderer_.height())
        throw Error("AR compositor: the camera frame must be linear float RGB of " + std::to_string(renderer_.width()) +
                    "x" + std::to_string(renderer_.height()));
    osg::Camera* view = renderer_.viewer().getCamera();
    const unsigned old_mask = view->getCullMask();
    const auto start = std::chrono::steady_clock::now();
    ArFrame frame;
    cv::Mat rgba;
    view->setCullMask(kRealSceneMask | kVirtualObjectMask);
    rgba = renderer_.renderRgbaFloat();
    cv::cvtColor(rgba, frame.with_virtual, cv::COLOR_RGBA2RGB);
    view->setCullMask(kRealSceneMask);
    rgba = renderer_.renderRgbaFloat();
    cv::cvtColor(rgba, frame.real_only, cv::COLOR_RGBA2RGB);
    // Coverage: the virtual objects alone over a transparent background (their alpha is 1).
    view->setCullMask(kVirtualObjectMask);
    rgba = renderer_.renderRgbaFloat();
    cv::extractChannel(rgba, frame.mask, 3);
    view->setCullMask(old_mask);
    frame.render_ms = msSince(start);
    const auto composite_start = std::chrono::steady_clock::now();
    frame.composite = differentialComposite(camera, frame.with_virtual, frame.real_only, frame.mask);
    frame.composite_ms = msSince(composite_start);
    return frame;
}

} // namespace lumis
