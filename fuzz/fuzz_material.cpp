// Fuzzes lumis::loadMaterialDefinition. The scratch folder links the SDK's shaders/, so the
// shipped definitions (corpus/material) find the shader files they name.
#include "fuzz_input.hpp"
#include <lumis/scene/materials/material_definition.hpp>

extern "C" int LLVMFuzzerInitialize(int*, char***)
{
    lumis::fuzz::linkIntoScratch("shaders", LUMIS_SOURCE_DIR "/materials/shaders");
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    const lumis::fuzz::InputFile input(data, size, ".json");
    lumis::fuzz::expectOnlyLumisErrors([&] { lumis::loadMaterialDefinition(input.path()); });
    return 0;
}
