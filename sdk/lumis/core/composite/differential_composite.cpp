#include <lumis/core/composite/differential_composite.hpp>

#include <lumis/core/error.hpp>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdint>

namespace lumis {
namespace {

cv::Mat rgb(const cv::Mat& m, const char* what)
{
    if (m.type() == CV_32FC3)
        return m;
    if (m.type() == CV_32FC4) {
        cv::Mat out;
        cv::cvtColor(m, out, cv::COLOR_RGBA2RGB);
        return out;
    }
    throw Error(std::string("differential composite: ") + what + " must be float RGB or RGBA, got " +
                cv::typeToString(m.type()));
}

} // namespace

cv::Mat differentialComposite(const cv::Mat& camera_in, const cv::Mat& with_in, const cv::Mat& real_in,
                              const cv::Mat& mask)
{
    if (camera_in.empty() || camera_in.size() != with_in.size() || camera_in.size() != real_in.size() ||
        camera_in.size() != mask.size())
        throw Error("differential composite: the camera frame, both renders and the mask must have one size");
    if (mask.type() != CV_8UC1 && mask.type() != CV_32FC1)
        throw Error("differential composite: the mask must be CV_8UC1 or CV_32FC1, got " + cv::typeToString(mask.type()));
    const cv::Mat camera = rgb(camera_in, "the camera frame");
    const cv::Mat with_virtual = rgb(with_in, "the render with the virtual objects");
    const cv::Mat real_only = rgb(real_in, "the render of the real scene");
    cv::Mat out(camera.size(), CV_32FC3);
    for (int y = 0; y < camera.rows; ++y) {
        const auto* c = camera.ptr<cv::Vec3f>(y);
        const auto* w = with_virtual.ptr<cv::Vec3f>(y);
        const auto* r = real_only.ptr<cv::Vec3f>(y);
        auto* o = out.ptr<cv::Vec3f>(y);
        for (int x = 0; x < camera.cols; ++x) {
            const float a = mask.type() == CV_8UC1 ? (mask.at<std::uint8_t>(y, x) ? 1.0f : 0.0f)
                                                   : std::clamp(mask.at<float>(y, x), 0.0f, 1.0f);
            for (int k = 0; k < 3; ++k) {
                const float real = c[x][k] + (w[x][k] - r[x][k]);
                o[x][k] = std::max(0.0f, a * w[x][k] + (1.0f - a) * real);
            }
        }
    }
    return out;
}

} // namespace lumis
