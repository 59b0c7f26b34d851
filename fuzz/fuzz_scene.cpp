// Fuzzes lumis::loadArScene. The scratch folder holds links to a real frame, panorama, model
// and material folder, so inputs that name them (see corpus/scene) get past the file checks.
#include "fuzz_input.hpp"
#include <lumis/scene/ar/ar_scene.hpp>

extern "C" int LLVMFuzzerInitialize(int*, char***)
{
    lumis::fuzz::linkIntoScratch("frame.png", LUMIS_DATA_DIR "/ar/ar_room_warm_lamp_ar_mask.png");
    lumis::fuzz::linkIntoScratch("panorama.exr", LUMIS_DATA_DIR "/ar/ar_room_warm_lamp_pano.exr");
    lumis::fuzz::linkIntoScratch("model.glb", LUMIS_DATA_DIR "/models/torus.glb");
    lumis::fuzz::linkIntoScratch("materials", LUMIS_SOURCE_DIR "/materials");
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    const lumis::fuzz::InputFile input(data, size, ".json");
    lumis::fuzz::expectOnlyLumisErrors([&] { lumis::loadArScene(input.path(), LUMIS_SOURCE_DIR "/materials"); });
    return 0;
}
