#include <lumis/core/capture/frame_source.hpp>


namespace lumis {

const char* toString(PixelFormat format)
{
    switch (format) {
    case PixelFormat::Rgb8: return "RGB8";
    case PixelFormat::RgbFloat: return "RGB float";
    case PixelFormat::Yuyv: return "YUYV";
    case PixelFormat::Mjpeg: return "MJPEG";
    }
    return "?";
}

const char* toString(ReadStatus status)
{
    switch (status) {
    case ReadStatus::Ok: return "ok";
    case ReadStatus::EndOfStream: return "end of stream";
    case ReadStatus::Timeout: return "timeout";
    case ReadStatus::Reconnecting: return "reconnecting";
    }
    return "?";
}

} // namespace lumis
