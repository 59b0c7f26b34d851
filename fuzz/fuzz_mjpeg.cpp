// Fuzzes the MJPEG decoder (lumis::decodeToRgb8 / decodeToLinear on a PixelFormat::Mjpeg frame).
// Input: the negotiated width and height (2 bytes each, little endian), then the JPEG bytes as a
// camera delivers them (the Huffman tables may be missing).
#include <lumis/core/capture/detail/frame_decode.hpp>
#include "fuzz_input.hpp"

#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    if (size < 5)
        return 0;
    lumis::Frame frame;
    frame.format = lumis::PixelFormat::Mjpeg;
    frame.width = data[0] | (data[1] << 8);
    frame.height = data[2] | (data[3] << 8);
    // The decoder only reads the bytes; the copy keeps libFuzzer's buffer const.
    cv::Mat(1, static_cast<int>(size - 4), CV_8UC1, const_cast<std::uint8_t*>(data + 4)).copyTo(frame.data);
    cv::Mat rgb, linear;
    lumis::fuzz::expectOnlyLumisErrors([&] { lumis::decodeToRgb8(frame, rgb); });
    lumis::fuzz::expectOnlyLumisErrors([&] { lumis::decodeToLinear(frame, linear); });
    return 0;
}
