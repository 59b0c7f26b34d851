// Marching tetrahedra on the Kuhn split: tetrahedron (0, e_a, e_a + e_b, 1) for every order (a, b, c)
// of the axes. Every tetrahedron edge joins corners whose bit sets nest, so an edge is named by its
// lower grid point and its direction (1..7), which welds vertices across cubes. Triangles are
// oriented on their edge midpoints (the zero set of the corners' signs, never degenerate) so that
// they face from the inside corners towards the outside ones.
#include <lumis/core/geometry/marching_cubes.hpp>

#include <glm/geometric.hpp>

#include <array>
#include <cstdint>
#include <unordered_map>

namespace lumis {
namespace {

constexpr std::array<std::array<int, 4>, 6> kTetrahedra = {{
    {0, 1, 3, 7}, {0, 1, 5, 7}, {0, 2, 3, 7}, {0, 2, 6, 7}, {0, 4, 5, 7}, {0, 4, 6, 7},
}};

glm::ivec3 cornerOffset(int c) { return {c & 1, (c >> 1) & 1, (c >> 2) & 1}; }

std::uint64_t edgeKey(const glm::ivec3& lower, int direction)
{
    constexpr std::int64_t mask = (1LL << 20) - 1;
    return (static_cast<std::uint64_t>(lower.x & mask) << 43) | (static_cast<std::uint64_t>(lower.y & mask) << 23) |
           (static_cast<std::uint64_t>(lower.z & mask) << 3) | static_cast<std::uint64_t>(direction);
}

class Extractor {
public:
    Extractor(const SparseSdf& sdf, Mesh& mesh) : sdf_(sdf), mesh_(mesh) { vertices_.reserve(sdf.blocks().size() * 64); }

    void cube(const glm::ivec3& base, const std::array<float, 8>& value)
    {
        for (const auto& tet : kTetrahedra) {
            int inside[4], outside[4], ni = 0, no = 0;
            for (int c : tet)
                (value[static_cast<std::size_t>(c)] < 0.0f ? inside[ni++] : outside[no++]) = c;
            if (ni == 0 || no == 0)
                continue;
            if (ni == 1 || no == 1) {
                const int apex = ni == 1 ? inside[0] : outside[0];
                const int* others = ni == 1 ? outside : inside;
                triangle(base, value, {{{apex, others[0]}, {apex, others[1]}, {apex, others[2]}}}, inside, ni,
                         outside, no);
            } else { // a quad: inside a, b and outside c, d cut along a–c, a–d, b–d, b–c
                const Edge q[4] = {{inside[0], outside[0]}, {inside[0], outside[1]}, {inside[1], outside[1]},
                                   {inside[1], outside[0]}};
                triangle(base, value, {{q[0], q[1], q[2]}}, inside, ni, outside, no);
                triangle(base, value, {{q[0], q[2], q[3]}}, inside, ni, outside, no);
            }
        }
    }

private:
    struct Edge {
        int a, b;
    };

    glm::dvec3 cornerPos(const glm::ivec3& base, int c) const { return sdf_.position(base + cornerOffset(c)); }

    int vertex(const glm::ivec3& base, const std::array<float, 8>& value, Edge e)
    {
        const int lo = (e.a & e.b) == e.a ? e.a : e.b, hi = lo == e.a ? e.b : e.a;
        const std::uint64_t key = edgeKey(base + cornerOffset(lo), hi ^ lo);
        const auto [it, added] = vertices_.try_emplace(key, static_cast<int>(mesh_.vertices.size()));
        if (added) {
            const double fa = value[static_cast<std::size_t>(lo)], fb = value[static_cast<std::size_t>(hi)];
            // Kept off the corners: a corner at exactly 0 would otherwise gather zero-area triangles.
            const double t = glm::clamp(fa / (fa - fb), 1e-3, 1.0 - 1e-3);
            const glm::dvec3 pa = cornerPos(base, lo), pb = cornerPos(base, hi);
            mesh_.vertices.push_back(pa + t * (pb - pa));
        }
        return it->second;
    }

    void triangle(const glm::ivec3& base, const std::array<float, 8>& value, std::array<Edge, 3> edges,
                  const int* inside, int ni, const int* outside, int no)
    {
        glm::dvec3 mid[3];
        for (int i = 0; i < 3; ++i)
            mid[i] = 0.5 * (cornerPos(base, edges[static_cast<std::size_t>(i)].a) +
                            cornerPos(base, edges[static_cast<std::size_t>(i)].b));
        glm::dvec3 c_in(0.0), c_out(0.0);
        for (int i = 0; i < ni; ++i)
            c_in += cornerPos(base, inside[i]) / static_cast<double>(ni);
        for (int i = 0; i < no; ++i)
            c_out += cornerPos(base, outside[i]) / static_cast<double>(no);
        if (glm::dot(glm::cross(mid[1] - mid[0], mid[2] - mid[0]), c_out - c_in) < 0.0)
            std::swap(edges[1], edges[2]);
        mesh_.triangles.push_back({vertex(base, value, edges[0]), vertex(base, value, edges[1]),
                                   vertex(base, value, edges[2])});
    }

    const SparseSdf& sdf_;
    Mesh& mesh_;
    std::unordered_map<std::uint64_t, int> vertices_;
};

} // namespace

Mesh extractSurface(const SparseSdf& sdf, const SurfaceOptions& options, SurfaceReport* report)
{
    Mesh mesh;
    SurfaceReport stats;
    Extractor extractor(sdf, mesh);
    constexpr int kB = SparseSdf::kBlock;
    for (const auto& [key, block] : sdf.blocks()) {
        const glm::ivec3 origin = SparseSdf::blockFromKey(key) * kB;
        for (int z = 0; z < kB; ++z)
            for (int y = 0; y < kB; ++y)
                for (int x = 0; x < kB; ++x) {
                    const SdfSample& s = block->samples[static_cast<std::size_t>((z * kB + y) * kB + x)];
                    if (s.count == 0)
                        continue;
                    const glm::ivec3 base = origin + glm::ivec3(x, y, z);
                    std::array<float, 8> value{};
                    bool trusted = true, any_in = false, any_out = false;
                    for (int c = 0; c < 8; ++c) {
                        const glm::ivec3 local(x + (c & 1), y + ((c >> 1) & 1), z + ((c >> 2) & 1));
                        const SdfSample* corner =
                            local.x < kB && local.y < kB && local.z < kB
                                ? &block->samples[static_cast<std::size_t>((local.z * kB + local.y) * kB + local.x)]
                                : sdf.find(origin + local);
                        if (!corner || corner->count == 0) {
                            trusted = false;
                            continue;
                        }
                        if (!(corner->weight >= options.min_weight))
                            trusted = false;
                        value[static_cast<std::size_t>(c)] = corner->distance;
                        (corner->distance < 0.0f ? any_in : any_out) = true;
                    }
                    if (!(any_in && any_out))
                        continue;
                    if (!trusted) {
                        ++stats.cells_skipped;
                        continue;
                    }
                    ++stats.cells_meshed;
                    extractor.cube(base, value);
                }
    }
    if (report)
        *report = stats;
    return mesh;
}

} // namespace lumis
