// `lumis COMMAND ...`: the command-line front end of the SDK.
#include "command.hpp"

#include "core/error.hpp"

#include <cstdio>
#include <cstring>
#include <exception>
#include <span>

namespace {

constexpr const char* kUsage =
    "usage: lumis COMMAND [ARGS]\n"
    "commands:\n"
    "  lights PANO [--mode thesis|sphere] [--max-res W] [--json]\n"
    "         detect the light sources in an equirectangular panorama (EXR, HDR, PNG, JPEG)\n"
    "  cubemap PANO --size N --out DIR [--cross]\n"
    "         write the panorama as six cube-map faces\n"
    "  sh PANO [--json]\n"
    "         print the order-2 spherical-harmonic coefficients of the panorama\n"
    "  live (--pano-device DEV | --pano-video FILE) [--ar-device DEV | --ar-video FILE] [--scene SCENE.json] [--stats]\n"
    "         run the live pipeline: one JSON line per frame, computing only what the scene uses\n"
    "  planes CLOUD [--json]          planes in a point cloud (floors, walls, tables)\n"
    "  mesh CLOUD --voxel 0.04 --out MESH.ply   a surface from a point cloud (SDF + marching cubes)\n"
    "  compare MESH --truth TRUTH     signed-distance statistics, Chamfer and Hausdorff against a truth mesh\n"
    "  render SCENE.json --out FRAME.png [--size WxH]\n"
    "         render an AR scene offscreen and write the composite (with the scene layer)\n"
    "run 'lumis COMMAND --help' for a command's options\n";

} // namespace

int main(int argc, char** argv)
{
    if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0) {
        std::fputs(kUsage, argc < 2 ? stderr : stdout);
        return argc < 2 ? 2 : 0;
    }
    const std::span<char* const> rest(argv + 2, static_cast<std::size_t>(argc - 2));
    try {
        if (std::strcmp(argv[1], "lights") == 0)
            return lumis::cli::lightsCommand(rest);
        if (std::strcmp(argv[1], "cubemap") == 0)
            return lumis::cli::cubemapCommand(rest);
        if (std::strcmp(argv[1], "sh") == 0)
            return lumis::cli::shCommand(rest);
        if (std::strcmp(argv[1], "live") == 0)
            return lumis::cli::liveCommand(rest);
        if (std::strcmp(argv[1], "planes") == 0)
            return lumis::cli::planesCommand(rest);
        if (std::strcmp(argv[1], "mesh") == 0)
            return lumis::cli::meshCommand(rest);
        if (std::strcmp(argv[1], "compare") == 0)
            return lumis::cli::compareCommand(rest);
#ifdef LUMIS_HAVE_SCENE
        if (std::strcmp(argv[1], "render") == 0)
            return lumis::cli::renderCommand(rest);
#endif
        std::fprintf(stderr, "lumis: unknown command '%s'\n%s", argv[1], kUsage);
        return 2;
    } catch (const lumis::Error& e) {
        std::fprintf(stderr, "lumis %s: %s\n", argv[1], e.what());
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "lumis %s: unexpected error: %s\n", argv[1], e.what());
        return 1;
    }
}
