#pragma once
// The real scene's geometry the viewport draws over its picture and "drop on plane" lands on:
// the scene's real_mesh (settings.real_mesh, read with readMesh) and its planes — the catcher
// floor (settings.catcher_z, catcher_size) as plane 1 and the planes detectPlanes finds in the
// mesh — exactly what the scene's behaviours see (lumis/lua/behaviour_scene.hpp scenePlanes).
// Kept per document settings: read and detected again only when the mesh file or the catcher
// changes. An unreadable mesh is reported in `error`, never thrown into the frame.
#include <lumis/core/geometry/mesh.hpp>
#include <lumis/core/geometry/plane_tracker.hpp>
#include <lumis/scene/document/scene_document.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace lumis::editor {

// The mesh's edges for a wireframe: each shared edge once (vertex indices, smaller first). At
// most `budget` of them, spread evenly over the mesh when it has more (`total` says how many).
struct MeshEdges {
    std::vector<std::array<int, 2>> edges;
    std::size_t total = 0; // distinct edges of the whole mesh
    bool capped() const { return edges.size() < total; }
};
inline constexpr std::size_t kMaxWireframeEdges = 20000;
MeshEdges wireframeEdges(const Mesh& mesh, std::size_t budget = kMaxWireframeEdges);

// A plane's outline in the world: polygon_world, else its local polygon, else its extent rectangle.
std::vector<glm::dvec3> planeOutline(const Plane& plane);

struct RealGeometry {
    std::string mesh_path;            // resolved; "" when the scene names none
    std::optional<Mesh> mesh;         // nullopt: none named, or it could not be read
    MeshEdges edges;                  // of the mesh, for the wireframe
    std::vector<TrackedPlane> planes; // the catcher (id 1) first, then the mesh's
    std::string error;                // why the mesh is missing ("" when it is fine)
    double read_ms = 0, detect_ms = 0;
};

class RealGeometryCache {
public:
    // The geometry for the document's settings, read and detected again when its real_mesh
    // (resolved against the scene's folder) or its catcher changed since the last call.
    const RealGeometry& update(const SceneDocument& document);
    const RealGeometry& geometry() const { return geometry_; }
    // Times the mesh was read and its planes detected (the tests check the cache with it).
    int loads() const { return loads_; }

private:
    RealGeometry geometry_;
    bool valid_ = false;
    double catcher_z_ = 0, catcher_size_ = 0;
    int loads_ = 0;
};

} // namespace lumis::editor
