// Point–mesh distances: Ericson's closest point per triangle, a median-split BVH (leaves of <= 4
// triangles, nearest child first, pruned by box distance), and angle-weighted pseudo-normals
// per face, edge and vertex for the sign.
#include <lumis/core/geometry/mesh_compare.hpp>

#include <lumis/core/error.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <random>
#include <string>
#include <unordered_map>
#include <utility>

namespace lumis {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool finite3(const glm::dvec3& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

// Closest point on segment ab, with the region it falls in (0: a, 1: b, 2: inside).
std::pair<glm::dvec3, int> closestOnSegment(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b)
{
    const glm::dvec3 ab = b - a;
    const double len2 = glm::dot(ab, ab);
    const double t = len2 > 0 ? glm::dot(p - a, ab) / len2 : 0.0;
    if (t <= 0)
        return {a, 0};
    if (t >= 1)
        return {b, 1};
    return {a + t * ab, 2};
}

void checkIndices(const Mesh& mesh, const char* where)
{
    const auto n = static_cast<long long>(mesh.vertices.size());
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
        for (int v : mesh.triangles[t])
            if (v < 0 || v >= n)
                throw Error(std::string(where) + ": triangle " + std::to_string(t) + " refers to vertex " + std::to_string(v) +
                            " of " + std::to_string(n));
}

} // namespace

TrianglePoint closestPointOnTriangle(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c)
{
    const glm::dvec3 ab = b - a, ac = c - a, ap = p - a;
    const double scale = std::max({glm::dot(ab, ab), glm::dot(ac, ac), glm::dot(c - b, c - b)});
    const glm::dvec3 n = glm::cross(ab, ac);
    if (!(glm::dot(n, n) > 1e-24 * scale * scale)) { // degenerate: the nearest of the three segments
        const std::pair<glm::dvec3, int> s[3] = {closestOnSegment(p, a, b), closestOnSegment(p, b, c), closestOnSegment(p, c, a)};
        int best = 0;
        for (int k = 1; k < 3; ++k)
            if (glm::distance(p, s[k].first) < glm::distance(p, s[best].first))
                best = k;
        static constexpr TriangleRegion edge[3] = {TriangleRegion::EdgeAB, TriangleRegion::EdgeBC, TriangleRegion::EdgeCA};
        static constexpr TriangleRegion from[3] = {TriangleRegion::VertexA, TriangleRegion::VertexB, TriangleRegion::VertexC};
        static constexpr TriangleRegion to[3] = {TriangleRegion::VertexB, TriangleRegion::VertexC, TriangleRegion::VertexA};
        const int r = s[best].second;
        return {s[best].first, r == 0 ? from[best] : r == 1 ? to[best] : edge[best]};
    }
    const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
    if (d1 <= 0 && d2 <= 0)
        return {a, TriangleRegion::VertexA};
    const glm::dvec3 bp = p - b;
    const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
    if (d3 >= 0 && d4 <= d3)
        return {b, TriangleRegion::VertexB};
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0)
        return {a + (d1 / (d1 - d3)) * ab, TriangleRegion::EdgeAB};
    const glm::dvec3 cp = p - c;
    const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
    if (d6 >= 0 && d5 <= d6)
        return {c, TriangleRegion::VertexC};
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0)
        return {a + (d2 / (d2 - d6)) * ac, TriangleRegion::EdgeCA};
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
        return {b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b), TriangleRegion::EdgeBC};
    const double denom = 1.0 / (va + vb + vc);
    return {a + ab * (vb * denom) + ac * (vc * denom), TriangleRegion::Face};
}

struct MeshDistance::Impl {
    struct Node {
        glm::dvec3 lo, hi;
        int first = 0, count = 0; // leaf: triangles [first, first + count); inner: count = 0
        int left = -1, right = -1;
    };
    std::vector<std::array<glm::dvec3, 3>> tris; // BVH order
    std::vector<int> original;                   // BVH order → mesh triangle index
    std::vector<glm::dvec3> face_normal;         // BVH order
    std::vector<std::array<int, 3>> edge_of;     // BVH order: edges ab, bc, ca → edge_normal
    std::vector<std::array<int, 3>> vertex_of;   // BVH order: mesh vertex indices
    std::vector<glm::dvec3> edge_normal, vertex_normal;
    std::vector<Node> nodes;

