#pragma once
// glTF 2.0 (.gltf with its buffers, .glb) → an OSG subgraph, through tinygltf. The asset's Y-up
// frame is turned to lumis' Z-up at the root (a +90° rotation about X), so glTF's ground plane
// y = 0 becomes z = 0.
#include <osg/Node>
#include <osg/ref_ptr>

#include <string>

namespace lumis {

struct GltfLoadOptions {
    bool z_up = true;               // rotate Y-up assets to Z-up at the root
    bool generate_tangents = true;  // MikkTSpace-like per-vertex tangents when the asset has none
};

// Loads the default scene (or the first). Throws lumis::Error naming the file and what is wrong
// (missing file, malformed JSON, truncated binary, missing buffer, unsupported primitive…).
osg::ref_ptr<osg::Node> loadGltf(const std::string& path, const GltfLoadOptions& options = {});

// Vertex attribute locations the loader uses for what OSG has no fixed slot for.
inline constexpr unsigned kTangentAttribute = 6; // vec4 tangent (xyz, handedness w)

} // namespace lumis
