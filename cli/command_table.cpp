// The commands `lumis --help` lists and `lumis COMMAND` runs (command.hpp).
#include "command.hpp"

namespace lumis::cli {

namespace {
constexpr Command kCommands[] = {
    {"lights", "detect the light sources in an equirectangular panorama (EXR, HDR, PNG, JPEG)", declareLights},
    {"cubemap", "write the panorama as six cube-map faces", declareCubemap},
    {"sh", "print the order-2 spherical-harmonic coefficients of the panorama", declareSh},
    {"live", "run the live pipeline on cameras or recordings: one JSON line per frame", declareLive},
    {"planes", "find the planes in a point cloud (floors, walls, tables)", declarePlanes},
    {"mesh", "a surface from a point cloud (signed distance field + marching tetrahedra)", declareMesh},
    {"compare", "signed distances, Chamfer and Hausdorff of a mesh against a truth mesh", declareCompare},
#ifdef LUMIS_HAVE_SCENE
    {"render", "render an AR scene offscreen and write the composite and its light estimate", declareRender},
#endif
#ifdef LUMIS_HAVE_LUA
    {"run", "run a scene's Lua behaviours headless, frame by frame: the script log and, optionally, the frames", declareRun},
#endif
};
} // namespace

std::span<const Command> commands() { return kCommands; }

} // namespace lumis::cli
