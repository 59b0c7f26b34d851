// `lumis compare MESH --truth TRUTH`: how far a reconstructed mesh lies from the truth
// (docs/geometry.md): signed distances (RMSE, mean, median, stdev), Chamfer and Hausdorff.
#include "command.hpp"
#include "json_output.hpp"
#include "progress.hpp"

#include <lumis/core/geometry/mesh.hpp>
#include <lumis/core/geometry/mesh_compare.hpp>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

namespace lumis::cli {
namespace {

struct CompareArguments {
    std::string path, truth;
    int samples = static_cast<int>(MeshCompareOptions{}.samples);
    bool json = false;
};

int runCompare(const CompareArguments& a)
{
    const std::string& path = a.path;
    const std::string& truth = a.truth;
    MeshCompareOptions options;
    options.samples = static_cast<std::size_t>(a.samples);
    TerminalProgress progress("compare", !a.json);
    if (progress.enabled())
        options.progress = [&progress](double done) { progress.fraction(done, "distances"); };
    options.reconstruction_name = "the mesh '" + path + "'";
    options.truth_name = "the ground truth '" + truth + "'";
    const MeshComparison c = compareMeshes(readMesh(path), readMesh(truth), options);
    progress.done();
    const DistanceStats& s = c.signed_to_truth;
    if (a.json) {
        std::cout << dumpFiniteJson({{"mesh", path}, {"truth", truth}, {"samples", s.count},
                                     {"signed_distance", {{"rmse", s.rmse}, {"mean", s.mean}, {"median", s.median}, {"stdev", s.stdev},
                                                          {"max_abs", s.max_abs}}},
                                     {"chamfer", c.chamfer}, {"hausdorff", c.hausdorff}},
                                    2, "lumis compare --json")
                  << '\n';
        return 0;
    }
    std::printf("%s against %s (%lld samples)\n  signed distance: RMSE %.4g, mean %.4g, median %.4g, stdev %.4g, max |d| %.4g\n"
                "  Chamfer %.4g, Hausdorff %.4g\n",
                path.c_str(), truth.c_str(), s.count, s.rmse, s.mean, s.median, s.stdev, s.max_abs, c.chamfer, c.hausdorff);
    return 0;
}

} // namespace

RunCommand declareCompare(CommandOptions& o)
{
    auto a = std::make_shared<CompareArguments>();
    o.positional("MESH", a->path, "the reconstructed mesh (.ply, .obj)");
    o.text("--truth", a->truth, "TRUTH", "the ground-truth mesh (.ply, .obj)", Given::Required);
    o.value("--samples", "N", "points sampled on each mesh (default 100000; 0 = the vertices)",
            readWhole(a->samples, 0, 1000000000, "needs a count (0 = the vertices)"));
    o.flag("--json", a->json, "print JSON instead of a summary");
    return [a] { return runCompare(*a); };
}

} // namespace lumis::cli