    int build(int first, int count, std::vector<glm::dvec3>& centroid)
    {
        Node node;
        node.lo = glm::dvec3(std::numeric_limits<double>::max());
        node.hi = -node.lo;
        glm::dvec3 clo = node.lo, chi = node.hi;
        for (int i = first; i < first + count; ++i) {
            for (const glm::dvec3& v : tris[static_cast<std::size_t>(i)]) {
                node.lo = glm::min(node.lo, v);
                node.hi = glm::max(node.hi, v);
            }
            clo = glm::min(clo, centroid[static_cast<std::size_t>(i)]);
            chi = glm::max(chi, centroid[static_cast<std::size_t>(i)]);
        }
        const int index = static_cast<int>(nodes.size());
        nodes.push_back(node);
        if (count <= 4) {
            nodes[static_cast<std::size_t>(index)].first = first;
            nodes[static_cast<std::size_t>(index)].count = count;
            return index;
        }
        const glm::dvec3 size = chi - clo;
        const int axis = size.x >= size.y && size.x >= size.z ? 0 : (size.y >= size.z ? 1 : 2);
        std::vector<int> order(static_cast<std::size_t>(count));
        std::iota(order.begin(), order.end(), first);
        const auto mid = order.begin() + count / 2;
        std::nth_element(order.begin(), mid, order.end(), [&](int x, int y) {
            return centroid[static_cast<std::size_t>(x)][axis] < centroid[static_cast<std::size_t>(y)][axis];
        });
        permute(order, first, centroid);
        const int left = build(first, count / 2, centroid);
        const int right = build(first + count / 2, count - count / 2, centroid);
        nodes[static_cast<std::size_t>(index)].left = left;
        nodes[static_cast<std::size_t>(index)].right = right;
        return index;
    }

    // Reorders the per-triangle arrays of [first, first + order.size()) into `order`.
    void permute(const std::vector<int>& order, int first, std::vector<glm::dvec3>& centroid)
    {
        const auto apply = [&](auto& v) {
            using T = typename std::decay_t<decltype(v)>::value_type;
            std::vector<T> tmp;
            tmp.reserve(order.size());
            for (int i : order)
                tmp.push_back(v[static_cast<std::size_t>(i)]);
            std::copy(tmp.begin(), tmp.end(), v.begin() + first);
        };
        apply(tris);
        apply(original);
        apply(face_normal);
        apply(edge_of);
        apply(vertex_of);
        apply(centroid);
    }

    static double boxDistance2(const Node& n, const glm::dvec3& p)
    {
        const glm::dvec3 d = glm::max(glm::max(n.lo - p, p - n.hi), glm::dvec3(0.0));
        return glm::dot(d, d);
    }
};

MeshDistance::MeshDistance(const Mesh& mesh) : impl_(std::make_unique<Impl>())
{
    checkIndices(mesh, "MeshDistance");
    Impl& m = *impl_;
    m.vertex_normal.assign(mesh.vertices.size(), glm::dvec3(0.0));
    std::unordered_map<std::uint64_t, int> edges;
    const auto edgeIndex = [&](int u, int v) {
        const auto key = (static_cast<std::uint64_t>(std::min(u, v)) << 32) | static_cast<std::uint32_t>(std::max(u, v));
        const auto [it, added] = edges.emplace(key, static_cast<int>(m.edge_normal.size()));
        if (added)
            m.edge_normal.emplace_back(0.0);
        return it->second;
    };
    std::vector<glm::dvec3> centroid;
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        const auto& idx = mesh.triangles[t];
        const glm::dvec3 a = mesh.vertices[static_cast<std::size_t>(idx[0])], b = mesh.vertices[static_cast<std::size_t>(idx[1])],
                         c = mesh.vertices[static_cast<std::size_t>(idx[2])];
        if (!finite3(a) || !finite3(b) || !finite3(c))
            continue;
        const glm::dvec3 n = glm::cross(b - a, c - a);
        const double scale = std::max({glm::dot(b - a, b - a), glm::dot(c - a, c - a), glm::dot(c - b, c - b)});
        if (!(glm::dot(n, n) > 1e-24 * scale * scale))
            continue; // zero area: its edges belong to its neighbours
        const glm::dvec3 fn = glm::normalize(n);
        const glm::dvec3 p[3] = {a, b, c};
        for (int k = 0; k < 3; ++k) {
            const glm::dvec3 e1 = glm::normalize(p[(k + 1) % 3] - p[k]), e2 = glm::normalize(p[(k + 2) % 3] - p[k]);
            const double angle = std::acos(std::clamp(glm::dot(e1, e2), -1.0, 1.0));
            m.vertex_normal[static_cast<std::size_t>(idx[static_cast<std::size_t>(k)])] += angle * fn;
        }
        std::array<int, 3> e{edgeIndex(idx[0], idx[1]), edgeIndex(idx[1], idx[2]), edgeIndex(idx[2], idx[0])};
        for (int k : e)
            m.edge_normal[static_cast<std::size_t>(k)] += fn;
        m.tris.push_back({a, b, c});
        m.original.push_back(static_cast<int>(t));
        m.face_normal.push_back(fn);
        m.edge_of.push_back(e);
        m.vertex_of.push_back(idx);
        centroid.push_back((a + b + c) / 3.0);
    }
    if (m.tris.empty())
        throw Error("MeshDistance: the mesh has no triangle with area (" + std::to_string(mesh.triangles.size()) + " triangles)");
    m.build(0, static_cast<int>(m.tris.size()), centroid);
}

