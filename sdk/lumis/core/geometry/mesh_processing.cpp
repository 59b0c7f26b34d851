// Topology from an undirected edge map (it also sees the non-manifold edges OpenMesh cannot hold);
// boundary loops follow the boundary half-edges tip to tail.
#include <lumis/core/geometry/mesh_processing.hpp>

#include <lumis/core/geometry/detail/openmesh_bridge.hpp>

#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModHausdorffT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>

#include <glm/geometric.hpp>

#include <cstdint>
#include <numeric>
#include <unordered_map>

namespace lumis {
namespace {

std::uint64_t undirected(int a, int b)
{
    const auto lo = static_cast<std::uint32_t>(std::min(a, b)), hi = static_cast<std::uint32_t>(std::max(a, b));
    return (static_cast<std::uint64_t>(lo) << 32) | hi;
}

struct EdgeUse {
    int count = 0;
    int forward = 0; // uses running lo → hi
    int a = 0, b = 0; // the direction of the last use (the boundary direction when count == 1)
    int face = 0;
};

int findRoot(std::vector<int>& parent, int x)
{
    while (parent[static_cast<std::size_t>(x)] != x)
        x = parent[static_cast<std::size_t>(x)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
    return x;
}

bool validTriangle(const std::array<int, 3>& t, int nv)
{
    for (int v : t)
        if (v < 0 || v >= nv)
            return false;
    return t[0] != t[1] && t[1] != t[2] && t[0] != t[2];
}

} // namespace

MeshTopology analyzeTopology(const Mesh& mesh)
{
    MeshTopology topo;
    const int nv = static_cast<int>(mesh.vertices.size());
    std::unordered_map<std::uint64_t, EdgeUse> edges;
    edges.reserve(mesh.triangles.size() * 2);
    std::vector<char> used(mesh.vertices.size(), 0);
    std::vector<int> parent(mesh.triangles.size());
    std::iota(parent.begin(), parent.end(), 0);
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
        const auto& t = mesh.triangles[f];
        if (!validTriangle(t, nv))
            continue;
        ++topo.faces;
        for (int i = 0; i < 3; ++i) {
            const int a = t[static_cast<std::size_t>(i)], b = t[static_cast<std::size_t>((i + 1) % 3)];
            used[static_cast<std::size_t>(a)] = 1;
            EdgeUse& e = edges[undirected(a, b)];
            if (e.count > 0) {
                const int r1 = findRoot(parent, e.face), r2 = findRoot(parent, static_cast<int>(f));
                parent[static_cast<std::size_t>(r1)] = r2;
            }
            ++e.count;
            e.forward += a < b ? 1 : 0;
            e.a = a;
            e.b = b;
            e.face = static_cast<int>(f);
        }
    }
    topo.edges = edges.size();
    for (char u : used)
        topo.vertices += u ? 1 : 0;
    std::unordered_multimap<int, int> boundary_next; // tail → tip of boundary half-edges
    for (const auto& [key, e] : edges) {
        if (e.count == 1) {
            ++topo.boundary_edges;
            boundary_next.emplace(e.a, e.b);
        } else if (e.count > 2) {
            ++topo.non_manifold_edges;
        } else if (e.forward != 1) {
            ++topo.inconsistent_edges;
        }
    }
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
        if (validTriangle(mesh.triangles[f], nv) && findRoot(parent, static_cast<int>(f)) == static_cast<int>(f))
            ++topo.components;
    // Walk loops: take any unused boundary half-edge, follow tip → next tail until back at the start.
    while (!boundary_next.empty()) {
        auto it = boundary_next.begin();
        const int start = it->first;
        int at = it->second;
        double length = glm::distance(mesh.vertices[static_cast<std::size_t>(start)], mesh.vertices[static_cast<std::size_t>(at)]);
        boundary_next.erase(it);
        while (at != start) {
            auto next = boundary_next.find(at);
            if (next == boundary_next.end())
                break; // an open chain (inconsistent orientation): counted as one loop
            const int to = next->second;
            length += glm::distance(mesh.vertices[static_cast<std::size_t>(at)], mesh.vertices[static_cast<std::size_t>(to)]);
            boundary_next.erase(next);
            at = to;
        }
        topo.boundary_loops.push_back(length);
    }
    return topo;
}

Mesh decimate(const Mesh& mesh, const DecimationOptions& options)
{
    OpenTriMesh om = toOpenMesh(mesh);
    om.request_face_normals();
    om.update_face_normals();
    using Decimater = OpenMesh::Decimater::DecimaterT<OpenTriMesh>;
    Decimater decimater(om);
    OpenMesh::Decimater::ModQuadricT<OpenTriMesh>::Handle quadric;
    OpenMesh::Decimater::ModNormalFlippingT<OpenTriMesh>::Handle flipping;
    OpenMesh::Decimater::ModHausdorffT<OpenTriMesh>::Handle hausdorff;
    decimater.add(quadric);
    decimater.add(flipping);
    decimater.module(quadric).unset_max_err(); // the priority; its area-weighted error has no unit
    if (options.max_error > 0.0) {
        decimater.add(hausdorff); // the bound, in metres, against the original vertices
        decimater.module(hausdorff).set_tolerance(options.max_error);
    }
    if (!decimater.initialize())
        return fromOpenMesh(om);
    if (options.target_faces > 0)
        decimater.decimate_to_faces(0, options.target_faces);
    else
        decimater.decimate();
    om.garbage_collection();
    Mesh out = fromOpenMesh(om);
    if (!mesh.normals.empty())
        out.normals = computeVertexNormals(out);
    return out;
}

Mesh smooth(const Mesh& mesh, const SmoothingOptions& options)
{
    Mesh out = mesh;
    const std::size_t nv = mesh.vertices.size();
    const int nvi = static_cast<int>(nv);
    std::vector<std::vector<int>> ring(nv);
    std::unordered_map<std::uint64_t, int> edge_count;
    for (const auto& t : mesh.triangles) {
        if (!validTriangle(t, nvi))
            continue;
        for (int i = 0; i < 3; ++i) {
            const int a = t[static_cast<std::size_t>(i)], b = t[static_cast<std::size_t>((i + 1) % 3)];
            if (edge_count[undirected(a, b)]++ == 0) {
                ring[static_cast<std::size_t>(a)].push_back(b);
                ring[static_cast<std::size_t>(b)].push_back(a);
            }
        }
    }
    std::vector<char> fixed(nv, 0);
    if (options.keep_boundary)
        for (const auto& [key, count] : edge_count)
            if (count == 1) {
                fixed[static_cast<std::size_t>(key >> 32)] = 1;
                fixed[static_cast<std::size_t>(key & 0xffffffffu)] = 1;
            }
    std::vector<glm::dvec3> delta(nv);
    auto step = [&](double factor) {
        for (std::size_t v = 0; v < nv; ++v) {
            delta[v] = glm::dvec3(0.0);
            if (fixed[v] || ring[v].empty())
                continue;
            glm::dvec3 mean(0.0);
            for (int u : ring[v])
                mean += out.vertices[static_cast<std::size_t>(u)];
            delta[v] = factor * (mean / static_cast<double>(ring[v].size()) - out.vertices[v]);
        }
        for (std::size_t v = 0; v < nv; ++v)
            out.vertices[v] += delta[v];
    };
    for (int it = 0; it < options.iterations; ++it) {
        step(options.lambda);
        if (options.mu != 0.0)
            step(options.mu);
    }
    if (!mesh.normals.empty())
        out.normals = computeVertexNormals(out);
    return out;
}

std::vector<glm::dvec3> computeVertexNormals(const Mesh& mesh)
{
    std::vector<glm::dvec3> normals(mesh.vertices.size(), glm::dvec3(0.0));
    const int nv = static_cast<int>(mesh.vertices.size());
    for (const auto& t : mesh.triangles) {
        if (!validTriangle(t, nv))
            continue;
        const glm::dvec3& a = mesh.vertices[static_cast<std::size_t>(t[0])];
        const glm::dvec3 n = glm::cross(mesh.vertices[static_cast<std::size_t>(t[1])] - a,
                                        mesh.vertices[static_cast<std::size_t>(t[2])] - a); // 2 × area
        for (int v : t)
            normals[static_cast<std::size_t>(v)] += n;
    }
    for (auto& n : normals) {
        const double len = glm::length(n);
        n = len > 0.0 && std::isfinite(len) ? n / len : glm::dvec3(0.0);
    }
    return normals;
}

} // namespace lumis
