// Fuzzes lumis::readMesh: PLY (by its "ply" magic), OFF (by "OFF", "COFF", "NOFF"…) or OBJ.
#include <lumis/core/geometry/mesh.hpp>
#include "fuzz_input.hpp"

#include <cstring>

namespace {

std::string_view extensionFor(const std::uint8_t* data, std::size_t size)
{
    if (lumis::fuzz::startsWith(data, size, "ply"))
        return ".ply";
    const std::size_t head = size < 8 ? size : 8;
    for (std::size_t i = 0; i + 3 <= head; ++i)
        if (std::memcmp(data + i, "OFF", 3) == 0)
            return ".off";
    return ".obj";
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    const lumis::fuzz::InputFile input(data, size, extensionFor(data, size));
    lumis::fuzz::expectOnlyLumisErrors([&] { lumis::readMesh(input.path()); });
    return 0;
}
