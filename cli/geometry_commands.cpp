// `lumis planes CLOUD`, `lumis mesh CLOUD --out MESH`, `lumis compare MESH --truth TRUTH`: the
// real-scene geometry of docs/geometry.md from the command line.
#include "cli_args.hpp"
#include "command.hpp"
#include "json_output.hpp"
#include "outputs.hpp"
#include "progress.hpp"

#include <lumis/core/error.hpp>
#include <lumis/core/geometry/marching_cubes.hpp>
#include <lumis/core/geometry/mesh.hpp>
#include <lumis/core/geometry/mesh_compare.hpp>
#include <lumis/core/geometry/normals.hpp>
#include <lumis/core/geometry/plane_detection.hpp>
#include <lumis/core/geometry/point_cloud.hpp>
#include <lumis/core/geometry/signed_distance.hpp>
#include <lumis/core/io/file_io.hpp>
#ifdef LUMIS_HAVE_SCENE
#include <lumis/scene/gltf/gltf_mesh_writer.hpp>
#endif

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <chrono>
#include <filesystem>
#include <string_view>
#include <cstdio>
#include <iostream>
#include <string>

namespace lumis::cli {
namespace {

constexpr const char* kPlanesUsage =
    "usage: lumis planes CLOUD [--threshold M] [--max-planes N] [--json]\n"
    "  CLOUD           a point cloud (.ply or .xyz, metres, Z up)\n"
    "  --threshold M   inlier distance, metres (default 0.02)\n"
    "  --max-planes N  at most N planes (default 8)\n"
    "  --json          print JSON instead of a table\n";
constexpr const char* kMeshUsage =
    "usage: lumis mesh CLOUD --out MESH [--voxel M]\n"
    "  a surface from a point cloud: a sparse signed distance field, then marching tetrahedra\n"
    "  --out MESH   the reconstructed surface (.ply, .obj, or .glb with the scene layer); replaced atomically\n"
    "  --voxel M    grid spacing of the signed distance field, metres (default 0.04)\n";
constexpr const char* kCompareUsage =
    "usage: lumis compare MESH --truth TRUTH [--samples N] [--json]\n"
    "  signed distances from MESH to TRUTH (RMSE, mean, median, stdev), Chamfer and Hausdorff\n";

double msSince(std::chrono::steady_clock::time_point t)
{
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

const char* typeName(PlaneType t)
{
    switch (t) {
    case PlaneType::HorizontalUp: return "horizontal_up";
    case PlaneType::HorizontalDown: return "horizontal_down";
    case PlaneType::Vertical: return "vertical";
    case PlaneType::Other: return "other";
    }
    return "?";
}

const char* roleName(PlaneRole r)
{
    switch (r) {
    case PlaneRole::Floor: return "floor";
    case PlaneRole::Ceiling: return "ceiling";
    case PlaneRole::Table: return "table";
    case PlaneRole::Wall: return "wall";
    case PlaneRole::Other: return "other";
    }
    return "?";
}

nlohmann::json vec(const glm::dvec3& v) { return {v.x, v.y, v.z}; }

} // namespace

int planesCommand(std::span<char* const> args)
{
    std::string path;
    bool json = false;
    PlaneDetectionOptions options;
    for (std::size_t k = 0; k < args.size(); ++k) {
        const std::string a = args[k];
        double number = 0.0;
        if (a == "--help" || a == "-h") {
            std::fputs(kPlanesUsage, stdout);
            return 0;
        } else if (a == "--json") {
            json = true;
        } else if (a == "--threshold") {
            if (k + 1 >= args.size() || !parseNumber(args[++k], number) || !(number > 0.0))
                return usageError("planes", "--threshold needs a positive distance in metres", kPlanesUsage);
            options.distance_threshold = number;
        } else if (a == "--max-planes") {
            int n = 0;
            if (k + 1 >= args.size() || !parseWholeNumber(args[++k], n) || n < 1)
                return usageError("planes", "--max-planes needs a count >= 1", kPlanesUsage);
            options.max_planes = n;
        } else if (!a.empty() && a[0] == '-') {
            return usageError("planes", "unknown option '" + a + "'", kPlanesUsage);
        } else if (path.empty()) {
            path = a;
        } else {
            return usageError("planes", "only one point cloud, got '" + path + "' and '" + a + "'", kPlanesUsage);
        }
    }
    if (path.empty())
        return usageError("planes", "missing the point cloud", kPlanesUsage);
    PointCloudReport report;
    const PointCloud cloud = readPointCloud(path, &report);
    const auto start = std::chrono::steady_clock::now();
    const std::vector<Plane> planes = detectPlanes(cloud, options);
    const double ms = msSince(start);
    if (json) {
        nlohmann::json list = nlohmann::json::array();
        for (const Plane& p : planes) {
            nlohmann::json polygon = nlohmann::json::array();
            for (const glm::dvec3& v : p.polygon_world)
                polygon.push_back(vec(v));
            list.push_back({{"type", typeName(p.type)}, {"role", roleName(p.role)}, {"normal", vec(p.normal)}, {"offset", p.offset}, {"centre", vec(p.centre)},
                            {"extent", {p.extent.x, p.extent.y}}, {"inliers", p.inliers}, {"rms_distance", p.rms_distance},
                            {"polygon", polygon}});
        }
        std::cout << dumpFiniteJson({{"cloud", path}, {"points", cloud.size()}, {"skipped_nonfinite", report.skipped_nonfinite},
                                     {"skipped_out_of_range", report.skipped_out_of_range}, {"sensor_known", cloud.sensor_known},
                                     {"planes", list}, {"time_ms", ms}},
                                    2, "lumis planes --json")
                  << '\n';
        return 0;
    }
    std::printf("%s: %zu points (%lld non-finite, %lld beyond ±1e9 m skipped), %zu plane(s) in %.1f ms\n",
                path.c_str(), cloud.size(), report.skipped_nonfinite, report.skipped_out_of_range, planes.size(), ms);
    if (!cloud.sensor_known)
        std::printf("  no sensor position in the file: roles come from heights (docs/geometry.md); a 'sensor x y z' "
                    "comment lets normals face the sensor\n");
    int n = 0;
    for (const Plane& p : planes)
        std::printf("  %-2d %-7s %-15s normal (%.3f, %.3f, %.3f)  offset %8.4f m  centre (%.3f, %.3f, %.3f)  extent %.2f × %.2f m  "
                    "%d inliers, rms %.1f mm\n",
                    ++n, roleName(p.role), typeName(p.type), p.normal.x, p.normal.y, p.normal.z, p.offset, p.centre.x, p.centre.y, p.centre.z,
                    p.extent.x, p.extent.y, p.inliers, 1000.0 * p.rms_distance);
    return 0;
}

int meshCommand(std::span<char* const> args)
{
    std::string path, out;
    SdfOptions sdf;
    for (std::size_t k = 0; k < args.size(); ++k) {
        const std::string a = args[k];
        double number = 0.0;
        if (a == "--help" || a == "-h") {
            std::fputs(kMeshUsage, stdout);
            return 0;
        } else if (a == "--out") {
            if (k + 1 >= args.size())
                return usageError("mesh", "--out needs a file", kMeshUsage);
            out = args[++k];
        } else if (a == "--voxel") {
            if (k + 1 >= args.size() || !parseNumber(args[++k], number) || !(number > 0.0))
                return usageError("mesh", "--voxel needs a positive size in metres", kMeshUsage);
            sdf.voxel_size = number;
        } else if (!a.empty() && a[0] == '-') {
            return usageError("mesh", "unknown option '" + a + "'", kMeshUsage);
        } else if (path.empty()) {
            path = a;
        } else {
            return usageError("mesh", "only one point cloud, got '" + path + "' and '" + a + "'", kMeshUsage);
        }
    }
    if (path.empty())
        return usageError("mesh", "missing the point cloud", kMeshUsage);
    if (out.empty())
        return usageError("mesh", "missing --out", kMeshUsage);
#ifdef LUMIS_HAVE_SCENE
    static constexpr std::array<std::string_view, 3> kMeshExtensions = {".ply", ".obj", ".glb"};
#else
    static constexpr std::array<std::string_view, 2> kMeshExtensions = {".ply", ".obj"};
#endif
    checkOutputFile(out, kMeshExtensions, "the mesh"); // before any work
    OutputPlan plan;
    plan.addInput(path, "the input point cloud");
    plan.addOutput(out, "--out");
    plan.checkCollisions();
    PointCloudReport read;
    PointCloud cloud = readPointCloud(path, &read);
    auto t = std::chrono::steady_clock::now();
    std::size_t undefined = 0;
    if (cloud.normals.size() != cloud.points.size())
        undefined = computeNormals(cloud);
    const double normals_ms = msSince(t);
    t = std::chrono::steady_clock::now();
    SdfReport sdf_report;
    const SparseSdf field = buildSignedDistance(cloud, sdf, &sdf_report);
    const double sdf_ms = msSince(t);
    t = std::chrono::steady_clock::now();
    SurfaceReport surface;
    const Mesh mesh = extractSurface(field, {}, &surface);
    const double mc_ms = msSince(t);
    if (lowerExtension(out) == ".glb") {
#ifdef LUMIS_HAVE_SCENE
        writeMeshGlb(out, mesh);
#endif
    } else {
        writeMesh(out, mesh);
    }
    std::printf("%s: %zu points (%lld non-finite, %lld beyond ±1e9 m skipped, %zu without a normal) → %zu vertices, "
                "%zu triangles at %.3f m voxels\n"
                "  normals %.1f ms, signed distance %.1f ms (%zu samples, %zu conflicting: thin parts, %zu points beyond the "
                "grid), surface %.1f ms (%zu cells left out: holes)\n  %s\n",
                path.c_str(), cloud.size(), read.skipped_nonfinite, read.skipped_out_of_range, undefined,
                mesh.vertices.size(), mesh.triangles.size(), sdf.voxel_size, normals_ms, sdf_ms, sdf_report.samples,
                sdf_report.conflicting, sdf_report.points_out_of_range, mc_ms, surface.cells_skipped, out.c_str());
    return 0;
}

int compareCommand(std::span<char* const> args)
{
    std::string path, truth;
    bool json = false;
    MeshCompareOptions options;
    for (std::size_t k = 0; k < args.size(); ++k) {
        const std::string a = args[k];
        if (a == "--help" || a == "-h") {
            std::fputs(kCompareUsage, stdout);
            return 0;
        } else if (a == "--truth") {
            if (k + 1 >= args.size())
                return usageError("compare", "--truth needs a mesh", kCompareUsage);
            truth = args[++k];
        } else if (a == "--samples") {
            int n = 0;
            if (k + 1 >= args.size() || !parseWholeNumber(args[++k], n))
                return usageError("compare", "--samples needs a count (0 = the vertices)", kCompareUsage);
            options.samples = static_cast<std::size_t>(n);
        } else if (a == "--json") {
            json = true;
        } else if (!a.empty() && a[0] == '-') {
            return usageError("compare", "unknown option '" + a + "'", kCompareUsage);
        } else if (path.empty()) {
            path = a;
        } else {
            return usageError("compare", "only one mesh, got '" + path + "' and '" + a + "'", kCompareUsage);
        }
    }
    if (path.empty() || truth.empty())
        return usageError("compare", "give the mesh and --truth", kCompareUsage);
    TerminalProgress progress("compare", !json);
    if (progress.enabled())
        options.progress = [&progress](double done) { progress.fraction(done, "distances"); };
    options.reconstruction_name = "the mesh '" + path + "'";
    options.truth_name = "the ground truth '" + truth + "'";
    const MeshComparison c = compareMeshes(readMesh(path), readMesh(truth), options);
    progress.done();
    const DistanceStats& s = c.signed_to_truth;
    if (json) {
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

} // namespace lumis::cli
