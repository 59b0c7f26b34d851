#pragma once
// Where frames come from: a V4L2 camera, a video file, an image sequence or a still image, all
// behind one interface. A source hands out frames as they arrive (possibly still compressed);
// decodeFrame (frame_decode.hpp) turns them into pixels, so a frame nobody needs is never decoded.
#include <opencv2/core/mat.hpp>
#include <memory>
#include <string>

namespace lumis {

enum class PixelFormat {
    Rgb8,     // CV_8UC3, R, G, B order, sRGB-encoded
    RgbFloat, // CV_32FC3, R, G, B order, linear (HDR image sequences)
    Yuyv,     // CV_8UC2, width × height, Y0 U Y1 V (YUV 4:2:2, BT.601 limited range)
    Mjpeg,    // CV_8UC1, 1 × N bytes of one JPEG image (Huffman tables may be missing)
};

const char* toString(PixelFormat format);

struct Frame {
    cv::Mat data;                 // the payload, laid out as `format` says
    PixelFormat format = PixelFormat::Rgb8;
    int width = 0, height = 0;    // of the picture (for MJPEG: as negotiated with the device)
    double timestamp_s = 0.0;     // capture time: device clock, media position, or index / rate
    long long sequence = 0;       // the source's frame number; a gap means frames were dropped
};

enum class ReadStatus {
    Ok,           // `frame` holds a new frame
    EndOfStream,  // a file or sequence has no more frames (a still image never ends)
    Timeout,      // a live device delivered nothing within the timeout; try again
    Reconnecting, // a live device disappeared; the source is reopening it with backoff
};

const char* toString(ReadStatus status);

class FrameSource {
public:
    virtual ~FrameSource() = default;
    // Waits at most `timeout_ms` for the next frame. Throws lumis::Error only for failures a
    // retry cannot fix (a file that cannot be decoded, a device that is not a camera).
    virtual ReadStatus read(Frame& frame, int timeout_ms = 1000) = 0;
    // A line for logs and error messages: the device or file and its negotiated format.
    virtual std::string describe() const = 0;
    // True for cameras (frames arrive in real time), false for files.
    virtual bool isLive() const = 0;
};

// Opens what `location` names: "/dev/videoN" (V4L2), a directory or a printf pattern such as
// "frames/%04d.exr" (image sequence), a still image (.exr .hdr .png .jpg …, repeated at
// `still_rate_hz`), or anything else as a video file. Throws lumis::Error naming `location`.
struct SourceOptions {
    int width = 0, height = 0;    // requested size for devices (0 = the device's default)
    double rate_hz = 0.0;         // requested rate for devices (0 = default)
    bool prefer_mjpeg = true;     // devices offering both: MJPEG (less USB bandwidth) or YUYV
    double still_rate_hz = 30.0;  // timestamps of a repeated still image / image sequence
    int still_repeat = -1;        // frames a still image yields (-1 = forever)
};
std::unique_ptr<FrameSource> openFrameSource(const std::string& location, const SourceOptions& options = {});

} // namespace lumis
