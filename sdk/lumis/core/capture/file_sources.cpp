#include <lumis/core/capture/file_sources.hpp>

#include <lumis/core/error.hpp>
#include <lumis/core/image/image_header.hpp>
#include <lumis/core/image/image_io.hpp>
#include <lumis/core/io/file_io.hpp>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <optional>

namespace lumis {
namespace {

bool isHdrFile(const std::string& path)
{
    const std::string ext = lowerExtension(path);
    return ext == ".exr" || ext == ".hdr" || ext == ".pic";
}

// A validated sequence pattern: the text around its one conversion and the conversion's width.
struct SequencePattern {
    std::string before, after;
    int width = 0;     // minimum digits (0: none)
    bool zero = false; // "%0Nd": padded with zeros, else with spaces
};

// Exactly one %d, %Nd or %0Nd conversion with N ≤ kMaxSequencePatternWidth and no other '%'
// ("%%" is a literal percent sign). Formatted by hand, never through printf.
std::optional<SequencePattern> parsePattern(const std::string& pattern)
{
    SequencePattern parsed;
    int conversions = 0;
    std::string* text = &parsed.before;
    for (std::size_t i = 0; i < pattern.size(); ++i) {
        if (pattern[i] != '%') {
            *text += pattern[i];
            continue;
        }
        if (i + 1 < pattern.size() && pattern[i + 1] == '%') {
            *text += '%';
            ++i;
            continue;
        }
        std::size_t j = i + 1;
        parsed.zero = j < pattern.size() && pattern[j] == '0';
        std::size_t digits = 0;
        int width = 0;
        while (j < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[j]))) {
            if (++digits > 2)
                return std::nullopt;
            width = 10 * width + (pattern[j] - '0');
            ++j;
        }
        if (j >= pattern.size() || pattern[j] != 'd' || width > kMaxSequencePatternWidth || ++conversions > 1)
            return std::nullopt;
        parsed.width = width;
        text = &parsed.after;
        i = j;
    }
    if (conversions != 1)
        return std::nullopt;
    return parsed;
}

std::string formatPattern(const SequencePattern& p, long long index)
{
    std::string number = std::to_string(index);
    if (number.size() < static_cast<std::size_t>(p.width))
        number.insert(0, static_cast<std::size_t>(p.width) - number.size(), p.zero ? '0' : ' ');
    return p.before + number + p.after;
}

[[noreturn]] void tooManyFrames(const std::string& location)
{
    throw Error(location + ": more than " + std::to_string(kMaxSequenceFrames) +
                " images in the sequence (kMaxSequenceFrames); split it");
}

std::vector<std::string> listSequence(const std::string& location)
{
    std::vector<std::string> files;
    namespace fs = std::filesystem;
    std::error_code ec;
    if (fs::is_directory(location, ec)) {
        for (const auto& entry : fs::directory_iterator(location, ec)) {
            if (entry.is_regular_file() && isImageFile(entry.path().string())) {
                if (files.size() >= kMaxSequenceFrames)
                    tooManyFrames(location);
                files.push_back(entry.path().string());
            }
        }
        std::sort(files.begin(), files.end());
        return files;
    }
    const std::optional<SequencePattern> pattern = parsePattern(location);
    if (!pattern)
        throw Error(location + ": an image sequence is a directory or a pattern with one %d, %Nd or %0Nd (N <= " +
                    std::to_string(kMaxSequencePatternWidth) + ", e.g. frames/%04d.exr) and no other %");
    // Indices are consecutive from 0 or 1; the first missing one ends the sequence.
    const long long first = fs::exists(formatPattern(*pattern, 0), ec) ? 0 : 1;
    for (long long i = first;; ++i) {
        std::string name = formatPattern(*pattern, i);
        if (!fs::exists(name, ec))
            break;
        if (files.size() >= kMaxSequenceFrames)
            tooManyFrames(location);
        files.push_back(std::move(name));
    }
    return files;
}

} // namespace

