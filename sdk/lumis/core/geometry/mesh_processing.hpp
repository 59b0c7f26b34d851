#pragma once
// Processing of reconstructed meshes: topology report (holes, non-manifold edges), quadric
// decimation, Taubin smoothing, vertex normals. OpenMesh does the decimation inside the .cpp.
#include <lumis/core/geometry/mesh.hpp>

#include <cstddef>
#include <vector>

namespace lumis {

struct MeshTopology {
    std::size_t vertices = 0; // referenced by a triangle
    std::size_t edges = 0;
    std::size_t faces = 0;
    std::size_t boundary_edges = 0;      // used by one triangle
    std::size_t non_manifold_edges = 0;  // used by three or more
    std::size_t inconsistent_edges = 0;  // two triangles that run it the same way (flipped orientation)
    std::vector<double> boundary_loops;  // length in metres of each hole's boundary loop
    std::size_t components = 0;          // connected through shared edges
    long long euler() const { return static_cast<long long>(vertices) - static_cast<long long>(edges) + static_cast<long long>(faces); }
    bool closed() const { return boundary_edges == 0 && non_manifold_edges == 0; }
};

MeshTopology analyzeTopology(const Mesh& mesh);

struct DecimationOptions {
    std::size_t target_faces = 0; // stop at this many triangles (0: only max_error decides)
    double max_error = 0.0;       // metres: Hausdorff distance bound to the original vertices; 0: none
};
// Quadric edge collapses (OpenMesh Decimater: ModQuadric orders them, ModNormalFlipping refuses
// flips, ModHausdorff bounds the error). Triangles OpenMesh cannot hold (non-manifold) are dropped.
Mesh decimate(const Mesh& mesh, const DecimationOptions& options);

struct SmoothingOptions {
    int iterations = 10;
    double lambda = 0.5;  // shrinking step
    double mu = -0.53;    // inflating step (Taubin); 0 gives plain Laplacian smoothing (shrinks)
    bool keep_boundary = true;
};
// Uniform-weight Taubin λ|μ smoothing; vertex normals are recomputed if the mesh had them.
Mesh smooth(const Mesh& mesh, const SmoothingOptions& options = {});

// Area-weighted unit vertex normals (zero for unreferenced vertices).
std::vector<glm::dvec3> computeVertexNormals(const Mesh& mesh);

} // namespace lumis
