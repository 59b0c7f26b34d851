#include <editor/core/real_geometry.hpp>

#include <lumis/core/error.hpp>
#include <lumis/lua/behaviour_scene.hpp>

#include <algorithm>
#include <chrono>

namespace lumis::editor {

namespace {

double msSince(std::chrono::steady_clock::time_point start)
{
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

} // namespace

MeshEdges wireframeEdges(const Mesh& mesh, std::size_t budget)
{
    MeshEdges out;
    std::vector<std::array<int, 2>> all;
    all.reserve(mesh.triangles.size() * 3);
    const int count = static_cast<int>(mesh.vertices.size());
    for (const std::array<int, 3>& t : mesh.triangles)
        for (int k = 0; k < 3; ++k) {
            const int a = t[k], b = t[(k + 1) % 3];
            if (a == b || a < 0 || b < 0 || a >= count || b >= count)
                continue;
            all.push_back({std::min(a, b), std::max(a, b)});
        }
    std::sort(all.begin(), all.end());
    all.erase(std::unique(all.begin(), all.end()), all.end());
    out.total = all.size();
    if (all.size() <= budget) {
        out.edges = std::move(all);
        return out;
    }
    // Every (total / budget)-th edge: sorted by vertex, so the kept ones cover the whole mesh.
    out.edges.reserve(budget);
    for (std::size_t k = 0; k < budget; ++k)
        out.edges.push_back(all[k * all.size() / budget]);
    return out;
}

std::vector<glm::dvec3> planeOutline(const Plane& plane)
{
    if (plane.polygon_world.size() >= 3)
        return plane.polygon_world;
    std::vector<glm::dvec2> local = plane.polygon;
    if (local.size() < 3) {
        const double hx = 0.5 * plane.extent.x, hy = 0.5 * plane.extent.y;
        if (!(hx > 0.0 && hy > 0.0))
            return {};
        local = {{-hx, -hy}, {hx, -hy}, {hx, hy}, {-hx, hy}};
    }
    std::vector<glm::dvec3> world;
    world.reserve(local.size());
    for (const glm::dvec2& q : local)
        world.push_back(plane.centre + plane.orientation * glm::dvec3(q, 0.0));
    return world;
}

const RealGeometry& RealGeometryCache::update(const SceneDocument& document)
{
    const SceneSettings& s = document.settings();
    const std::string path = s.real_mesh.empty() ? std::string() : document.resolvePath(s.real_mesh);
    if (valid_ && path == geometry_.mesh_path && s.catcher_z == catcher_z_ && s.catcher_size == catcher_size_)
        return geometry_;
    const bool same_mesh = valid_ && path == geometry_.mesh_path;
    valid_ = true;
    catcher_z_ = s.catcher_z;
    catcher_size_ = s.catcher_size;
    if (!same_mesh) { // a catcher change alone keeps the mesh (and its error)
        geometry_ = RealGeometry{};
        geometry_.mesh_path = path;
        if (!path.empty()) {
            const auto start = std::chrono::steady_clock::now();
            try {
                geometry_.mesh = readSceneMesh(document);
                if (geometry_.mesh)
                    geometry_.edges = wireframeEdges(*geometry_.mesh);
            } catch (const std::exception& e) { // lumis::Error, or bad_alloc for a mesh too large
                geometry_.mesh.reset();
                geometry_.error = std::string("the scene's real mesh: ") + e.what();
            }
            geometry_.read_ms = msSince(start);
        }
    }
    const auto start = std::chrono::steady_clock::now();
    try {
        geometry_.planes = scenePlanes(document, geometry_.mesh ? &*geometry_.mesh : nullptr);
    } catch (const std::exception& e) {
        geometry_.planes = scenePlanes(document, nullptr); // the floor at least
        geometry_.error = std::string("plane detection on the scene's real mesh: ") + e.what();
    }
    geometry_.detect_ms = msSince(start);
    ++loads_;
    return geometry_;
}

} // namespace lumis::editor
