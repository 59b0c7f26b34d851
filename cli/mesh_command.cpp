// `lumis mesh CLOUD --out MESH`: a surface from a point cloud (docs/geometry.md): normals where
// the cloud has none, a sparse signed distance field, then marching tetrahedra.
#include "command.hpp"
#include "elapsed.hpp"
#include "outputs.hpp"

#include <lumis/core/geometry/marching_cubes.hpp>
#include <lumis/core/geometry/mesh.hpp>
#include <lumis/core/geometry/normals.hpp>
#include <lumis/core/geometry/point_cloud.hpp>
#include <lumis/core/geometry/signed_distance.hpp>
#include <lumis/core/io/file_io.hpp>
#ifdef LUMIS_HAVE_SCENE
#include <lumis/scene/gltf/gltf_mesh_writer.hpp>
#endif

#include <array>
#include <cstdio>
#include <memory>
#include <string>
#include <string_view>

namespace lumis::cli {
namespace {

#ifdef LUMIS_HAVE_SCENE
constexpr std::array<std::string_view, 3> kMeshExtensions = {".ply", ".obj", ".glb"};
#else
constexpr std::array<std::string_view, 2> kMeshExtensions = {".ply", ".obj"};
#endif

struct MeshArguments {
    std::string path, out;
    SdfOptions sdf;
};

int runMesh(const MeshArguments& a)
{
    const std::string& path = a.path;
    const std::string& out = a.out;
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
    const SparseSdf field = buildSignedDistance(cloud, a.sdf, &sdf_report);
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
                mesh.vertices.size(), mesh.triangles.size(), a.sdf.voxel_size, normals_ms, sdf_ms, sdf_report.samples,
                sdf_report.conflicting, sdf_report.points_out_of_range, mc_ms, surface.cells_skipped, out.c_str());
    return 0;
}

} // namespace

RunCommand declareMesh(CommandOptions& o)
{
    auto a = std::make_shared<MeshArguments>();
    o.positional("CLOUD", a->path, "a point cloud (.ply or .xyz, metres, Z up)");
    o.text("--out", a->out, "MESH", "the reconstructed surface (.ply, .obj, or .glb with the scene layer); replaced atomically",
           Given::Required);
    o.value("--voxel", "M", "grid spacing of the signed distance field, metres (default 0.04)",
            readPositive(a->sdf.voxel_size, "size in metres"));
    return [a] { return runMesh(*a); };
}

} // namespace lumis::cli
