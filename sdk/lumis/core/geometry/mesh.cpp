// Mesh files through OpenMesh's writers; lumis::Error names the file on failure. Reading is lumis'
// own (mesh_read.cpp): OpenMesh's readers trust the headers they parse.
#include <lumis/core/geometry/mesh.hpp>

#include <lumis/core/error.hpp>
#include <lumis/core/geometry/detail/openmesh_bridge.hpp>
#include <lumis/core/io/file_io.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace lumis {
void writeMesh(const std::string& path, const Mesh& mesh)
{
    const std::string ext = lowerExtension(path);
    if (ext != ".ply" && ext != ".obj")
        throw Error("writeMesh: " + path + ": unsupported extension '" + ext + "' (use .ply or .obj)");
    std::size_t rejected = 0;
    OpenTriMesh om = toOpenMesh(mesh, &rejected);
    if (rejected > 0)
        throw Error("writeMesh: " + path + ": " + std::to_string(rejected) +
                    " triangles have bad indices or are non-manifold; not written");
    OpenMesh::IO::Options opt;
    if (ext == ".ply")
        opt += OpenMesh::IO::Options::Binary;
    if (mesh.normals.size() == mesh.vertices.size() && !mesh.normals.empty()) {
        om.request_vertex_normals();
        for (const auto vh : om.vertices()) {
            const auto& n = mesh.normals[static_cast<std::size_t>(vh.idx())];
            om.set_normal(vh, OpenTriMesh::Normal(n.x, n.y, n.z));
        }
        opt += OpenMesh::IO::Options::VertexNormal;
    }
    // Into memory first, then atomically: a full disk or a killed process never leaves half a mesh.
    std::ostringstream bytes(std::ios::out | std::ios::binary);
    if (!OpenMesh::IO::write_mesh(om, bytes, ext.substr(1), opt) || !bytes)
        throw Error("writeMesh: " + path + ": OpenMesh could not encode the mesh as " + ext.substr(1));
    writeFileAtomically(path, bytes.view());
}

} // namespace lumis
