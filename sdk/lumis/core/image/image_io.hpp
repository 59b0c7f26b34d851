#pragma once
// Reading and writing images as linear float RGB.
//   HDR (.exr, .hdr/.pic): read as stored, linear float.
//   8/16-bit (.png, .jpg, ...): decoded from sRGB to linear; the result clips at 1.0.
// Every failure throws lumis::Error with the file name and the reason.
#include <lumis/core/image/panorama.hpp>

#include <string>

namespace lumis {

struct LinearImage {
    cv::Mat rgb;             // CV_32FC3, R, G, B order, linear
    bool high_dynamic_range; // true for float sources (EXR, Radiance HDR)
};

LinearImage readLinearImage(const std::string& path);

// Reads a panorama and checks it (2:1, not empty). LDR input gets clip_level = 1.
Panorama loadPanorama(const std::string& path);

// Writes linear float RGB: EXR/HDR keep floats; PNG/JPEG are sRGB-encoded, clipped, 8-bit
// (PNG 16-bit when `png16` is set).
// The file is replaced atomically (lumis/core/io/file_io.hpp): a failure leaves the old one.
void writeLinearImage(const std::string& path, const cv::Mat& rgb, bool png16 = false);
// The bytes writeLinearImage would write, format chosen by `path`'s extension (.png, .jpg, .exr,
// .hdr); for writing several images as one set (AtomicFileSet).
std::string encodeLinearImage(const std::string& path, const cv::Mat& rgb, bool png16 = false);

} // namespace lumis
