#pragma once
// The pixel size an image file declares, read from its header before anything is decoded, so a
// tiny file that declares a huge image is refused instead of costing gigabytes (docs/reliability.md).
// OpenCV 4.6 has no public header-only API, so the formats lumis reads are parsed here:
// PNG (IHDR), JPEG (SOFn), Radiance HDR (resolution line), OpenEXR (dataWindow), TIFF (first
// IFD), BMP and the Netpbm family (PBM/PGM/PPM/PFM/PAM). Other formats are refused.
#include <cstdint>
#include <string>
#include <string_view>

namespace lumis {

// Largest image lumis decodes: 64 Mpx (2^26). An 11K 360° camera (10560×5280 = 55.8 Mpx) fits;
// one float RGB copy of it is 768 MiB, and the loader holds at most the decoded file and one
// float copy at a time.
inline constexpr std::uint64_t kMaxImagePixels = std::uint64_t{1} << 26;

// Largest image file lumis reads into memory: 1 GiB, an uncompressed float RGBA EXR of
// kMaxImagePixels.
inline constexpr std::uintmax_t kMaxImageFileBytes = std::uintmax_t{1} << 30;

struct ImageDimensions {
    std::uint64_t width = 0;
    std::uint64_t height = 0;
    const char* format = ""; // "PNG", "JPEG", ...
};

// The size declared by the header of the encoded image `bytes`. Throws lumis::Error naming
// `path` when the format is not one of the above or the header is truncated or malformed.
ImageDimensions readImageDimensions(std::string_view bytes, const std::string& path);

// Throws lumis::Error naming `path` when `d` is empty or over kMaxImagePixels.
void checkImageDimensions(const ImageDimensions& d, const std::string& path);

} // namespace lumis
