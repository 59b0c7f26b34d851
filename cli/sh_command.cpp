// `lumis sh PANO [--json] [--max-res W]`: the order-2 spherical-harmonic radiance coefficients of
// the whole map (docs/conventions.md gives the basis and order).
#include "command.hpp"
#include "json_output.hpp"
#include "sh_json.hpp"

#include <lumis/core/environment/spherical_harmonics.hpp>
#include <lumis/core/image/image_io.hpp>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <limits>
#include <memory>
#include <string>

namespace lumis::cli {
namespace {

constexpr const char* kNames[9] = {"L00", "L1-1", "L10", "L11", "L2-2", "L2-1", "L20", "L21", "L22"};

struct ShArguments {
    std::string path;
    bool json = false;
    ShProjectionOptions options;
};

int runSh(const ShArguments& a)
{
    const Panorama pano = loadPanorama(a.path);
    long long nonfinite = 0;
    const SphericalHarmonics sh = projectToSh(pano.rgb, a.options, &nonfinite);
    if (a.json) {
        std::cout << dumpFiniteJson({{"sh", shToJson(sh)}, {"nonfinite_pixels", nonfinite}}, 2, "lumis sh --json") << '\n';
        return 0;
    }
    std::printf("%s: %dx%d, radiance SH coefficients (linear RGB)\n", pano.source.c_str(), pano.width(), pano.height());
    for (int k = 0; k < 9; ++k)
        std::printf("  %-5s %12.6g %12.6g %12.6g\n", kNames[k], sh.coefficients[static_cast<std::size_t>(k)].r,
                    sh.coefficients[static_cast<std::size_t>(k)].g, sh.coefficients[static_cast<std::size_t>(k)].b);
    if (nonfinite > 0)
        std::printf("  %lld NaN/Inf pixels ignored\n", nonfinite);
    return 0;
}

} // namespace

RunCommand declareSh(CommandOptions& o)
{
    auto a = std::make_shared<ShArguments>();
    a->options.max_width = 0;
    o.positional("PANO", a->path, "the equirectangular panorama (EXR, HDR, PNG, JPEG)");
    o.flag("--json", a->json, "print {\"sh\": [[r,g,b] x 9]} (order L00, L1-1, L10, L11, L2-2, L2-1, L20, L21, L22)");
    o.value("--max-res", "W", "project a block-averaged copy at most W wide (default 0 = every pixel)",
            readWhole(a->options.max_width, 0, std::numeric_limits<int>::max(), "needs a whole number of pixels (0 = full resolution)"));
    return [a] { return runSh(*a); };
}

} // namespace lumis::cli
