#pragma once
// A uniform hash grid over unorganised points for k-nearest-neighbour queries (normals, outlier
// checks). No extra dependency; non-finite points and points beyond kMaxPointCoordinate are left
// out of the grid. Robust to hostile clouds: coincident points form runs that a query takes as one
// distance (10^6 copies of a point cost O(k) per query, not O(n)); a cell with more than
// kMaxPointsExaminedPerCell distinct points (a near-coincident pile) is sampled evenly; when the
// box is over 4 times the bulk of the points (1st–99th percentile), the cell size follows the
// bulk, so far outliers do not crowd the rest into one cell. Cells 2^21 apart may share a hash
// key, which only adds candidates.
#include <glm/vec3.hpp>

#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

namespace lumis {

class PointHashGrid {
public:
    static constexpr int kMaxPointsExaminedPerCell = 4096;

    // cell_size <= 0 picks one from the point count and the bounding box (a few points per cell
    // on a surface). `points` must outlive the grid.
    explicit PointHashGrid(const std::vector<glm::dvec3>& points, double cell_size = 0.0);

    // Up to k nearest points to `query` (squared distance, index), nearest first. The search
    // stops after `max_shells` rings of cells, so isolated points get fewer (or no) neighbours.
    // Returns the number of points whose distance it computed.
    std::size_t nearest(const glm::dvec3& query, int k, std::vector<std::pair<double, int>>& out,
                        int max_shells = 4) const;

    double cellSize() const { return cell_; }

private:
    std::uint64_t keyOf(long long i, long long j, long long k) const;
    const std::vector<glm::dvec3>& points_;
    glm::dvec3 origin_{0.0};
    double cell_ = 1.0;
    std::vector<int> sorted_;  // point indices grouped by cell, by position within a cell
    std::vector<int> run_end_; // per entry of sorted_: one past the last point at the same position
    std::unordered_map<std::uint64_t, std::pair<int, int>> cells_; // key -> [begin, end) in sorted_
};

} // namespace lumis
