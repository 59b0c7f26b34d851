// Fuzzes lumis::loadPanorama (which reads through readLinearImage): PNG, JPEG, Radiance HDR and
// OpenEXR, by the file's magic bytes, as a user's panorama path would be.
#include <lumis/core/image/image_io.hpp>
#include "fuzz_input.hpp"

namespace {

std::string_view extensionFor(const std::uint8_t* data, std::size_t size)
{
    using lumis::fuzz::startsWith;
    if (startsWith(data, size, "\x89PNG"))
        return ".png";
    if (startsWith(data, size, "\xFF\xD8"))
        return ".jpg";
    if (startsWith(data, size, "#?"))
        return ".hdr";
    if (startsWith(data, size, "\x76\x2F\x31\x01"))
        return ".exr";
    return ".png";
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    const lumis::fuzz::InputFile input(data, size, extensionFor(data, size));
    lumis::fuzz::expectOnlyLumisErrors([&] { lumis::loadPanorama(input.path()); });
    return 0;
}
