#pragma once
// glTF 2.0 (.gltf with its buffers, .glb) → an OSG subgraph, through tinygltf. The asset's Y-up
// frame is turned to lumis' Z-up at the root (a +90° rotation about X), so glTF's ground plane
// y = 0 becomes z = 0. Tangents go to vertex attribute kTangentAttribute, textures to the units
// of shader_interface.hpp (included for those names).
#include <lumis/scene/materials/shader_interface.hpp>

#include <osg/Node>
#include <osg/ref_ptr>

#include <cstddef>
#include <cstdint>
#include <string>

namespace lumis {

// Limits on what a glTF file may ask for (docs/reliability.md). Past one, loading throws
// lumis::Error naming the file and the limit: hostile input never allocates without bound.
inline constexpr std::uintmax_t kMaxGltfFileBytes = std::uintmax_t{1} << 30;     // .gltf or .glb, 1 GiB
inline constexpr std::uintmax_t kMaxGltfResourceBytes = std::uintmax_t{1} << 30; // each external buffer or image file
inline constexpr std::size_t kMaxGltfJsonDepth = 64;              // nested arrays/objects (tinygltf recurses)
inline constexpr std::size_t kMaxGltfNodes = std::size_t{1} << 18; // 262144 nodes in a file
inline constexpr int kMaxGltfNodeDepth = 256;                     // levels of the node hierarchy
inline constexpr std::size_t kMaxGltfVerticesPerPrimitive = std::size_t{1} << 24; // 16.8 M
inline constexpr std::size_t kMaxGltfIndicesPerPrimitive = std::size_t{1} << 26;  // 67 M (22 M triangles)
inline constexpr std::size_t kMaxGltfVertices = std::size_t{1} << 25;             // 33.6 M in all primitives
inline constexpr std::size_t kMaxGltfIndices = std::size_t{1} << 27;              // 134 M in all primitives
inline constexpr std::uint64_t kMaxGltfImagePixels = std::uint64_t{1} << 26;      // 67 M (8192²) per image
inline constexpr std::uint32_t kMaxGltfImageSide = 16384;                          // pixels, either side
inline constexpr std::uint64_t kMaxGltfTotalImagePixels = std::uint64_t{1} << 28; // 268 M in all images (1 GiB RGBA8)

struct GltfLoadOptions {
    bool z_up = true;               // rotate Y-up assets to Z-up at the root
    bool generate_tangents = true;  // MikkTSpace-like per-vertex tangents when the asset has none
    // Buffer and image URIs are files in the asset's folder (or below it) unless this is set:
    // "../x", absolute paths and links that lead out of the folder are refused. data: URIs are
    // always read. Devices, FIFOs and folders are refused either way.
    bool allow_outside_asset_folder = false;
    // The pixels all of the file's images may declare together; past it the load is refused
    // before the next image is decoded.
    std::uint64_t max_total_image_pixels = kMaxGltfTotalImagePixels;
};

// Loads the default scene (or the first). Throws lumis::Error naming the file and what is wrong
// (missing file, malformed JSON, truncated binary, missing buffer, unsupported primitive, a node
// with two parents, a URI outside the asset's folder, a limit above exceeded…).
osg::ref_ptr<osg::Node> loadGltf(const std::string& path, const GltfLoadOptions& options = {});

} // namespace lumis
