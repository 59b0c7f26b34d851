// Guarded cv::Subdiv2D: filter (non-finite, duplicates on a hash grid), refuse too few and
// collinear sets, centre the points and insert them in a rect 1000 × their extent (so the virtual
// outer vertices are far), walk the quad-edge faces ourselves and keep
// those whose three vertices are inserted points (ids >= 4; 0 is a dummy, 1–3 the virtual outer
// triangle). Subdiv2D stores float points but decides orientation exactly on them, so the
// guards work on what it will see.
#include <lumis/core/geometry/delaunay.hpp>

#include <lumis/core/error.hpp>

#include <glm/geometric.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <set>
#include <string>
#include <unordered_map>

namespace lumis {
namespace {

bool finite2(const glm::dvec2& p) { return std::isfinite(p.x) && std::isfinite(p.y); }

double cross2(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c)
{
    return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

// Keeps the first of points closer than `tolerance`, or equal once rounded to float (what
// Subdiv2D stores). Returns the kept indices.
std::vector<int> deduplicate(const std::vector<glm::dvec2>& points, const std::vector<int>& candidates,
                             double tolerance, int& duplicates)
{
    glm::dvec2 lo(points[static_cast<std::size_t>(candidates[0])]), hi(lo);
    for (int i : candidates) {
        lo = glm::min(lo, points[static_cast<std::size_t>(i)]);
        hi = glm::max(hi, points[static_cast<std::size_t>(i)]);
    }
    const double extent = std::max(hi.x - lo.x, hi.y - lo.y);
    const double cell = std::max({tolerance, extent * 1e-12, 1e-300});
    const auto key = [](std::int64_t x, std::int64_t y) { return (static_cast<std::uint64_t>(x) << 32) ^ static_cast<std::uint64_t>(y); };
    std::unordered_map<std::uint64_t, std::vector<int>> grid;
    std::unordered_map<std::uint64_t, int> as_float;
    std::vector<int> kept;
    for (int i : candidates) {
        const glm::dvec2& p = points[static_cast<std::size_t>(i)];
        const cv::Point2f f(static_cast<float>(p.x), static_cast<float>(p.y));
        std::uint32_t bx = 0, by = 0;
        std::memcpy(&bx, &f.x, sizeof bx);
        std::memcpy(&by, &f.y, sizeof by);
        const std::uint64_t fkey = (static_cast<std::uint64_t>(bx) << 32) | by;
        const auto gx = static_cast<std::int64_t>(std::floor((p.x - lo.x) / cell));
        const auto gy = static_cast<std::int64_t>(std::floor((p.y - lo.y) / cell));
        bool duplicate = as_float.count(fkey) > 0;
        for (std::int64_t dx = -1; dx <= 1 && !duplicate; ++dx)
            for (std::int64_t dy = -1; dy <= 1 && !duplicate; ++dy) {
                const auto it = grid.find(key(gx + dx, gy + dy));
                if (it == grid.end())
                    continue;
                for (int j : it->second)
                    if (glm::distance(p, points[static_cast<std::size_t>(j)]) < tolerance) {
                        duplicate = true;
                        break;
                    }
            }
        if (duplicate) {
            ++duplicates;
            continue;
        }
        grid[key(gx, gy)].push_back(i);
        as_float.emplace(fkey, i);
        kept.push_back(i);
    }
    return kept;
}

// Principal-line test: fills collinearity and max_line_distance_px; true when all points are
// within the tolerance (plus float rounding of the coordinates) of one line.
bool collinear(const std::vector<glm::dvec2>& points, const std::vector<int>& kept, double tolerance,
               DelaunayReport& report)
{
    glm::dvec2 mean(0.0);
    double max_abs = 0.0;
    for (int i : kept) {
        mean += points[static_cast<std::size_t>(i)];
        max_abs = std::max({max_abs, std::abs(points[static_cast<std::size_t>(i)].x), std::abs(points[static_cast<std::size_t>(i)].y)});
    }
    mean /= static_cast<double>(kept.size());
    double sxx = 0, sxy = 0, syy = 0;
    for (int i : kept) {
        const glm::dvec2 d = points[static_cast<std::size_t>(i)] - mean;
        sxx += d.x * d.x;
        sxy += d.x * d.y;
        syy += d.y * d.y;
    }
    const double half_trace = 0.5 * (sxx + syy);
    const double root = std::sqrt(0.25 * (sxx - syy) * (sxx - syy) + sxy * sxy);
    const double large = half_trace + root, small = std::max(0.0, half_trace - root);
    report.collinearity = large > 0 ? std::sqrt(small / large) : 0.0;
    glm::dvec2 axis = std::abs(sxy) > 0 ? glm::dvec2(large - syy, sxy) : (sxx >= syy ? glm::dvec2(1, 0) : glm::dvec2(0, 1));
    axis = glm::normalize(axis);
    const glm::dvec2 normal(-axis.y, axis.x);
    double max_distance = 0.0;
    for (int i : kept)
        max_distance = std::max(max_distance, std::abs(glm::dot(points[static_cast<std::size_t>(i)] - mean, normal)));
    report.max_line_distance_px = max_distance;
    return max_distance <= tolerance + 1e-6 * max_abs;
}

std::vector<std::array<int, 3>> triangulateKept(const std::vector<glm::dvec2>& input, const std::vector<int>& candidates,
                                                const DelaunayOptions& options, DelaunayReport& report)
{
    std::vector<std::array<int, 3>> triangles;
    if (candidates.size() < 3) {
        report.status = DelaunayStatus::TooFewPoints;
        report.message = "fewer than 3 usable points (" + std::to_string(candidates.size()) + ")";
        return triangles;
    }
    // Centred on the bounding box: Subdiv2D's float storage and its in-circle test (absolute
    // coordinates) are most precise around the origin.
    glm::dvec2 lo(input[static_cast<std::size_t>(candidates[0])]), hi(lo);
    for (int i : candidates) {
        lo = glm::min(lo, input[static_cast<std::size_t>(i)]);
        hi = glm::max(hi, input[static_cast<std::size_t>(i)]);
    }
    const glm::dvec2 centre = 0.5 * (lo + hi);
    const double extent = std::max(hi.x - lo.x, hi.y - lo.y);
    if (!(extent < 1e8)) {
        report.status = DelaunayStatus::Failed;
        report.message = "points spread over more than 1e8 px cannot be triangulated by cv::Subdiv2D";
        return triangles;
    }
    std::vector<glm::dvec2> points(input.size(), glm::dvec2(0.0));
    for (int i : candidates)
        points[static_cast<std::size_t>(i)] = input[static_cast<std::size_t>(i)] - centre;
    const std::vector<int> kept = deduplicate(points, candidates, options.duplicate_tolerance_px, report.duplicates);
    report.used = static_cast<int>(kept.size());
    if (kept.size() < 3) {
        report.status = DelaunayStatus::TooFewPoints;
        report.message = "fewer than 3 distinct points (" + std::to_string(kept.size()) + ")";
        return triangles;
    }
    if (collinear(points, kept, options.collinear_tolerance_px, report)) {
        report.status = DelaunayStatus::Collinear;
        report.message = "all points lie within " + std::to_string(report.max_line_distance_px) + " px of one line";
        return triangles;
    }

    // Subdiv2D's outer virtual triangle sits 3 × the rect size away, and hull triangles whose
    // circumcircle reaches it are lost: a rect 1000 × the extent keeps all but the flattest.
    const double half = std::min(1000.0 * extent + 2.0, 3e8);
    const double sliver_height = 1e-6 * std::max(0.5 * extent, 1.0);
    try {
        const int h = static_cast<int>(half);
        cv::Subdiv2D subdiv(cv::Rect(-h, -h, 2 * h, 2 * h));
        std::unordered_map<int, int> vertex_to_point;
        for (int i : kept) {
            const glm::dvec2& p = points[static_cast<std::size_t>(i)];
            vertex_to_point[subdiv.insert(cv::Point2f(static_cast<float>(p.x), static_cast<float>(p.y)))] = i;
        }
        std::vector<int> leading;
        subdiv.getLeadingEdgeList(leading);
        std::set<std::array<int, 3>> seen;
        for (int edge : leading) {
            const int e1 = subdiv.getEdge(edge, cv::Subdiv2D::NEXT_AROUND_LEFT);
            const int e2 = subdiv.getEdge(e1, cv::Subdiv2D::NEXT_AROUND_LEFT);
            if (subdiv.getEdge(e2, cv::Subdiv2D::NEXT_AROUND_LEFT) != edge)
                continue; // not a triangular face (a freed edge, or the outer face)
            std::array<int, 3> tri{};
            bool real = true;
            const int edges[3] = {edge, e1, e2};
            for (int k = 0; k < 3; ++k) {
                const auto it = vertex_to_point.find(subdiv.edgeOrg(edges[k]));
                real = real && it != vertex_to_point.end();
                tri[static_cast<std::size_t>(k)] = real ? it->second : -1;
            }
            if (!real) {
                ++report.virtual_triangles;
                continue;
            }
            const glm::dvec2 &a = points[static_cast<std::size_t>(tri[0])], &b = points[static_cast<std::size_t>(tri[1])],
                             &c = points[static_cast<std::size_t>(tri[2])];
            const double area = cross2(a, b, c);
            const double longest = std::sqrt(std::max({glm::dot(b - a, b - a), glm::dot(c - b, c - b), glm::dot(a - c, a - c)}));
            if (std::abs(area) <= sliver_height * longest) {
                ++report.slivers; // float rounding bent a collinear run outwards
                continue;
            }
            if (area < 0)
                std::swap(tri[1], tri[2]);
            std::array<int, 3> canonical = tri;
            std::rotate(canonical.begin(), std::min_element(canonical.begin(), canonical.end()), canonical.end());
            if (seen.insert(canonical).second)
                triangles.push_back(tri);
        }
    } catch (const cv::Exception& e) {
        triangles.clear();
        report.status = DelaunayStatus::Failed;
        report.message = std::string("cv::Subdiv2D failed: ") + e.what();
        return triangles;
    }
    report.triangles = static_cast<int>(triangles.size());
    return triangles;
}

void checkCamera(const PinholeCamera& c)
{
    bool finite = std::isfinite(c.fx) && std::isfinite(c.fy) && std::isfinite(c.cx) && std::isfinite(c.cy) && std::isfinite(c.near);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            finite = finite && std::isfinite(c.rotation[i][j]);
    finite = finite && std::isfinite(c.translation.x) && std::isfinite(c.translation.y) && std::isfinite(c.translation.z);
    if (!finite)
        throw Error("triangulateFrame: the camera has a non-finite parameter");
    if (c.fx <= 0 || c.fy <= 0 || c.width <= 0 || c.height <= 0)
        throw Error("triangulateFrame: the camera needs positive focal lengths and image size (got fx " + std::to_string(c.fx) +
                    ", fy " + std::to_string(c.fy) + ", " + std::to_string(c.width) + "×" + std::to_string(c.height) + ")");
}

} // namespace

std::vector<std::array<int, 3>> delaunay2D(const std::vector<glm::dvec2>& points, const DelaunayOptions& options,
                                           DelaunayReport& report)
{
    report = {};
    report.input = static_cast<int>(points.size());
    std::vector<int> candidates;
    for (std::size_t i = 0; i < points.size(); ++i) {
        if (finite2(points[i]))
            candidates.push_back(static_cast<int>(i));
        else
            ++report.nonfinite;
    }
    return triangulateKept(points, candidates, options, report);
}

FrameMesh triangulateFrame(const std::vector<glm::dvec3>& world_points, const PinholeCamera& camera,
                           const DelaunayOptions& options)
{
    checkCamera(camera);
    FrameMesh out;
    DelaunayReport& report = out.report;
    report.input = static_cast<int>(world_points.size());
    std::vector<glm::dvec2> pixels(world_points.size(), glm::dvec2(0.0));
    std::vector<int> candidates;
    for (std::size_t i = 0; i < world_points.size(); ++i) {
        const glm::dvec3& w = world_points[i];
        if (!(std::isfinite(w.x) && std::isfinite(w.y) && std::isfinite(w.z))) {
            ++report.nonfinite;
            continue;
        }
        const glm::dvec3 c = camera.rotation * w + camera.translation;
        if (!(c.z > camera.near)) {
            ++report.behind_camera;
            continue;
        }
        const glm::dvec2 px(camera.fx * c.x / c.z + camera.cx, camera.fy * c.y / c.z + camera.cy);
        if (!finite2(px)) {
            ++report.nonfinite;
            continue;
        }
        if (px.x < 0 || px.y < 0 || px.x >= camera.width || px.y >= camera.height) {
            ++report.outside_image;
            continue;
        }
        pixels[i] = px;
        candidates.push_back(static_cast<int>(i));
    }
    const std::vector<std::array<int, 3>> triangles = triangulateKept(pixels, candidates, options, report);

    // Lift: one mesh vertex per point that is in a kept triangle; orient toward the camera.
    const glm::dvec3 eye = -glm::transpose(camera.rotation) * camera.translation;
    std::unordered_map<int, int> vertex_of;
    const auto vertex = [&](int i) {
        const auto [it, added] = vertex_of.emplace(i, static_cast<int>(out.mesh.vertices.size()));
        if (added) {
            out.mesh.vertices.push_back(world_points[static_cast<std::size_t>(i)]);
            out.source.push_back(i);
            out.pixels.push_back(pixels[static_cast<std::size_t>(i)]);
        }
        return it->second;
    };
    for (const auto& t : triangles) {
        const glm::dvec3& a = world_points[static_cast<std::size_t>(t[0])];
        const glm::dvec3& b = world_points[static_cast<std::size_t>(t[1])];
        const glm::dvec3& c = world_points[static_cast<std::size_t>(t[2])];
        if (options.max_edge_length > 0 &&
            std::max({glm::distance(a, b), glm::distance(b, c), glm::distance(c, a)}) > options.max_edge_length) {
            ++report.long_edge_triangles;
            continue;
        }
        std::array<int, 3> tri{vertex(t[0]), vertex(t[1]), vertex(t[2])};
        if (glm::dot(glm::cross(b - a, c - a), eye - a) < 0)
            std::swap(tri[1], tri[2]);
        out.mesh.triangles.push_back(tri);
    }
    report.triangles = static_cast<int>(out.mesh.triangles.size());
    return out;
}

} // namespace lumis
