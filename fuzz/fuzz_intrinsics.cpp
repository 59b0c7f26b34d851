// Fuzzes lumis::readCameraIntrinsics (OpenCV calibration YAML/JSON/XML, ROS camera_info, through lumis' own parsers).
#include <lumis/core/tracking/camera_intrinsics.hpp>
#include "opencv_storage_extension.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    const lumis::fuzz::InputFile input(data, size, lumis::fuzz::fileStorageExtension(data, size));
    lumis::fuzz::expectOnlyLumisErrors([&] { lumis::readCameraIntrinsics(input.path()); });
    return 0;
}
