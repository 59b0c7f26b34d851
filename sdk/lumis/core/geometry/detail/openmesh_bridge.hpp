#pragma once
// Mesh ↔ OpenMesh TriMesh for the .cpp files that use OpenMesh's algorithms. Only those include
// this header; public headers stay free of OpenMesh.
#include <lumis/core/geometry/mesh.hpp>

#include <OpenMesh/Core/IO/MeshIO.hh> // before the mesh headers (NOTES-deps.md)
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include <cstddef>

namespace lumis {

struct OpenMeshTraits : public OpenMesh::DefaultTraits {
    using Point = OpenMesh::Vec3d;
    using Normal = OpenMesh::Vec3d;
    VertexAttributes(OpenMesh::Attributes::Status);
    EdgeAttributes(OpenMesh::Attributes::Status);
    FaceAttributes(OpenMesh::Attributes::Status | OpenMesh::Attributes::Normal);
};
using OpenTriMesh = OpenMesh::TriMesh_ArrayKernelT<OpenMeshTraits>;

// Faces OpenMesh refuses (non-manifold, degenerate, bad indices) are left out and counted.
OpenTriMesh toOpenMesh(const Mesh& mesh, std::size_t* rejected_faces = nullptr);
// Deleted elements are skipped; vertex normals are copied when the TriMesh has them.
Mesh fromOpenMesh(const OpenTriMesh& mesh);

} // namespace lumis
