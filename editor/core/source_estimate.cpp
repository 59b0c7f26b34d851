#include <editor/core/source_estimate.hpp>

#include <lumis/core/capture/detail/frame_decode.hpp>
#include <lumis/core/capture/dual_fisheye.hpp>
#include <lumis/core/error.hpp>
#include <lumis/core/image/color.hpp>
#include <lumis/scene/live/still_frame.hpp>

#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cmath>
#include <optional>

namespace lumis::editor {
namespace {

constexpr int kDefaultWidth = 960, kDefaultHeight = 540;
constexpr int kPreviewWidth = 1024;

// Whether `have` gives everything `want` asks for (local samples are not compared: a still frame
// has them all after one run with the same objects).
bool covers(const PipelineDemand& have, const PipelineDemand& want)
{
    return (have.lights || !want.lights) && (have.ambient_sh || !want.ambient_sh) &&
           (have.environment || !want.environment) && (have.glossy_environment || !want.glossy_environment) &&
           have.local_samples.size() >= want.local_samples.size();
}

cv::Mat previewOf(const cv::Mat& linear)
{
    cv::Mat small;
    const double scale = std::min(1.0, static_cast<double>(kPreviewWidth) / linear.cols);
    cv::resize(linear, small, cv::Size(), scale, scale, cv::INTER_AREA);
    return linearToSrgb8(small);
}

void appendLine(std::string& to, const std::string& line)
{
    if (line.empty())
        return;
    if (!to.empty())
        to += "\n";
    to += line;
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

SourceEstimate::SourceEstimate() = default;
SourceEstimate::~SourceEstimate() = default;

void SourceEstimate::load(const SceneDocument& document)
{
    const SceneSettings& settings = document.settings();
    const auto resolved = [&](const std::string& path) { return path.empty() ? std::string() : document.resolvePath(path); };
    const std::string frame_location = resolved(settings.frame), panorama_location = resolved(settings.panorama);
    const std::string calibration_location = resolved(settings.panorama_calibration);
    // Sources that are where they were stay open, on the frame they show (another detection
    // setting estimates that frame again; a recording does not restart).
    if (!frame_ || frame_->location() != frame_location)
        frame_.reset();
    if (!panorama_ || panorama_->location() != panorama_location || calibration_location != calibration_location_)
        panorama_.reset();
    pipeline_.reset();
    outputs_ = nullptr;
    panorama_preview_.release();
    load_error_.clear();
    run_error_.clear();
    served_ = {};
    fresh_ = true;
    new_panorama_ = new_ar_ = false;
    ++version_;
    ++panorama_version_;
    camera_ = settings.camera;
    const int width = camera_.width > 0 ? camera_.width : kDefaultWidth;
    const int height = camera_.height > 0 ? camera_.height : kDefaultHeight;
    camera_frame_ = cv::Mat(height, width, CV_32FC3, cv::Scalar(0.18, 0.18, 0.18));
    ar_ = {};
    ar_.format = PixelFormat::RgbFloat;
    ar_.data = camera_frame_;
    ar_.width = width;
    ar_.height = height;
    ++camera_version_;
    // Each source on its own: a frame that cannot be read still leaves the 360° estimate.
    if (!frame_location.empty()) {
        try {
            if (!frame_)
                frame_ = std::make_unique<SourceStream>(frame_location);
            takeCameraFrame();
        } catch (const Error& e) {
            appendLine(load_error_, std::string("AR camera frame: ") + e.what());
            frame_.reset();
        }
    }
    if (!panorama_location.empty() && !panorama_) {
        try {
            calibration_location_ = calibration_location;
            dual_fisheye_.reset();
            if (!calibration_location.empty())
                dual_fisheye_ = readDualFisheyeCalibration(calibration_location);
            panorama_ = std::make_unique<SourceStream>(panorama_location);
        } catch (const Error& e) {
            appendLine(load_error_, std::string("360° source: ") + e.what());
            panorama_.reset();
        }
    }
    if (panorama_ && settings.camera.width > 0) {
        try {
            FramePipelineOptions options = FramePipelineOptions::stillFrame(settings.camera);
            // One frame has nothing to filter; a playing source gets the document's filter.
            options.filter_lights = panorama_->plays();
            applyEstimateSettings(settings.estimate, options);
            options.panorama_position = panoramaPositionOf(settings); // where pinned distances start
            const RealGeometry& geometry = real_geometry_.update(document);
            if (real_geometry_.loads() != real_geometry_loads_) { // the mesh is shared, not copied per load
                real_geometry_loads_ = real_geometry_.loads();
                real_planes_.clear();
                for (const TrackedPlane& plane : geometry.planes)
                    real_planes_.push_back(plane.plane);
                real_mesh_ = geometry.mesh ? std::make_shared<const Mesh>(*geometry.mesh) : nullptr;
            }
            options.real_planes = real_planes_; // unpinned lights: where their rays meet a ceiling or the mesh
            options.real_mesh = real_mesh_;
            options.dual_fisheye = dual_fisheye_;
            pipeline_ = std::make_unique<FramePipeline>(options);
        } catch (const Error& e) {
            appendLine(load_error_, std::string("estimate: ") + e.what());
        }
    } else if (panorama_ && panorama_->hasFrame() && !dual_fisheye_) {
        // No camera to register, so no estimate: the light panel still shows the 360° source.
        cv::Mat linear;
        decodeToLinear(panorama_->frame(), linear);
        panorama_preview_ = previewOf(linear);
    }
    refreshError();
}

void SourceEstimate::takeCameraFrame()
{
    const Frame& frame = frame_->frame();
    if (frame.data.empty())
        return;
    cv::Mat pixels;
    if (frame.format == PixelFormat::Rgb8 || frame.format == PixelFormat::RgbFloat)
        pixels = frame.data;
    else
        decodeToRgb8(frame, pixels); // a camera's YUYV or MJPEG
    // The intrinsics refer to the camera's size (the pipeline's registered camera too).
    if (pixels.cols != camera_frame_.cols || pixels.rows != camera_frame_.rows) {
        cv::Mat resized;
        cv::resize(pixels, resized, camera_frame_.size(), 0, 0, cv::INTER_AREA);
        pixels = resized;
    }
    camera_frame_ = pixels;
    ar_.data = pixels;
    ar_.format = pixels.type() == CV_32FC3 ? PixelFormat::RgbFloat : PixelFormat::Rgb8;
    ar_.width = pixels.cols;
    ar_.height = pixels.rows;
    ar_.timestamp_s = frame.timestamp_s;
    ar_.sequence = frame.sequence;
    new_ar_ = true;
    ++camera_version_;
}

bool SourceEstimate::plays() const
{
    return (frame_ && frame_->plays()) || (panorama_ && panorama_->plays());
}

bool SourceEstimate::advance(bool playing, bool step, double dt_s)
{
    bool camera_new = false;
    try {
        if (frame_ && frame_->advance(playing, step, dt_s)) {
            takeCameraFrame();
            camera_new = true;
        }
    } catch (const Error& e) {
        appendLine(run_error_, std::string("AR camera frame: ") + e.what()); // a camera frame that does not decode
    }
    if (panorama_ && panorama_->advance(playing, step, dt_s))
        new_panorama_ = true;
    refreshError();
    return camera_new;
}

bool SourceEstimate::update(const PipelineDemand& demand)
{
    if (!pipeline_)
        return false;
    const bool panorama_due = hasPanorama() && (fresh_ || new_panorama_ || !covers(served_, demand));
    const bool ar_due = new_ar_ && !demand.local_samples.empty(); // local samples are cut from it
    if (!panorama_due && !ar_due)
        return false;
    PipelineDemand run = demand;
    run.lights = true; // the light panel shows them whatever the materials read
    run.ambient_sh = true;
    run.ar_frame = false;
    run.camera_pose = false;
    const auto start = std::chrono::steady_clock::now();
    try {
        outputs_ = &pipeline_->process(panorama_due ? &panorama_->frame() : nullptr, &ar_, run);
        run_error_.clear();
    } catch (const Error& e) {
        // This frame is not estimated; the last estimate stays and the next frame tries again.
        run_error_ = std::string("estimate: ") + e.what();
    }
    last_run_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (panorama_due)
        served_ = run;
    fresh_ = new_panorama_ = new_ar_ = false;
    refreshError();
    if (!run_error_.empty())
        return false;
    if (outputs_->panorama) {
        panorama_preview_ = previewOf(outputs_->panorama->rgb); // stitched when the source is dual-fisheye
        ++panorama_version_;
    }
    ++version_;
    return true;
}

const LightEstimate& SourceEstimate::estimate() const
{
    static const LightEstimate none;
    return outputs_ ? outputs_->estimate : none;
}

void SourceEstimate::refreshError()
{
    std::string error = load_error_;
    if (frame_)
        appendLine(error, frame_->problem());
    if (panorama_)
        appendLine(error, panorama_->problem());
    appendLine(error, run_error_);
    if (error != error_) {
        error_ = std::move(error);
        ++problem_version_;
    }
}

} // namespace lumis::editor
