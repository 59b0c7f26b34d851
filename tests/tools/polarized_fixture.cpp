// Files for the `lumis lights` polarization test (tests/cli/check_polarization_cli.cmake): the
// two-lamp polarized room of the false-light tests as four EXR captures (DIR/pol_A.exr), as one
// polarization-mosaic image (DIR/mosaic.exr, 2× the size), and as an 8-bit panorama shot
// through 0°, 45°, 90° films with its white wall clipping without them (DIR/chain.png,
// DIR/bare.png). Usage: polarized_fixture DIR
#include <lumis/core/image/image_io.hpp>
#include <lumis/core/polarization/mosaic.hpp>
#include "support/polarized_scene.hpp"

#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <string>

int main(int argc, char** argv)
{
    if (argc != 2) {
        std::fprintf(stderr, "usage: polarized_fixture DIR\n");
        return 2;
    }
    const std::string dir = argv[1];
    using namespace lumis::test;
    PolarizedRoom room;
    room.width = 1024;
    room.lamps = {{directionFromDegrees(-40.0, 50.0), 2.0, {300.0, 280.0, 250.0}},
                  {directionFromDegrees(120.0, 30.0), 2.5, {200.0, 200.0, 230.0}}};
    room.read_sigma = 0.01;
    for (const lumis::PolarizedCapture& c : renderPolarizedRoom(room, {0.0, 45.0, 90.0, 135.0}))
        lumis::writeLinearImage(dir + "/pol_" + std::to_string(static_cast<int>(c.analyser_deg)) + ".exr", c.image.rgb);

    // The mosaic sensor sees the room at twice the resolution, one analyser angle per pixel.
    room.width = 2048;
    const auto fine = renderPolarizedRoom(room, {0.0, 45.0, 90.0, 135.0});
    lumis::MosaicImages images;
    for (std::size_t k = 0; k < 4; ++k)
        images[k] = fine[k].image.rgb;
    lumis::writeLinearImage(dir + "/mosaic.exr", lumis::makeMosaic(images));

    room.width = 1024;
    room.mirror_lamps = false;
    room.read_sigma = 0.0;
    lumis::writeLinearImage(dir + "/bare.png", renderThroughFilterChain(room, lumis::FilterChain{}, 0.6).rgb);
    lumis::writeLinearImage(dir + "/chain.png", renderThroughFilterChain(room, lumis::parseFilterChain("0,45,90"), 0.6).rgb);
    return 0;
}
