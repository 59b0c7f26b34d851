#include "still_estimate.hpp"

#include <lumis/core/capture/file_sources.hpp>
#include <lumis/core/error.hpp>
#include <lumis/core/image/color.hpp>
#include <lumis/core/image/image_io.hpp>
#include <lumis/scene/live/still_frame.hpp>

#include <opencv2/imgproc.hpp>

#include <chrono>

namespace lumis::editor {
namespace {

// Whether `have` gives everything `want` asks for (local samples are not compared: a still frame
// has them all after one run with the same objects).
bool covers(const PipelineDemand& have, const PipelineDemand& want)
{
    return (have.lights || !want.lights) && (have.ambient_sh || !want.ambient_sh) &&
           (have.environment || !want.environment) && (have.glossy_environment || !want.glossy_environment) &&
           have.local_samples.size() >= want.local_samples.size();
}

} // namespace

cv::Mat linearToSrgb8(const cv::Mat& linear_rgb)
{
    // A table over 4096 steps of [0, 1] is exact to the 8-bit output.
    static const std::vector<unsigned char> table = [] {
        std::vector<unsigned char> t(4097);
        for (int i = 0; i <= 4096; ++i)
            t[static_cast<std::size_t>(i)] =
                static_cast<unsigned char>(std::lround(255.0f * color::linearToSrgb(static_cast<float>(i) / 4096.0f)));
        return t;
    }();
    cv::Mat out(linear_rgb.size(), CV_8UC3);
    for (int y = 0; y < linear_rgb.rows; ++y) {
        const float* in = linear_rgb.ptr<float>(y);
        unsigned char* o = out.ptr<unsigned char>(y);
        for (int x = 0; x < linear_rgb.cols * 3; ++x) {
            const float v = in[x];
            const int index = v > 0.0f ? (v < 1.0f ? static_cast<int>(v * 4096.0f + 0.5f) : 4096) : 0;
            o[x] = table[static_cast<std::size_t>(index)];
        }
    }
    return out;
}

void StillEstimate::load(const SceneDocument& document)
{
    const SceneSettings& settings = document.settings();
    pipeline_.reset();
    outputs_ = nullptr;
    panorama_ = {};
    panorama_preview_.release();
    error_.clear();
    served_ = {};
    fresh_ = true;
    ++version_;
    const int width = settings.camera.width > 0 ? settings.camera.width : 960;
    const int height = settings.camera.height > 0 ? settings.camera.height : 540;
    camera_frame_ = cv::Mat(height, width, CV_32FC3, cv::Scalar(0.18, 0.18, 0.18));
    try {
        if (!settings.frame.empty()) {
            cv::Mat frame = readLinearImage(document.resolvePath(settings.frame)).rgb;
            if (frame.cols != width || frame.rows != height)
                cv::resize(frame, frame, cv::Size(width, height), 0, 0, cv::INTER_AREA);
            camera_frame_ = frame;
        }
        if (!settings.panorama.empty()) {
            panorama_ = readImageFrame(document.resolvePath(settings.panorama));
            cv::Mat linear;
            if (panorama_.format == PixelFormat::RgbFloat)
                linear = panorama_.data;
            else
                panorama_.data.convertTo(linear, CV_32FC3, 1.0 / 255.0); // sRGB shown as it is below
            cv::Mat small;
            const double scale = std::min(1.0, 1024.0 / linear.cols);
            cv::resize(linear, small, cv::Size(), scale, scale, cv::INTER_AREA);
            panorama_preview_ = panorama_.format == PixelFormat::RgbFloat ? linearToSrgb8(small) : cv::Mat();
            if (panorama_preview_.empty())
                small.convertTo(panorama_preview_, CV_8UC3, 255.0);
        }
    } catch (const Error& e) {
        error_ = e.what();
        panorama_ = {};
    }
    ar_.format = PixelFormat::RgbFloat;
    ar_.data = camera_frame_;
    ar_.width = width;
    ar_.height = height;
    if (hasPanorama() && settings.camera.width > 0) {
        FramePipelineOptions options = FramePipelineOptions::stillFrame(settings.camera);
        applyEstimateSettings(settings.estimate, options);
        options.filter_lights = false; // one frame: nothing to filter
        pipeline_ = std::make_unique<FramePipeline>(options);
    }
}

bool StillEstimate::update(const PipelineDemand& demand)
{
    if (!pipeline_ || (!fresh_ && covers(served_, demand)))
        return false;
    PipelineDemand run = demand;
    run.lights = true; // the light panel shows them whatever the materials read
    run.ambient_sh = true;
    run.ar_frame = false;
    run.camera_pose = false;
    const auto start = std::chrono::steady_clock::now();
    try {
        outputs_ = &pipeline_->process(&panorama_, &ar_, run);
    } catch (const Error& e) {
        error_ = e.what();
        pipeline_.reset();
        outputs_ = nullptr;
        return false;
    }
    last_run_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    served_ = run;
    fresh_ = false;
    ++version_;
    return true;
}

const LightEstimate& StillEstimate::estimate() const
{
    static const LightEstimate none;
    return outputs_ ? outputs_->estimate : none;
}

} // namespace lumis::editor