bool isImageFile(const std::string& path)
{
    static const char* const kExtensions[] = {".exr", ".hdr", ".pic", ".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".ppm", ".pgm"};
    const std::string ext = lowerExtension(path);
    return std::any_of(std::begin(kExtensions), std::end(kExtensions), [&](const char* e) { return ext == e; });
}

Frame readImageFrame(const std::string& path)
{
    Frame frame;
    if (isHdrFile(path)) {
        LinearImage image = readLinearImage(path);
        frame.data = image.rgb;
        frame.format = PixelFormat::RgbFloat;
    } else {
        // The header's size is checked before decoding, as readLinearImage does.
        checkImageDimensions(readImageDimensions(readFileBytes(path, kMaxImageFileBytes, "image"), path), path);
        cv::Mat bgr;
        try {
            bgr = cv::imread(path, cv::IMREAD_COLOR);
        } catch (const cv::Exception& e) {
            throw Error(path + ": cannot decode the image (" + e.what() + ")");
        }
        if (bgr.empty())
            throw Error(path + ": cannot read the image (missing, unreadable or not an image)");
        cv::cvtColor(bgr, frame.data, cv::COLOR_BGR2RGB);
        frame.format = PixelFormat::Rgb8;
    }
    frame.width = frame.data.cols;
    frame.height = frame.data.rows;
    return frame;
}

// ---------------------------------------------------------------- video file

VideoFileSource::VideoFileSource(std::string path) : path_(std::move(path)), capture_(std::make_unique<cv::VideoCapture>())
{
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path_, ec))
        throw Error(path_ + ": no such video file");
    if (!capture_->open(path_, cv::CAP_ANY) || !capture_->isOpened())
        throw Error(path_ + ": cannot open the video (unknown container or codec for OpenCV's videoio)");
    fps_ = capture_->get(cv::CAP_PROP_FPS);
    width_ = static_cast<int>(capture_->get(cv::CAP_PROP_FRAME_WIDTH));
    height_ = static_cast<int>(capture_->get(cv::CAP_PROP_FRAME_HEIGHT));
}

VideoFileSource::~VideoFileSource() = default;

ReadStatus VideoFileSource::read(Frame& frame, int /*timeout_ms*/)
{
    if (!capture_->read(bgr_) || bgr_.empty())
        return ReadStatus::EndOfStream;
    if (bgr_.type() != CV_8UC3)
        throw Error(path_ + ": frame " + std::to_string(next_) + " is not 8-bit colour");
    cv::cvtColor(bgr_, frame.data, cv::COLOR_BGR2RGB);
    frame.format = PixelFormat::Rgb8;
    frame.width = frame.data.cols;
    frame.height = frame.data.rows;
    frame.sequence = next_;
    frame.timestamp_s = fps_ > 0.0 ? static_cast<double>(next_) / fps_ : capture_->get(cv::CAP_PROP_POS_MSEC) / 1000.0;
    ++next_;
    return ReadStatus::Ok;
}

std::string VideoFileSource::describe() const
{
    return path_ + " (video " + std::to_string(width_) + "x" + std::to_string(height_) + " at " +
           std::to_string(fps_) + " fps, " + capture_->getBackendName() + ")";
}

// ---------------------------------------------------------------- image sequence

ImageSequenceSource::ImageSequenceSource(std::string location, double rate_hz)
    : location_(std::move(location)), files_(listSequence(location_)), rate_hz_(rate_hz)
{
    if (!(rate_hz_ > 0.0))
        throw Error(location_ + ": the sequence rate must be positive");
    if (files_.empty())
        throw Error(location_ + ": no image files found for the sequence");
}

ReadStatus ImageSequenceSource::read(Frame& frame, int /*timeout_ms*/)
{
    if (next_ >= files_.size())
        return ReadStatus::EndOfStream;
    const std::string& file = files_[next_];
    frame = readImageFrame(file);
    if (next_ == 0) {
        width_ = frame.width;
        height_ = frame.height;
    } else if (frame.width != width_ || frame.height != height_) {
        throw Error(file + ": is " + std::to_string(frame.width) + "x" + std::to_string(frame.height) +
                    " but the sequence started at " + std::to_string(width_) + "x" + std::to_string(height_));
    }
    frame.sequence = static_cast<long long>(next_);
    frame.timestamp_s = static_cast<double>(next_) / rate_hz_;
    ++next_;
    return ReadStatus::Ok;
}

std::string ImageSequenceSource::describe() const
{
    return location_ + " (image sequence, " + std::to_string(files_.size()) + " frames at " + std::to_string(rate_hz_) + " Hz)";
}

// ---------------------------------------------------------------- still image

StillImageSource::StillImageSource(std::string path, double rate_hz, int repeat)
    : path_(std::move(path)), image_(readImageFrame(path_)), rate_hz_(rate_hz), repeat_(repeat)
{
    if (!(rate_hz_ > 0.0))
        throw Error(path_ + ": the still-image rate must be positive");
}

ReadStatus StillImageSource::read(Frame& frame, int /*timeout_ms*/)
{
    if (repeat_ >= 0 && next_ >= repeat_)
        return ReadStatus::EndOfStream;
    // Shares the pixels: consumers only read a frame.
    frame = image_;
    frame.sequence = next_;
    frame.timestamp_s = static_cast<double>(next_) / rate_hz_;
    ++next_;
    return ReadStatus::Ok;
}

std::string StillImageSource::describe() const
{
    return path_ + " (still image " + std::to_string(image_.width) + "x" + std::to_string(image_.height) + ", " +
           toString(image_.format) + ")";
}

} // namespace lumis
