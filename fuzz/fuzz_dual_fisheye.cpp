// Fuzzes lumis::readDualFisheyeCalibration (YAML/JSON/XML through lumis' own calibration parsers).
#include <lumis/core/capture/dual_fisheye.hpp>
#include "opencv_storage_extension.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    const lumis::fuzz::InputFile input(data, size, lumis::fuzz::fileStorageExtension(data, size));
    lumis::fuzz::expectOnlyLumisErrors([&] { lumis::readDualFisheyeCalibration(input.path()); });
    return 0;
}