MeshDistance::~MeshDistance() = default;
MeshDistance::MeshDistance(MeshDistance&&) noexcept = default;
MeshDistance& MeshDistance::operator=(MeshDistance&&) noexcept = default;

std::size_t MeshDistance::triangleCount() const { return impl_->tris.size(); }

MeshDistance::Hit MeshDistance::closest(const glm::dvec3& p) const
{
    Hit hit;
    if (!finite3(p)) {
        hit.distance = hit.signed_distance = kNaN;
        hit.point = glm::dvec3(kNaN);
        return hit;
    }
    const Impl& m = *impl_;
    double best = std::numeric_limits<double>::infinity();
    int best_tri = -1;
    TrianglePoint best_point;
    std::pair<int, double> stack[128];
    int top = 0;
    stack[top++] = {0, Impl::boxDistance2(m.nodes[0], p)};
    while (top > 0) {
        const auto [index, bound] = stack[--top];
        if (bound >= best)
            continue;
        const Impl::Node& node = m.nodes[static_cast<std::size_t>(index)];
        if (node.count > 0) {
            for (int i = node.first; i < node.first + node.count; ++i) {
                const auto& t = m.tris[static_cast<std::size_t>(i)];
                const TrianglePoint q = closestPointOnTriangle(p, t[0], t[1], t[2]);
                const glm::dvec3 d = p - q.point;
                const double d2 = glm::dot(d, d);
                if (d2 < best) {
                    best = d2;
                    best_tri = i;
                    best_point = q;
                }
            }
            continue;
        }
        const double dl = Impl::boxDistance2(m.nodes[static_cast<std::size_t>(node.left)], p);
        const double dr = Impl::boxDistance2(m.nodes[static_cast<std::size_t>(node.right)], p);
        // Push the farther child first so the nearer one is searched first (depth < 64 for any
        // median-split tree of < 2^60 triangles, two entries per level).
        if (dl < dr) {
            stack[top++] = {node.right, dr};
            stack[top++] = {node.left, dl};
        } else {
            stack[top++] = {node.left, dl};
            stack[top++] = {node.right, dr};
        }
    }
    const auto bi = static_cast<std::size_t>(best_tri);
    glm::dvec3 normal = m.face_normal[bi];
    switch (best_point.region) {
    case TriangleRegion::Face: break;
    case TriangleRegion::EdgeAB: normal = m.edge_normal[static_cast<std::size_t>(m.edge_of[bi][0])]; break;
    case TriangleRegion::EdgeBC: normal = m.edge_normal[static_cast<std::size_t>(m.edge_of[bi][1])]; break;
    case TriangleRegion::EdgeCA: normal = m.edge_normal[static_cast<std::size_t>(m.edge_of[bi][2])]; break;
    case TriangleRegion::VertexA: normal = m.vertex_normal[static_cast<std::size_t>(m.vertex_of[bi][0])]; break;
    case TriangleRegion::VertexB: normal = m.vertex_normal[static_cast<std::size_t>(m.vertex_of[bi][1])]; break;
    case TriangleRegion::VertexC: normal = m.vertex_normal[static_cast<std::size_t>(m.vertex_of[bi][2])]; break;
    }
    hit.distance = std::sqrt(best);
    hit.point = best_point.point;
    hit.triangle = m.original[bi];
    hit.signed_distance = glm::dot(p - best_point.point, normal) < 0 ? -hit.distance : hit.distance;
    return hit;
}

std::vector<double> signedDistances(const std::vector<glm::dvec3>& points, const MeshDistance& truth)
{
    std::vector<double> out(points.size());
    for (std::size_t i = 0; i < points.size(); ++i)
        out[i] = truth.closest(points[i]).signed_distance;
    return out;
}

DistanceStats summarize(const std::vector<double>& values)
{
    DistanceStats s;
    std::vector<double> v;
    v.reserve(values.size());
    for (double x : values) {
        if (std::isfinite(x))
            v.push_back(x);
        else
            ++s.nonfinite;
    }
    s.count = static_cast<long long>(v.size());
    if (v.empty())
        return s;
    const auto n = static_cast<double>(v.size());
    double sum = 0, sum2 = 0, sum_abs = 0;
    for (double x : v) {
        sum += x;
        sum2 += x * x;
        sum_abs += std::abs(x);
        s.max_abs = std::max(s.max_abs, std::abs(x));
    }
    s.mean = sum / n;
    s.rmse = std::sqrt(sum2 / n);
    s.mean_abs = sum_abs / n;
    double var = 0;
    for (double x : v)
        var += (x - s.mean) * (x - s.mean);
    s.stdev = std::sqrt(var / n);
    const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
    std::nth_element(v.begin(), mid, v.end());
    s.median = *mid;
    if (v.size() % 2 == 0)
        s.median = 0.5 * (s.median + *std::max_element(v.begin(), mid));
    return s;
}

