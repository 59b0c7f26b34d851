// `lumis COMMAND ...`: the command-line front end of the SDK.
#include "command.hpp"
#include "outputs.hpp"

#include <lumis/core/error.hpp>

#include <cerrno>
#include <csignal>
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
    "  mesh CLOUD --voxel 0.04 --out MESH.ply   a surface from a point cloud (SDF + marching tetrahedra)\n"
    "  compare MESH --truth TRUTH     signed-distance statistics, Chamfer and Hausdorff against a truth mesh\n"
    "  render SCENE.json --out FRAME.png [--size WxH]\n"
    "         render an AR scene offscreen and write the composite (with the scene layer)\n"
    "run 'lumis COMMAND --help' for a command's options\n";

// Runs one subcommand; every error becomes a message on stderr and an exit code.
int runCommand(const char* command, std::span<char* const> rest)
{
    try {
        if (std::strcmp(command, "lights") == 0)
            return lumis::cli::lightsCommand(rest);
        if (std::strcmp(command, "cubemap") == 0)
            return lumis::cli::cubemapCommand(rest);
        if (std::strcmp(command, "sh") == 0)
            return lumis::cli::shCommand(rest);
        if (std::strcmp(command, "live") == 0)
            return lumis::cli::liveCommand(rest);
        if (std::strcmp(command, "planes") == 0)
            return lumis::cli::planesCommand(rest);
        if (std::strcmp(command, "mesh") == 0)
            return lumis::cli::meshCommand(rest);
        if (std::strcmp(command, "compare") == 0)
            return lumis::cli::compareCommand(rest);
#ifdef LUMIS_HAVE_SCENE
        if (std::strcmp(command, "render") == 0)
            return lumis::cli::renderCommand(rest);
#endif
        std::fprintf(stderr, "lumis: unknown command '%s'\n%s", command, kUsage);
        return 2;
    } catch (const lumis::cli::UsageError& e) {
        std::fprintf(stderr, "lumis %s: %s\nrun 'lumis %s --help' for its options\n", command, e.what(), command);
        return 2;
    } catch (const lumis::Error& e) {
        std::fprintf(stderr, "lumis %s: %s\n", command, e.what());
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "lumis %s: unexpected error: %s\n", command, e.what());
        return 1;
    }
}

} // namespace

// Exit codes: 0 done, 1 bad input or a file that cannot be read or written, 2 usage (bad options,
// or an output that would replace an input or another output).
int main(int argc, char** argv)
{
    // Past a file-size limit (ulimit -f) the kernel would kill the process mid-write; ignored,
    // the write fails with EFBIG and the command reports the file and exits 1, the old file kept.
    std::signal(SIGXFSZ, SIG_IGN);
    if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0) {
        std::fputs(kUsage, argc < 2 ? stderr : stdout);
        return argc < 2 ? 2 : 0;
    }
    const std::span<char* const> rest(argv + 2, static_cast<std::size_t>(argc - 2));
    const int code = runCommand(argv[1], rest);
    // Results on stdout are output too: a full disk or a closed pipe is an error, not success.
    if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
        std::fprintf(stderr, "lumis %s: cannot write the results to standard output: %s\n", argv[1], std::strerror(errno));
        return code == 0 ? 1 : code;
    }
    return code;
}
