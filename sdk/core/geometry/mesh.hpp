#pragma once
// A triangle mesh as a value type (reconstructed real geometry, ground truth). OpenMesh does the
// mesh processing inside the .cpp files (geometry/mesh_processing.hpp); this header stays light.
#include <glm/vec3.hpp>

#include <array>
#include <string>
#include <vector>

namespace lumis {

struct Mesh {
    std::vector<glm::dvec3> vertices;
    std::vector<std::array<int, 3>> triangles; // counter-clockwise seen from outside
    std::vector<glm::dvec3> normals;            // empty, or one per vertex
    bool empty() const { return triangles.empty(); }
};

// OFF, PLY (ASCII/binary) and OBJ, by extension. Throws lumis::Error naming the file.
Mesh readMesh(const std::string& path);
// PLY (binary) or OBJ, by extension. Throws lumis::Error naming the file.
void writeMesh(const std::string& path, const Mesh& mesh);

} // namespace lumis
