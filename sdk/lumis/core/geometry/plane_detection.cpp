// Sequential RANSAC plane detection. Per plane: 3-point hypotheses scored on a random subset,
// adaptive iteration count N = log(1 − confidence) / log(1 − w³) from the best inlier ratio w,
// inliers over all remaining points, PCA refit (smallest eigenvector of the covariance),
// optional re-selection and refit, then the largest connected cluster (flood fill over a grid in
// the plane) so separate surfaces at one height stay separate planes. Its points are removed and
// the search repeats.
#include <lumis/core/geometry/plane_detection.hpp>

#include <lumis/core/error.hpp>
#include <lumis/core/geometry/coordinate_limits.hpp>

#include <glm/geometric.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <random>
#include <unordered_map>

namespace lumis {
namespace {

struct Model {
    glm::dvec3 n;
    double d;
};

struct Stats {
    glm::dvec3 mean{0.0};
    glm::dmat3 cov{0.0};
};

Stats statistics(const std::vector<glm::dvec3>& pts, const std::vector<int>& idx)
{
    Stats s;
    if (idx.empty()) return s;
    for (const int i : idx) s.mean += pts[static_cast<std::size_t>(i)];
    s.mean /= static_cast<double>(idx.size());
    for (const int i : idx) {
        const glm::dvec3 q = pts[static_cast<std::size_t>(i)] - s.mean;
        for (int c = 0; c < 3; ++c)
            for (int r = 0; r < 3; ++r) s.cov[c][r] += q[c] * q[r];
    }
    s.cov /= static_cast<double>(idx.size());
    return s;
}

// Eigen-decomposition of a symmetric 3×3: values descending, vectors[k] the k-th eigenvector.
void eigenSym(const glm::dmat3& m, glm::dvec3& values, glm::dvec3 vectors[3])
{
    cv::Matx33d a;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) a(r, c) = m[c][r];
    cv::Matx31d w;
    cv::Matx33d v;
    cv::eigen(a, w, v);
    for (int k = 0; k < 3; ++k) {
        values[k] = w(k, 0);
        vectors[k] = glm::dvec3(v(k, 0), v(k, 1), v(k, 2));
    }
}

std::vector<int> inliersOf(const std::vector<glm::dvec3>& pts, const std::vector<int>& candidates, const Model& m,
                           double threshold)
{
    std::vector<int> out;
    for (const int i : candidates)
        if (std::abs(glm::dot(m.n, pts[static_cast<std::size_t>(i)]) - m.d) <= threshold) out.push_back(i);
    return out;
}

std::optional<Model> ransac(const std::vector<glm::dvec3>& pts, const std::vector<int>& remaining,
                            const PlaneDetectionOptions& o, std::mt19937_64& rng)
{
    std::vector<int> scored = remaining;
    const std::size_t limit = o.max_scored_points > 0 ? static_cast<std::size_t>(o.max_scored_points) : scored.size();
    if (scored.size() > limit) { // partial Fisher–Yates: a uniform subset of `limit` points
        for (std::size_t i = 0; i < limit; ++i) {
            std::uniform_int_distribution<std::size_t> pick(i, scored.size() - 1);
            std::swap(scored[i], scored[pick(rng)]);
        }
        scored.resize(limit);
    }
    std::uniform_int_distribution<std::size_t> pick(0, scored.size() - 1);
    std::optional<Model> best;
    std::size_t best_count = 0;
    long long needed = o.max_iterations;
    const long long max_attempts = 10LL * o.max_iterations; // degenerate samples do not count as iterations
    long long iterations = 0;
    for (long long attempt = 0; attempt < max_attempts && iterations < needed; ++attempt) {
        const glm::dvec3& a = pts[static_cast<std::size_t>(scored[pick(rng)])];
        const glm::dvec3& b = pts[static_cast<std::size_t>(scored[pick(rng)])];
        const glm::dvec3& c = pts[static_cast<std::size_t>(scored[pick(rng)])];
        const glm::dvec3 e1 = b - a, e2 = c - a;
        const glm::dvec3 cr = glm::cross(e1, e2);
        const double len = glm::length(cr);
        // Collinear or repeated samples: the normal would be noise.
        if (!(len > 1e-9 * glm::length(e1) * glm::length(e2)) || !(len > 1e-18)) continue;
        ++iterations;
        const Model m{cr / len, glm::dot(cr / len, a)};
        std::size_t count = 0;
        for (const int i : scored)
            if (std::abs(glm::dot(m.n, pts[static_cast<std::size_t>(i)]) - m.d) <= o.distance_threshold) ++count;
        if (count > best_count) {
            best_count = count;
            best = m;
            const double w = static_cast<double>(count) / static_cast<double>(scored.size());
            const double fail = 1.0 - w * w * w;
            if (fail <= 0.0) needed = iterations;
            else needed = std::min<long long>(o.max_iterations,
                                              static_cast<long long>(std::ceil(std::log(1.0 - o.confidence) / std::log(fail))));
        }
    }
    return best;
}

// The largest 8-connected cluster of `idx` on a grid in the plane, and which of its points may
// shape the hull. The cell grows with the point spacing so a sparsely sampled surface stays one
// cluster. `stray` marks points alone in their cell on a thin neighbourhood: band outliers
// beside the surface, kept in the statistics (negligible there) but not in the hull.
std::vector<int> largestCluster(const std::vector<glm::dvec3>& pts, const std::vector<int>& idx, const Model& m,
                                double min_cell, double max_cell, std::vector<char>& stray)
{
    stray.assign(idx.size(), 0);
    if (idx.size() < 2) return idx;
    const glm::dvec3 helper = std::abs(m.n.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
    const glm::dvec3 u = glm::normalize(glm::cross(m.n, helper)), v = glm::cross(m.n, u);
    std::vector<glm::dvec2> q(idx.size());
    glm::dvec2 lo(1e300);
    for (std::size_t k = 0; k < idx.size(); ++k) {
        const glm::dvec3& p = pts[static_cast<std::size_t>(idx[k])];
        q[k] = {glm::dot(p, u), glm::dot(p, v)};
        lo = glm::min(lo, q[k]);
    }
    auto key = [](long long x, long long y) { return (x << 32) ^ (y & 0xffffffffLL); };
    std::unordered_map<long long, int> cell_of; // grid key → cell number
    std::vector<std::pair<long long, long long>> cells;
    std::vector<int> point_cell(idx.size());
    std::vector<int> cell_count;
    auto bin = [&](double cell) {
        cell_of.clear(), cells.clear(), cell_count.clear();
        for (std::size_t k = 0; k < idx.size(); ++k) {
            // Clamped: a tiny cluster_cell must not overflow the cast (far cells merely merge).
            const long long cx = static_cast<long long>(std::clamp(std::floor((q[k].x - lo.x) / cell), 0.0, 1e15));
            const long long cy = static_cast<long long>(std::clamp(std::floor((q[k].y - lo.y) / cell), 0.0, 1e15));
            const auto [it, added] = cell_of.emplace(key(cx, cy), static_cast<int>(cells.size()));
            if (added) cells.emplace_back(cx, cy), cell_count.push_back(0);
            point_cell[k] = it->second;
            ++cell_count[static_cast<std::size_t>(it->second)];
        }
    };
    // Cell ≈ twice the point spacing, the spacing estimated from the occupied area (a few
    // fixed-point steps: at too fine a cell the occupied area is underestimated).
    double cell = min_cell;
    for (int step = 0; step < 4; ++step) {
        bin(cell);
        const double occupied = static_cast<double>(cells.size()) * cell * cell;
        cell = std::clamp(2.0 * std::sqrt(occupied / static_cast<double>(idx.size())), min_cell, max_cell);
    }
    bin(cell);
    std::vector<int> label(cells.size(), -1);
    int best_label = -1, labels = 0;
    long long best_size = -1;
    std::vector<int> stack;
    for (std::size_t s = 0; s < cells.size(); ++s) {
        if (label[s] >= 0) continue;
        long long size = 0;
        label[s] = labels;
        stack.assign(1, static_cast<int>(s));
        while (!stack.empty()) {
            const int c = stack.back();
            stack.pop_back();
            size += cell_count[static_cast<std::size_t>(c)];
            const auto [cx, cy] = cells[static_cast<std::size_t>(c)];
            for (long long dx = -1; dx <= 1; ++dx)
                for (long long dy = -1; dy <= 1; ++dy) {
                    const auto it = cell_of.find(key(cx + dx, cy + dy));
                    if (it != cell_of.end() && label[static_cast<std::size_t>(it->second)] < 0) {
                        label[static_cast<std::size_t>(it->second)] = labels;
                        stack.push_back(it->second);
                    }
                }
        }
        if (size > best_size) best_size = size, best_label = labels;
        ++labels;
    }
    const double per_cell = static_cast<double>(idx.size()) / static_cast<double>(cells.size());
    auto block = [&](std::size_t c) { // points in the 3 × 3 cells around c
        long long sum = 0;
        for (long long dx = -1; dx <= 1; ++dx)
            for (long long dy = -1; dy <= 1; ++dy) {
                const auto it = cell_of.find(key(cells[c].first + dx, cells[c].second + dy));
                if (it != cell_of.end()) sum += cell_count[static_cast<std::size_t>(it->second)];
            }
        return static_cast<double>(sum);
    };
    std::vector<int> out;
    std::vector<char> out_stray;
    for (std::size_t k = 0; k < idx.size(); ++k) {
        const std::size_t c = static_cast<std::size_t>(point_cell[k]);
        if (label[c] != best_label) continue;
        out.push_back(idx[k]);
        out_stray.push_back(per_cell >= 3.0 && cell_count[c] == 1 && block(c) < 3.0 * per_cell ? 1 : 0);
    }
    stray = std::move(out_stray);
    return out;
}

Model modelOf(const Stats& s)
{
    glm::dvec3 values, vectors[3];
    eigenSym(s.cov, values, vectors);
    const glm::dvec3 n = glm::normalize(vectors[2]);
    return {n, glm::dot(n, s.mean)};
}

void validate(const PlaneDetectionOptions& o)
{
    auto bad = [](const std::string& what) { return Error("PlaneDetectionOptions: " + what); };
    if (!(o.distance_threshold > 0.0) || !std::isfinite(o.distance_threshold))
        throw bad("distance_threshold must be a positive number of metres");
    if (o.max_planes < 0) throw bad("max_planes must not be negative");
    if (o.min_inliers < 3) throw bad("min_inliers must be at least 3");
    if (!(o.confidence > 0.0 && o.confidence < 1.0)) throw bad("confidence must lie in (0, 1)");
    if (o.max_iterations < 1) throw bad("max_iterations must be at least 1");
    if (o.max_scored_points < 0) throw bad("max_scored_points must not be negative");
    if (!(o.cluster_cell > 0.0) || !std::isfinite(o.cluster_cell)) throw bad("cluster_cell must be positive");
    if (!(o.cluster_max_cell >= o.cluster_cell) || !std::isfinite(o.cluster_max_cell))
        throw bad("cluster_max_cell must be at least cluster_cell");
    if (!(o.min_density_ratio >= 0.0 && o.min_density_ratio < 1.0)) throw bad("min_density_ratio must lie in [0, 1)");
    if (!(o.angle_tolerance_deg >= 0.0 && o.angle_tolerance_deg <= 90.0))
        throw bad("angle_tolerance_deg must lie in [0, 90]");
}

double signedArea(const std::vector<glm::dvec2>& poly)
{
    double a = 0.0;
    for (std::size_t i = 0; i < poly.size(); ++i) {
        const glm::dvec2& p = poly[i];
        const glm::dvec2& q = poly[(i + 1) % poly.size()];
        a += p.x * q.y - q.x * p.y;
    }
    return 0.5 * a;
}

} // namespace

PlaneType classifyPlane(const glm::dvec3& normal, double angle_tolerance_deg)
{
    const double tol = angle_tolerance_deg * std::numbers::pi / 180.0;
    const double z = std::clamp(normal.z / std::max(glm::length(normal), 1e-300), -1.0, 1.0);
    if (std::acos(z) <= tol) return PlaneType::HorizontalUp;
    if (std::acos(-z) <= tol) return PlaneType::HorizontalDown;
    if (std::abs(std::asin(z)) <= tol) return PlaneType::Vertical;
    return PlaneType::Other;
}

namespace {

// A Plane through `mean` with the covariance's normal, or with `fixed` (the RANSAC plane).
Plane buildPlane(const std::optional<Model>& fixed, const glm::dvec3& mean, const glm::dmat3& covariance, int inliers,
                 const glm::dvec3& facing, const std::vector<glm::dvec3>& points, double angle_tolerance_deg)
{
    glm::dvec3 values, vectors[3];
    eigenSym(covariance, values, vectors);
    glm::dvec3 n = fixed ? fixed->n : glm::normalize(vectors[2]);
    double offset = fixed ? fixed->d : glm::dot(n, mean);
    if (glm::dot(n, facing) < 0.0) n = -n, offset = -offset;
    Plane plane;
    plane.normal = n;
    plane.offset = offset;
    plane.inliers = inliers;
    plane.rms_distance = std::sqrt(std::max(values[2], 0.0));
    plane.inlier_mean = mean;
    plane.inlier_covariance = covariance;
    plane.type = classifyPlane(n, angle_tolerance_deg);

    // A right-handed basis (u, v, n) about the mean; hull and minimum-area rectangle in it.
    const glm::dvec3 helper = std::abs(n.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
    const glm::dvec3 u = glm::normalize(glm::cross(n, helper)), v = glm::cross(n, u);
    std::vector<cv::Point2f> flat;
    flat.reserve(points.size());
    for (const glm::dvec3& p : points) {
        const glm::dvec3 q = p - mean;
        flat.emplace_back(static_cast<float>(glm::dot(q, u)), static_cast<float>(glm::dot(q, v)));
    }
    glm::dvec2 axis(1.0, 0.0), c2(0.0);
    std::vector<cv::Point2f> hull;
    if (!flat.empty()) {
        cv::convexHull(flat, hull, false, true);
        const cv::RotatedRect rect = cv::minAreaRect(hull);
        cv::Point2f corner[4];
        rect.points(corner);
        const glm::dvec2 e0(corner[1].x - corner[0].x, corner[1].y - corner[0].y);
        const glm::dvec2 e1(corner[2].x - corner[1].x, corner[2].y - corner[1].y);
        const glm::dvec2 longer = glm::length(e0) >= glm::length(e1) ? e0 : e1;
        if (glm::length(longer) > 0.0) axis = glm::normalize(longer);
        plane.extent = {std::max(glm::length(e0), glm::length(e1)), std::min(glm::length(e0), glm::length(e1))};
        c2 = {rect.center.x, rect.center.y};
    }
    const glm::dvec2 perp(-axis.y, axis.x); // keeps X × Y = normal
    const glm::dvec3 x = axis.x * u + axis.y * v, y = glm::cross(n, x);
    plane.orientation = glm::dmat3(x, y, n);
    plane.centre = mean - (glm::dot(n, mean) - offset) * n + c2.x * u + c2.y * v;
    for (const cv::Point2f& h : hull) {
        const glm::dvec2 d = glm::dvec2(h.x, h.y) - c2;
        plane.polygon.emplace_back(glm::dot(d, axis), glm::dot(d, perp));
    }
    if (signedArea(plane.polygon) < 0.0) std::reverse(plane.polygon.begin(), plane.polygon.end());
    for (const glm::dvec2& p : plane.polygon) plane.polygon_world.push_back(plane.centre + p.x * x + p.y * y);
    return plane;
}

} // namespace

namespace {

// The same plane seen from the other side: X stays, Y and Z turn, the polygon is mirrored (and
// reversed, so it stays counter-clockwise).
void flipPlane(Plane& p, double angle_tolerance_deg)
{
    p.normal = -p.normal;
    p.offset = -p.offset;
    p.orientation = glm::dmat3(p.orientation[0], -p.orientation[1], -p.orientation[2]);
    for (glm::dvec2& v : p.polygon) v.y = -v.y;
    std::reverse(p.polygon.begin(), p.polygon.end());
    std::reverse(p.polygon_world.begin(), p.polygon_world.end());
    p.type = classifyPlane(p.normal, angle_tolerance_deg);
}

double heightOf(const Plane& p) { return p.centre.z; }

void assignRoles(std::vector<Plane>& planes, const PointCloud& cloud, const std::vector<int>& usable,
                 const PlaneDetectionOptions& options)
{
    std::vector<Plane*> horizontal;
    double largest = 0.0;
    for (Plane& p : planes) {
        p.role = p.type == PlaneType::Vertical ? PlaneRole::Wall : PlaneRole::Other;
        if (p.type == PlaneType::HorizontalUp || p.type == PlaneType::HorizontalDown) {
            horizontal.push_back(&p);
            largest = std::max(largest, p.extent.x * p.extent.y);
        }
    }
    // The floor: the lowest large horizontal plane; with a sensor, one seen from above.
    Plane* floor = nullptr;
    for (Plane* p : horizontal)
        if (p->extent.x * p->extent.y >= kLargePlaneFraction * largest &&
            (!cloud.sensor_known || p->type == PlaneType::HorizontalUp) && (!floor || heightOf(*p) < heightOf(*floor)))
            floor = p;
    if (!floor) { // seen from below only: ceilings (or undersides)
        for (Plane* p : horizontal) p->role = PlaneRole::Ceiling;
        return;
    }
    floor->role = PlaneRole::Floor;
    const double floor_area = floor->extent.x * floor->extent.y;
    const double floor_z = heightOf(*floor);
    // Without a sensor, the ceiling candidate is the highest horizontal plane.
    Plane* highest = nullptr;
    for (Plane* p : horizontal)
        if (p != floor && (!highest || heightOf(*p) > heightOf(*highest))) highest = p;
    for (Plane* p : horizontal) {
        if (p == floor) continue;
        const double above = heightOf(*p) - floor_z;
        if (above <= options.distance_threshold) continue; // level with or below the floor: Other
        if (cloud.sensor_known) {
            p->role = p->type == PlaneType::HorizontalDown && above >= kMinCeilingHeight ? PlaneRole::Ceiling : PlaneRole::Table;
            continue;
        }
        bool ceiling = p == highest && above >= kMinCeilingHeight && p->extent.x * p->extent.y >= kLargePlaneFraction * floor_area;
        if (ceiling) { // at the top of the cloud: at most 1 % of the points above it
            const double top = heightOf(*p) + 2.0 * options.distance_threshold;
            std::size_t over = 0;
            for (const int i : usable) over += cloud.points[static_cast<std::size_t>(i)].z > top ? 1 : 0;
            ceiling = static_cast<double>(over) <= 0.01 * static_cast<double>(usable.size());
        }
        p->role = ceiling ? PlaneRole::Ceiling : PlaneRole::Table;
        if (ceiling && p->type == PlaneType::HorizontalUp) flipPlane(*p, options.angle_tolerance_deg);
    }
}

} // namespace

Plane planeFromStatistics(const glm::dvec3& mean, const glm::dmat3& covariance, int inliers, const glm::dvec3& facing,
                          const std::vector<glm::dvec3>& points, double angle_tolerance_deg)
{
    return buildPlane(std::nullopt, mean, covariance, inliers, facing, points, angle_tolerance_deg);
}

std::vector<Plane> detectPlanes(const PointCloud& cloud, const PlaneDetectionOptions& options)
{
    validate(options);
    const std::vector<glm::dvec3>& pts = cloud.points;
    std::vector<int> remaining;
    glm::dvec3 centroid(0.0);
    for (std::size_t i = 0; i < pts.size(); ++i)
        if (usablePoint(pts[i])) {
            remaining.push_back(static_cast<int>(i));
            centroid += pts[i];
        }
    if (!remaining.empty()) centroid /= static_cast<double>(remaining.size());
    const std::vector<int> remaining_all = remaining;
    std::mt19937_64 rng(options.seed);
    std::vector<Plane> planes;
    std::vector<char> taken(pts.size(), 0);
    int failures = 0;
    double reference_density = 0.0;
    const std::size_t min_points = static_cast<std::size_t>(options.min_inliers);
    while (static_cast<int>(planes.size()) < options.max_planes && remaining.size() >= min_points && failures < 3) {
        const std::optional<Model> hypothesis = ransac(pts, remaining, options, rng);
        if (!hypothesis) break;
        Model model = *hypothesis;
        std::vector<int> inl = inliersOf(pts, remaining, model, options.distance_threshold);
        if (options.refit && inl.size() >= 3) {
            model = modelOf(statistics(pts, inl));
            if (options.reselect_after_refit) {
                inl = inliersOf(pts, remaining, model, options.distance_threshold);
                if (inl.size() >= 3) model = modelOf(statistics(pts, inl));
            }
        }
        std::vector<char> stray(inl.size(), 0);
        if (options.keep_largest_cluster) inl = largestCluster(pts, inl, model, options.cluster_cell, options.cluster_max_cell, stray);
        const Stats s = statistics(pts, inl);
        glm::dvec3 values, vectors[3];
        eigenSym(s.cov, values, vectors);
        // Too few points, or a line rather than a surface (its in-plane spread is within the noise).
        const bool surface = std::sqrt(std::max(values[1], 0.0)) > options.distance_threshold;
        if (inl.size() < min_points || !surface) {
            ++failures;
            for (const int i : inl) taken[static_cast<std::size_t>(i)] = 1;
        } else {
            failures = 0;
            // Face the sensor; when it lies on the plane, the cloud's centroid; else up. Without a
            // sensor, horizontal planes face up (assignRoles turns the ceiling down).
            const Model fitted = options.refit ? modelOf(s) : model;
            glm::dvec3 facing(0.0, 0.0, 1.0);
            const bool horizontal = classifyPlane(fitted.n, options.angle_tolerance_deg) == PlaneType::HorizontalUp ||
                                    classifyPlane(fitted.n, options.angle_tolerance_deg) == PlaneType::HorizontalDown;
            if (!cloud.sensor_known && horizontal)
                facing = glm::dvec3(0.0, 0.0, 1.0);
            else if (cloud.sensor_known && std::abs(glm::dot(fitted.n, cloud.sensor) - fitted.d) > options.distance_threshold)
                facing = cloud.sensor - s.mean;
            else if (std::abs(glm::dot(fitted.n, centroid) - fitted.d) > options.distance_threshold)
                facing = centroid - s.mean;
            if (std::abs(glm::dot(fitted.n, facing)) < 1e-12) facing = glm::dvec3(0.0, 0.0, 1.0);
            std::vector<glm::dvec3> on_plane;
            on_plane.reserve(inl.size());
            for (std::size_t k = 0; k < inl.size(); ++k) {
                const glm::dvec3& p = pts[static_cast<std::size_t>(inl[k])];
                if (!stray[k]) on_plane.push_back(p - (glm::dot(fitted.n, p) - fitted.d) * fitted.n);
                taken[static_cast<std::size_t>(inl[k])] = 1;
            }
            Plane plane = buildPlane(options.refit ? std::optional<Model>() : model, s.mean, s.cov,
                                     static_cast<int>(inl.size()), facing, on_plane, options.angle_tolerance_deg);
            const double density = plane.inliers / std::max(signedArea(plane.polygon), 1e-12);
            if (planes.empty()) reference_density = density;
            if (density < options.min_density_ratio * reference_density) ++failures;
            else planes.push_back(std::move(plane));
        }
        std::erase_if(remaining, [&](int i) { return taken[static_cast<std::size_t>(i)] != 0; });
    }
    std::stable_sort(planes.begin(), planes.end(), [](const Plane& a, const Plane& b) { return a.inliers > b.inliers; });
    assignRoles(planes, cloud, remaining_all, options);
    return planes;
}

} // namespace lumis