PointCloud samplePointsOnMesh(const Mesh& mesh, std::size_t count, std::uint64_t seed)
{
    checkIndices(mesh, "samplePointsOnMesh");
    std::vector<double> cumulative;
    std::vector<int> triangle;
    double total = 0;
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        const auto& idx = mesh.triangles[t];
        const glm::dvec3 a = mesh.vertices[static_cast<std::size_t>(idx[0])];
        const double area = 0.5 * glm::length(glm::cross(mesh.vertices[static_cast<std::size_t>(idx[1])] - a,
                                                          mesh.vertices[static_cast<std::size_t>(idx[2])] - a));
        if (!(area > 0) || !std::isfinite(area))
            continue;
        total += area;
        cumulative.push_back(total);
        triangle.push_back(static_cast<int>(t));
    }
    if (!(total > 0))
        throw Error("samplePointsOnMesh: the mesh has no area (" + std::to_string(mesh.triangles.size()) + " triangles)");
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    PointCloud cloud;
    cloud.points.reserve(count);
    cloud.normals.reserve(count);
    for (std::size_t i = 0; i < count; ++i) {
        const double pick = uniform(rng) * total;
        const auto k = std::min(static_cast<std::size_t>(std::upper_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin()),
                                cumulative.size() - 1);
        const auto& idx = mesh.triangles[static_cast<std::size_t>(triangle[k])];
        const glm::dvec3 a = mesh.vertices[static_cast<std::size_t>(idx[0])], b = mesh.vertices[static_cast<std::size_t>(idx[1])],
                         c = mesh.vertices[static_cast<std::size_t>(idx[2])];
        const double r1 = std::sqrt(uniform(rng)), r2 = uniform(rng);
        cloud.points.push_back((1 - r1) * a + r1 * (1 - r2) * b + r1 * r2 * c);
        cloud.normals.push_back(glm::normalize(glm::cross(b - a, c - a)));
    }
    return cloud;
}

MeshComparison compareMeshes(const Mesh& reconstruction, const Mesh& truth, const MeshCompareOptions& options)
{
    // Which mesh is unusable (no triangle with area, bad indices) is part of the error.
    const auto distanceTo = [](const Mesh& mesh, const std::string& name) {
        try {
            return MeshDistance(mesh);
        } catch (const Error& e) {
            throw Error(name + ": " + e.what());
        }
    };
    const MeshDistance to_truth = distanceTo(truth, options.truth_name);
    const MeshDistance to_recon = distanceTo(reconstruction, options.reconstruction_name);
    const auto points = [&](const Mesh& mesh, std::uint64_t seed) {
        return options.samples == 0 ? mesh.vertices : samplePointsOnMesh(mesh, options.samples, seed).points;
    };
    const std::vector<glm::dvec3> recon_points = points(reconstruction, options.seed);
    const std::vector<glm::dvec3> truth_points = points(truth, options.seed + 1);
    MeshComparison out;
    const double total = static_cast<double>(recon_points.size() + truth_points.size()) + 1.0;
    const auto report = [&](std::size_t done) {
        if (options.progress && done % 4096 == 0)
            options.progress(static_cast<double>(done) / total);
    };
    std::vector<double> signed_d(recon_points.size());
    for (std::size_t i = 0; i < recon_points.size(); ++i) {
        report(i);
        signed_d[i] = to_truth.closest(recon_points[i]).signed_distance;
    }
    out.signed_to_truth = summarize(signed_d);
    out.recon_to_truth_mean = out.signed_to_truth.mean_abs;
    out.recon_to_truth_max = out.signed_to_truth.max_abs;
    std::vector<double> back(truth_points.size());
    for (std::size_t i = 0; i < truth_points.size(); ++i) {
        report(recon_points.size() + i);
        back[i] = to_recon.closest(truth_points[i]).distance;
    }
    if (options.progress)
        options.progress(1.0);
    const DistanceStats back_stats = summarize(back);
    out.truth_to_recon_mean = back_stats.mean_abs;
    out.truth_to_recon_max = back_stats.max_abs;
    out.chamfer = 0.5 * (out.recon_to_truth_mean + out.truth_to_recon_mean);
    out.hausdorff = std::max(out.recon_to_truth_max, out.truth_to_recon_max);
    return out;
}

} // namespace lumis
