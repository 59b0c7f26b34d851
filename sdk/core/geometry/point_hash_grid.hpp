#pragma once
// A uniform hash grid over unorganised points for k-nearest-neighbour queries (normals, outlier
// checks). No extra dependency; non-finite points are left out of the grid.
#include <glm/vec3.hpp>

#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

namespace lumis {

class PointHashGrid {
public:
    // cell_size <= 0 picks one from the point count and the bounding box (a few points per cell
    // on a surface). `points` must outlive the grid.
    explicit PointHashGrid(const std::vector<glm::dvec3>& points, double cell_size = 0.0);

    // Up to k nearest points to `query` (squared distance, index), nearest first. The search
    // stops after `max_shells` rings of cells, so isolated points get fewer (or no) neighbours.
    void nearest(const glm::dvec3& query, int k, std::vector<std::pair<double, int>>& out,
                 int max_shells = 4) const;

    double cellSize() const { return cell_; }

private:
    std::uint64_t keyOf(long long i, long long j, long long k) const;
    const std::vector<glm::dvec3>& points_;
    glm::dvec3 origin_{0.0};
    double cell_ = 1.0;
    std::vector<int> sorted_; // point indices grouped by cell
    std::unordered_map<std::uint64_t, std::pair<int, int>> cells_; // key -> [begin, end) in sorted_
};

} // namespace lumis
