#pragma once
// Turns a captured frame into pixels: YUYV (BT.601, limited range) and MJPEG (JPEG, with the
// standard Huffman tables when the camera leaves them out) into 8-bit sRGB, and any frame into
// the linear float RGB the estimators work on.
#include <lumis/core/capture/frame_source.hpp>

namespace lumis {

// Decodes to CV_8UC3 R, G, B (sRGB). `rgb` is reused when it already has the right size.
// A RgbFloat frame is encoded to sRGB and clipped. Throws lumis::Error for a corrupt MJPEG
// buffer or a payload whose size does not match `width` × `height`.
void decodeToRgb8(const Frame& frame, cv::Mat& rgb);

// Decodes to CV_32FC3 linear R, G, B (8-bit input through the sRGB transfer function; float
// input copied). `linear` is reused when it already has the right size.
void decodeToLinear(const Frame& frame, cv::Mat& linear);

} // namespace lumis
