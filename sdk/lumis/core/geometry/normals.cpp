// PCA: the normal is the eigenvector of the neighbourhood covariance with the smallest eigenvalue
// (cyclic Jacobi on the 3×3 matrix). Propagation follows Hoppe et al. 1992 (a Prim traversal that
// takes the most parallel neighbour first).
#include <lumis/core/geometry/normals.hpp>

#include <lumis/core/geometry/detail/point_hash_grid.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <utility>

namespace lumis {
namespace {

bool finite(const glm::dvec3& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

// Eigen-decomposition of a symmetric 3×3 matrix: values ascending, vectors as columns.
void symmetricEigen(double a[3][3], double values[3], glm::dvec3 vectors[3])
{
    double v[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (int sweep = 0; sweep < 32; ++sweep) {
        const double off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
        const double diag = a[0][0] * a[0][0] + a[1][1] * a[1][1] + a[2][2] * a[2][2];
        if (off <= 1e-30 * diag || off == 0.0)
            break;
        for (int p = 0; p < 2; ++p)
            for (int q = p + 1; q < 3; ++q) {
                if (a[p][q] == 0.0)
                    continue;
                const double theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                const double t = (theta >= 0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1.0));
                const double c = 1.0 / std::sqrt(t * t + 1.0), s = t * c;
                for (int r = 0; r < 3; ++r) { // A ← A·J
                    const double arp = a[r][p], arq = a[r][q];
                    a[r][p] = c * arp - s * arq;
                    a[r][q] = s * arp + c * arq;
                }
                for (int r = 0; r < 3; ++r) { // A ← Jᵀ·A
                    const double apr = a[p][r], aqr = a[q][r];
                    a[p][r] = c * apr - s * aqr;
                    a[q][r] = s * apr + c * aqr;
                }
                for (int r = 0; r < 3; ++r) {
                    const double vrp = v[r][p], vrq = v[r][q];
                    v[r][p] = c * vrp - s * vrq;
                    v[r][q] = s * vrp + c * vrq;
                }
            }
    }
    int order[3] = {0, 1, 2};
    std::sort(order, order + 3, [&](int x, int y) { return a[x][x] < a[y][y]; });
    for (int i = 0; i < 3; ++i) {
        values[i] = a[order[i]][order[i]];
        vectors[i] = glm::dvec3(v[0][order[i]], v[1][order[i]], v[2][order[i]]);
    }
}

void propagateOrientation(const std::vector<glm::dvec3>& points, std::vector<glm::dvec3>& normals,
                          const std::vector<std::vector<int>>& neighbours)
{
    const std::size_t n = points.size();
    // Symmetric adjacency: kNN is not symmetric, and a one-way edge is still a link.
    std::vector<std::vector<int>> adjacent(neighbours);
    for (std::size_t i = 0; i < n; ++i)
        for (int j : neighbours[i])
            adjacent[static_cast<std::size_t>(j)].push_back(static_cast<int>(i));

    glm::dvec3 centroid(0.0);
    std::size_t valid = 0;
    for (std::size_t i = 0; i < n; ++i)
        if (glm::dot(normals[i], normals[i]) > 0.0) {
            centroid += points[i];
            ++valid;
        }
    if (valid == 0)
        return;
    centroid /= static_cast<double>(valid);
    std::vector<int> order;
    order.reserve(valid);
    for (std::size_t i = 0; i < n; ++i)
        if (glm::dot(normals[i], normals[i]) > 0.0)
            order.push_back(static_cast<int>(i));
    auto dist2 = [&](int i) {
        const glm::dvec3 d = points[static_cast<std::size_t>(i)] - centroid;
        return glm::dot(d, d);
    };
    std::sort(order.begin(), order.end(), [&](int x, int y) { return dist2(x) > dist2(y); });

    std::vector<char> done(n, 0);
    std::vector<int> component;
    std::priority_queue<std::pair<double, std::pair<int, int>>> queue; // (|n_i·n_j|, (from, to))
    for (int seed : order) {
        const auto s = static_cast<std::size_t>(seed);
        if (done[s])
            continue;
        done[s] = 1;
        component.assign(1, seed);
        auto push = [&](std::size_t from) {
            for (int to : adjacent[from]) {
                const auto t = static_cast<std::size_t>(to);
                if (!done[t] && glm::dot(normals[t], normals[t]) > 0.0)
                    queue.push({std::abs(glm::dot(normals[from], normals[t])), {static_cast<int>(from), to}});
            }
        };
        push(s);
        while (!queue.empty()) {
            const auto [from, to] = queue.top().second;
            queue.pop();
            const auto t = static_cast<std::size_t>(to);
            if (done[t])
                continue;
            if (glm::dot(normals[static_cast<std::size_t>(from)], normals[t]) < 0.0)
                normals[t] = -normals[t];
            done[t] = 1;
            component.push_back(to);
            push(t);
        }
        // The part now agrees with itself; a vote of all its points (not the seed alone, which may
        // be an outlier) decides whether it faces away from the centroid.
        double vote = 0.0;
        for (int i : component) {
            const glm::dvec3 d = points[static_cast<std::size_t>(i)] - centroid;
            const double len = glm::length(d);
            if (len > 0.0)
                vote += glm::dot(normals[static_cast<std::size_t>(i)], d) / len;
        }
        if (vote < 0.0)
            for (int i : component)
                normals[static_cast<std::size_t>(i)] = -normals[static_cast<std::size_t>(i)];
    }
}

} // namespace

NormalEstimate estimateNormals(const PointCloud& cloud, const NormalOptions& options)
{
    const std::vector<glm::dvec3>& points = cloud.points;
    const std::size_t n = points.size();
    NormalEstimate result;
    result.normals.assign(n, glm::dvec3(0.0));
    result.curvature.assign(n, std::numeric_limits<double>::quiet_NaN());
    const int k = std::max(3, options.neighbours);
    const bool propagate = options.orientation == NormalOrientation::Propagate;
    std::vector<std::vector<int>> graph(n);
    std::vector<double> spacing(n, 0.0); // mean distance to the neighbours

    PointHashGrid grid(points);
    std::vector<std::pair<double, int>> found;
    for (std::size_t i = 0; i < n; ++i) {
        if (!finite(points[i]))
            continue;
        grid.nearest(points[i], k, found, options.max_shells);
        if (found.size() < 3)
            continue;
        glm::dvec3 mean(0.0);
        for (const auto& f : found)
            mean += points[static_cast<std::size_t>(f.second)];
        mean /= static_cast<double>(found.size());
        double c[3][3] = {};
        for (const auto& f : found) {
            const glm::dvec3 d = points[static_cast<std::size_t>(f.second)] - mean;
            for (int r = 0; r < 3; ++r)
                for (int q = 0; q < 3; ++q)
                    c[r][q] += d[r] * d[q];
        }
        const double trace = c[0][0] + c[1][1] + c[2][2];
        if (!(trace > 0.0) || !std::isfinite(trace))
            continue; // all neighbours at one place
        double values[3];
        glm::dvec3 vectors[3];
        symmetricEigen(c, values, vectors);
        glm::dvec3 normal = glm::normalize(vectors[0]);
        if (!finite(normal))
            continue;
        if (glm::dot(normal, cloud.sensor - points[i]) < 0.0)
            normal = -normal;
        result.normals[i] = normal;
        result.curvature[i] = std::max(0.0, values[0]) / trace;
        double sum = 0.0;
        for (const auto& f : found)
            if (f.second != static_cast<int>(i)) {
                graph[i].push_back(f.second);
                sum += std::sqrt(f.first);
            }
        spacing[i] = graph[i].empty() ? 0.0 : sum / static_cast<double>(graph[i].size());
    }
    if (options.outlier_ratio > 0.0) {
        std::vector<double> local;
        for (std::size_t i = 0; i < n; ++i)
            if (result.normals[i] != glm::dvec3(0.0))
                local.push_back(spacing[i]);
        std::nth_element(local.begin(), local.begin() + static_cast<long>(local.size() / 2), local.end());
        const double global = local.empty() ? 0.0 : local[local.size() / 2];
        std::vector<char> outlier(n, 0);
        for (std::size_t i = 0; i < n; ++i) {
            if (result.normals[i] == glm::dvec3(0.0))
                continue;
            local.clear();
            for (int j : graph[i])
                local.push_back(spacing[static_cast<std::size_t>(j)]);
            const auto mid = local.begin() + static_cast<long>(local.size() / 2);
            std::nth_element(local.begin(), mid, local.end());
            outlier[i] = spacing[i] > options.outlier_ratio * *mid || spacing[i] > 2.0 * options.outlier_ratio * global;
        }
        for (std::size_t i = 0; i < n; ++i)
            if (outlier[i]) {
                result.normals[i] = glm::dvec3(0.0);
                result.curvature[i] = std::numeric_limits<double>::quiet_NaN();
                ++result.outliers;
            }
    }
    if (propagate)
        propagateOrientation(points, result.normals, graph);
    for (const auto& nn : result.normals)
        if (nn == glm::dvec3(0.0))
            ++result.undefined;
    return result;
}

std::size_t computeNormals(PointCloud& cloud, const NormalOptions& options)
{
    NormalEstimate estimate = estimateNormals(cloud, options);
    cloud.normals = std::move(estimate.normals);
    return estimate.undefined;
}

} // namespace lumis
