#include <lumis/core/capture/frame_source.hpp>

#include <lumis/core/capture/file_sources.hpp>
#include <lumis/core/capture/v4l2_source.hpp>
#include <lumis/core/error.hpp>

#include <filesystem>

namespace lumis {

std::unique_ptr<FrameSource> openFrameSource(const std::string& location, const SourceOptions& options)
{
    if (location.empty())
        throw Error("no frame source given (a /dev/videoN device, a video, an image sequence or an image)");
    if (location.rfind("/dev/", 0) == 0)
        return std::make_unique<V4l2Source>(location, options);
    std::error_code ec;
    if (std::filesystem::is_directory(location, ec) || location.find('%') != std::string::npos)
        return std::make_unique<ImageSequenceSource>(location, options.still_rate_hz);
    if (isImageFile(location))
        return std::make_unique<StillImageSource>(location, options.still_rate_hz, options.still_repeat);
    return std::make_unique<VideoFileSource>(location);
}

} // namespace lumis
