// Fuzzes lumis::readPointCloud: PLY (by its "ply" magic; ASCII and binary) or XYZ text.
#include <lumis/core/geometry/point_cloud.hpp>
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    const bool ply = lumis::fuzz::startsWith(data, size, "ply");
    const lumis::fuzz::InputFile input(data, size, ply ? ".ply" : ".xyz");
    lumis::PointCloudReport report;
    lumis::fuzz::expectOnlyLumisErrors([&] { lumis::readPointCloud(input.path(), &report); });
    return 0;
}
