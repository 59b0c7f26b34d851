// `lumis sh PANO [--json] [--max-res W]`: the order-2 spherical-harmonic radiance coefficients of
// the whole map (docs/conventions.md gives the basis and order).
#include "cli_args.hpp"
#include "command.hpp"
#include "json_output.hpp"
#include "sh_json.hpp"

#include <lumis/core/environment/spherical_harmonics.hpp>
#include <lumis/core/image/image_io.hpp>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <string>

namespace lumis::cli {
namespace {

constexpr const char* kShUsage =
    "usage: lumis sh PANO [--json] [--max-res W]\n"
    "  --json        print {\"sh\": [[r,g,b] x 9]} (order L00, L1-1, L10, L11, L2-2, L2-1, L20, L21, L22)\n"
    "  --max-res W   project a block-averaged copy at most W wide (default 0 = every pixel)\n";

constexpr const char* kNames[9] = {"L00", "L1-1", "L10", "L11", "L2-2", "L2-1", "L20", "L21", "L22"};

} // namespace

int shCommand(std::span<char* const> args)
{
    std::string path;
    bool json = false;
    ShProjectionOptions options;
    options.max_width = 0;
    for (std::size_t k = 0; k < args.size(); ++k) {
        const std::string a = args[k];
        if (a == "--help" || a == "-h") {
            std::fputs(kShUsage, stdout);
            return 0;
        } else if (a == "--json") {
            json = true;
        } else if (a == "--max-res") {
            if (k + 1 >= args.size() || !parseWholeNumber(args[++k], options.max_width))
                return usageError("sh", "--max-res needs a whole number of pixels (0 = full resolution)", kShUsage);
        } else if (!a.empty() && a[0] == '-') {
            return usageError("sh", "unknown option '" + a + "'", kShUsage);
        } else if (path.empty()) {
            path = a;
        } else {
            return usageError("sh", "only one panorama, got '" + path + "' and '" + a + "'", kShUsage);
        }
    }
    if (path.empty())
        return usageError("sh", "missing the panorama file", kShUsage);

    const Panorama pano = loadPanorama(path);
    long long nonfinite = 0;
    const SphericalHarmonics sh = projectToSh(pano.rgb, options, &nonfinite);
    if (json) {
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

} // namespace lumis::cli
