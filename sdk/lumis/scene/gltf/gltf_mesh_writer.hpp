#pragma once
// Writes a lumis::Mesh (reconstructed real geometry) as binary glTF 2.0 (.glb): positions,
// normals when present, 32-bit indices; turned from lumis' Z-up to glTF's Y-up, so loadGltf reads
// it back where it was. Written by hand with nlohmann::json: tiny_gltf.h stays in one TU.
#include <lumis/core/geometry/mesh.hpp>

#include <string>

namespace lumis {

// Throws lumis::Error naming the file when it cannot be written or the mesh has bad indices.
void writeMeshGlb(const std::string& path, const Mesh& mesh);

} // namespace lumis
