#pragma once
// A triangle mesh as a value type (reconstructed real geometry, ground truth). OpenMesh does the
// mesh processing inside the .cpp files (geometry/mesh_processing.hpp); this header stays light.
#include <glm/vec3.hpp>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace lumis {

struct Mesh {
    std::vector<glm::dvec3> vertices;
    std::vector<std::array<int, 3>> triangles; // counter-clockwise seen from outside
    std::vector<glm::dvec3> normals;            // empty, or one per vertex
    bool empty() const { return triangles.empty(); }
};

// Limits on mesh files from outside (docs/geometry.md): larger files are refused before they are
// read (1 GiB holds 89 M binary float vertices), and a vertex beyond ±kMaxPointCoordinate
// (10⁹ m, lumis/core/geometry/coordinate_limits.hpp) is an error.
inline constexpr std::uintmax_t kMaxMeshFileBytes = std::uintmax_t{1} << 30;

// OFF (ASCII), PLY (ASCII/binary) and OBJ, by extension, with lumis' own strict readers. Every
// count a header declares is bounded by the file's size before anything is reserved; polygons
// become triangle fans and triangles that repeat a vertex are dropped. Throws lumis::Error naming
// the file and what was wrong (line, element, index out of range, NaN vertex, truncated data, a
// folder, device or FIFO, a file over kMaxMeshFileBytes).
Mesh readMesh(const std::string& path);
// PLY (binary) or OBJ, by extension. Throws lumis::Error naming the file.
void writeMesh(const std::string& path, const Mesh& mesh);

} // namespace lumis
