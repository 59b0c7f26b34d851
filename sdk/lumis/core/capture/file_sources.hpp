#pragma once
// Frame sources that read recordings instead of cameras: a video file (through OpenCV's
// videoio), an image sequence (HDR frames stay HDR) and a still image repeated as a stream.
#include <lumis/core/capture/frame_source.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace cv {
class VideoCapture;
}

namespace lumis {

// Any container/codec OpenCV's videoio reads (MJPEG AVI always; more with its FFmpeg backend).
// Frames are Rgb8; timestamps are the media position.
class VideoFileSource : public FrameSource {
public:
    explicit VideoFileSource(std::string path);
    ~VideoFileSource() override;
    ReadStatus read(Frame& frame, int timeout_ms = 1000) override;
    std::string describe() const override;
    bool isLive() const override { return false; }
    double frameRate() const { return fps_; }

private:
    std::string path_;
    std::unique_ptr<cv::VideoCapture> capture_;
    cv::Mat bgr_;
    double fps_ = 0.0;
    int width_ = 0, height_ = 0;
    long long next_ = 0;
};

// Most images an ImageSequenceSource lists (a directory or a pattern): 10^6, nine hours at 30 Hz.
inline constexpr std::size_t kMaxSequenceFrames = 1000000;
// Widest number a sequence pattern may ask for ("%09d"): wider only pads, and 10^9 frames is
// already past kMaxSequenceFrames.
inline constexpr int kMaxSequencePatternWidth = 9;

// Numbered images: a pattern with one %d, %Nd or %0Nd (N <= kMaxSequencePatternWidth, e.g.
// "frames/%04d.exr"), indices consecutive from 0 or 1 up to the first missing one, or a directory
// (its image files in name order); at most kMaxSequenceFrames either way. EXR/HDR frames come as RgbFloat, others as Rgb8; every
// frame must have the size of the first. Timestamps are index / rate_hz.
class ImageSequenceSource : public FrameSource {
public:
    ImageSequenceSource(std::string location, double rate_hz);
    ReadStatus read(Frame& frame, int timeout_ms = 1000) override;
    std::string describe() const override;
    bool isLive() const override { return false; }
    std::size_t size() const { return files_.size(); }

private:
    std::string location_;
    std::vector<std::string> files_;
    double rate_hz_;
    std::size_t next_ = 0;
    int width_ = 0, height_ = 0;
};

// One image, decoded once, handed out `repeat` times (−1 = forever) at `rate_hz`.
class StillImageSource : public FrameSource {
public:
    StillImageSource(std::string path, double rate_hz, int repeat = -1);
    ReadStatus read(Frame& frame, int timeout_ms = 1000) override;
    std::string describe() const override;
    bool isLive() const override { return false; }

private:
    std::string path_;
    Frame image_;
    double rate_hz_;
    int repeat_;
    long long next_ = 0;
};

// Reads one image file as a frame: EXR/HDR as RgbFloat (linear), others as Rgb8 (sRGB).
// Throws lumis::Error naming the file.
Frame readImageFrame(const std::string& path);

// True for the extensions readImageFrame handles.
bool isImageFile(const std::string& path);

} // namespace lumis
