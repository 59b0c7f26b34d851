// Prints the reconstruction table of docs/geometry.md: the Stanford bunny (data/geometry) scaled
// to 0.3 m, 100k points sampled on it with 2 mm Gaussian noise (per axis) and the mesh's own
// normals, reconstructed (signed distance + marching cubes) at several grid sizes and measured
// against the mesh (geometry/mesh_compare.hpp). Distances in millimetres. Optional argument:
// the number of points.
#include <lumis/core/geometry/marching_cubes.hpp>
#include <lumis/core/geometry/mesh.hpp>
#include <lumis/core/geometry/mesh_compare.hpp>
#include <lumis/core/geometry/signed_distance.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <string>

namespace {

double seconds(std::chrono::steady_clock::time_point t0)
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Centred on the origin, largest bounding-box side `size`; triangles flipped when the signed
// volume says they face inwards. Returns the volume sign found (+1 outward as stored).
int normalise(lumis::Mesh& mesh, double size)
{
    glm::dvec3 lo(mesh.vertices.front()), hi(lo);
    for (const auto& v : mesh.vertices) {
        lo = glm::min(lo, v);
        hi = glm::max(hi, v);
    }
    const glm::dvec3 extent = hi - lo;
    const double scale = size / std::max({extent.x, extent.y, extent.z});
    for (auto& v : mesh.vertices)
        v = (v - 0.5 * (lo + hi)) * scale;
    double volume = 0;
    for (const auto& t : mesh.triangles)
        volume += glm::dot(mesh.vertices[static_cast<std::size_t>(t[0])],
                           glm::cross(mesh.vertices[static_cast<std::size_t>(t[1])], mesh.vertices[static_cast<std::size_t>(t[2])]));
    if (volume >= 0)
        return 1;
    for (auto& t : mesh.triangles)
        std::swap(t[1], t[2]);
    return -1;
}

void row(const char* name, const std::string& grid, std::size_t triangles, const lumis::MeshComparison& c, double time_s,
         double compare_s)
{
    const auto& s = c.signed_to_truth;
    std::printf("| %s | %s | %zu | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.2f | %.2f |\n", name, grid.c_str(), triangles,
                1e3 * s.rmse, 1e3 * s.mean, 1e3 * s.median, 1e3 * s.stdev, 1e3 * c.chamfer, 1e3 * c.hausdorff, time_s, compare_s);
}

} // namespace

int main(int argc, char** argv)
{
    const std::size_t count = argc > 1 ? static_cast<std::size_t>(std::stoul(argv[1])) : 100000;
    const double object_size = 0.3, noise = 0.002;
    lumis::Mesh truth = lumis::readMesh(std::string(LUMIS_DATA_DIR) + "/geometry/bunny00.off");
    const int orientation = normalise(truth, object_size);

    auto t0 = std::chrono::steady_clock::now();
    const lumis::MeshDistance truth_distance(truth);
    const double build_s = seconds(t0);

    lumis::PointCloud cloud = lumis::samplePointsOnMesh(truth, count, 2024);
    std::mt19937_64 rng(7);
    std::normal_distribution<double> gauss(0.0, noise);
    for (auto& p : cloud.points)
        p += glm::dvec3(gauss(rng), gauss(rng), gauss(rng));
    cloud.sensor = glm::dvec3(0.0, -1.0, 0.5); // outside the object; normals come from the mesh

    std::printf("### Stanford bunny, %.2f m, %zu points, %.1f mm Gaussian noise per axis\n\n", object_size, count, 1e3 * noise);
    std::printf("Truth: %zu vertices, %zu triangles (stored %s); BVH built in %.3f s.\n\n", truth.vertices.size(),
                truth.triangles.size(), orientation > 0 ? "facing outwards" : "facing inwards, flipped", build_s);

    t0 = std::chrono::steady_clock::now();
    const lumis::DistanceStats input = lumis::summarize(lumis::signedDistances(cloud.points, truth_distance));
    std::printf("Input points against the truth: RMSE %.3f mm, mean %.3f mm, stdev %.3f mm (%zu queries in %.2f s).\n\n",
                1e3 * input.rmse, 1e3 * input.mean, 1e3 * input.stdev, count, seconds(t0));

    std::printf("Signed distance from %d points sampled on the reconstruction to the truth (positive outside); Chamfer = "
                "½ (mean reconstruction→truth + mean truth→reconstruction), unsquared point-to-surface distances over the "
                "same number of samples on each mesh; Hausdorff = the larger directed maximum over those samples. "
                "Time: signed distance + marching cubes; compare: both BVHs, sampling and all queries.\n\n",
                100000);
    std::printf("| method | grid (%% of %.2f m) | triangles | RMSE mm | mean mm | median mm | stdev mm | Chamfer mm | Hausdorff mm | time s | compare s |\n",
                object_size);
    std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (const double voxel : {0.04, 0.02, 0.01, 0.005}) {
        lumis::SdfOptions options;
        options.voxel_size = voxel;
        t0 = std::chrono::steady_clock::now();
        lumis::SdfReport sdf_report;
        const lumis::SparseSdf sdf = lumis::buildSignedDistance(cloud, options, &sdf_report);
        const lumis::Mesh mesh = lumis::extractSurface(sdf);
        const double time_s = seconds(t0);
        char grid[64];
        std::snprintf(grid, sizeof grid, "%.1f cm (%.1f %%)", 1e2 * voxel, 1e2 * voxel / object_size);
        if (mesh.empty()) {
            std::printf("| SDF + marching tetrahedra | %s | 0 | (no surface) | | | | | | %.2f | |\n", grid, time_s);
            continue;
        }
        t0 = std::chrono::steady_clock::now();
        const lumis::MeshComparison comparison = lumis::compareMeshes(mesh, truth, {100000, 11, {}});
        row("SDF + marching tetrahedra", grid, mesh.triangles.size(), comparison, time_s, seconds(t0));
    }
    return 0;
}
