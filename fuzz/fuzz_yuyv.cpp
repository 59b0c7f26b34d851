// Fuzzes the YUYV decoder (lumis::decodeToRgb8 / decodeToLinear on a PixelFormat::Yuyv frame).
// Input: the frame's stated width and height (1 byte each), the payload's own width and height
// (1 byte each; a mismatch must be refused), then the pixel bytes (zero-padded).
#include <lumis/core/capture/detail/frame_decode.hpp>
#include "fuzz_input.hpp"

#include <algorithm>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    if (size < 4)
        return 0;
    lumis::Frame frame;
    frame.format = lumis::PixelFormat::Yuyv;
    frame.width = data[0];
    frame.height = data[1];
    const int payload_width = data[2], payload_height = data[3];
    frame.data = cv::Mat::zeros(payload_height, payload_width, CV_8UC2);
    const std::size_t pixel_bytes = std::min(size - 4, frame.data.total() * frame.data.elemSize());
    std::copy(data + 4, data + 4 + pixel_bytes, frame.data.data);
    cv::Mat rgb, linear;
    lumis::fuzz::expectOnlyLumisErrors([&] { lumis::decodeToRgb8(frame, rgb); });
    lumis::fuzz::expectOnlyLumisErrors([&] { lumis::decodeToLinear(frame, linear); });
    return 0;
}
