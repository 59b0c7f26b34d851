#pragma once
// Reconstruction against ground truth (docs/geometry.md): exact point–triangle distances
// (Ericson, Real-Time Collision Detection §5.1.5) over a BVH of the truth's triangles, signed by
// angle-weighted pseudo-normals (Bærentzen & Aanæs 2005: correct at edges and vertices too),
// with the statistics the thesis reports plus Chamfer and Hausdorff.
#include <lumis/core/geometry/mesh.hpp>
#include <lumis/core/geometry/point_cloud.hpp>

#include <glm/vec3.hpp>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace lumis {

// Which Voronoi region of the triangle the closest point lies in.
enum class TriangleRegion { Face, EdgeAB, EdgeBC, EdgeCA, VertexA, VertexB, VertexC };

struct TrianglePoint {
    glm::dvec3 point{0.0};
    TriangleRegion region = TriangleRegion::Face;
};

// Closest point of triangle abc to p. Degenerate (zero-area) triangles are handled as their
// longest segment.
TrianglePoint closestPointOnTriangle(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c);

// Nearest-surface queries against one mesh. Outside is where the triangles' normals point
// (counter-clockwise seen from outside). Throws lumis::Error for an empty mesh or a triangle
// index out of range; zero-area triangles are skipped.
class MeshDistance {
public:
    explicit MeshDistance(const Mesh& mesh);
    ~MeshDistance();
    MeshDistance(MeshDistance&&) noexcept;
    MeshDistance& operator=(MeshDistance&&) noexcept;

    struct Hit {
        double distance = 0.0;        // unsigned, metres
        double signed_distance = 0.0; // > 0 outside, < 0 inside
        glm::dvec3 point{0.0};        // closest point on the surface
        int triangle = -1;
    };
    // A non-finite p gives NaN distances and triangle −1.
    Hit closest(const glm::dvec3& p) const;
    std::size_t triangleCount() const; // usable (non-degenerate) triangles

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// Signed distance of each point to `truth` (NaN for non-finite points).
std::vector<double> signedDistances(const std::vector<glm::dvec3>& points, const MeshDistance& truth);

struct DistanceStats {
    long long count = 0;      // finite values summarised
    long long nonfinite = 0;  // skipped
    double rmse = 0, mean = 0, median = 0, stdev = 0; // stdev: population (divide by n)
    double mean_abs = 0, max_abs = 0;
};
DistanceStats summarize(const std::vector<double>& values);

// Area-weighted uniform points on the mesh with their face normals; deterministic per seed
// (std::mt19937_64). The cloud's sensor is left at the origin. Throws lumis::Error for a mesh
// with no area.
PointCloud samplePointsOnMesh(const Mesh& mesh, std::size_t count, std::uint64_t seed);

struct MeshCompareOptions {
    std::size_t samples = 100000; // points sampled on each mesh; 0: use the vertices instead
    std::uint64_t seed = 1;
    // Called now and then with the fraction done (0 to 1), on the calling thread; empty: none.
    std::function<void(double)> progress;
    // How errors name the two meshes (e.g. their files): "the reconstruction 'a.ply': …".
    std::string reconstruction_name = "the reconstruction";
    std::string truth_name = "the ground truth";
};

struct MeshComparison {
    DistanceStats signed_to_truth;      // reconstruction points → truth surface, signed
    double recon_to_truth_mean = 0;     // directed mean of |d|, reconstruction points → truth
    double truth_to_recon_mean = 0;     // truth points → reconstruction surface
    double recon_to_truth_max = 0, truth_to_recon_max = 0;
    // Chamfer: ½ (recon_to_truth_mean + truth_to_recon_mean), unsquared point-to-surface
    // distances. Hausdorff: max of the two directed maxima over the samples (a lower bound of
    // the true one, converging with the sample count).
    double chamfer = 0, hausdorff = 0;
};
MeshComparison compareMeshes(const Mesh& reconstruction, const Mesh& truth, const MeshCompareOptions& options = {});

} // namespace lumis
