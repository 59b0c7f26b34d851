// Fuzzes lumis::loadGltf: binary .glb (by its "glTF" magic) or JSON .gltf. External buffer and
// image URIs resolve inside the private scratch folder.
#include "fuzz_input.hpp"
#include <lumis/scene/gltf/gltf_loader.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    const bool binary = lumis::fuzz::startsWith(data, size, "glTF");
    const lumis::fuzz::InputFile input(data, size, binary ? ".glb" : ".gltf");
    lumis::fuzz::expectOnlyLumisErrors([&] { lumis::loadGltf(input.path()); });
    return 0;
}
