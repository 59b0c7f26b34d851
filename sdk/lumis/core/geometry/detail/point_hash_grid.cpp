// Cells are keyed by 21 bits per axis of their index (masked: cells 2²¹ apart share a key, which
// only adds candidates). Indices stay below 2·10¹⁸ since only points within kMaxPointCoordinate
// are binned and the cell is at least 10⁻⁹ m.
#include <lumis/core/geometry/detail/point_hash_grid.hpp>

#include <lumis/core/geometry/coordinate_limits.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace lumis {
namespace {

constexpr double kMinCell = 1e-9;

// The box that holds the bulk of the points: 1st to 99th percentile per axis once there are enough
// points for a percentile to mean something, else the whole box. Used for the cell size when the
// whole box is more than 4 times larger (far outliers).
void bulkBox(const std::vector<glm::dvec3>& points, const std::vector<int>& used, glm::dvec3& lo, glm::dvec3& hi)
{
    const std::size_t n = used.size();
    std::vector<double> coord(n);
    for (int a = 0; a < 3; ++a) {
        for (std::size_t i = 0; i < n; ++i) coord[i] = points[static_cast<std::size_t>(used[i])][a];
        const std::size_t cut = n >= 100 ? n / 100 : 0;
        const auto low = coord.begin() + static_cast<long>(cut), high = coord.begin() + static_cast<long>(n - 1 - cut);
        std::nth_element(coord.begin(), low, coord.end());
        lo[a] = *low;
        std::nth_element(coord.begin(), high, coord.end());
        hi[a] = *high;
    }
}

} // namespace

PointHashGrid::PointHashGrid(const std::vector<glm::dvec3>& points, double cell_size) : points_(points)
{
    std::vector<int> used;
    used.reserve(points.size());
    for (std::size_t i = 0; i < points.size(); ++i)
        if (usablePoint(points[i])) used.push_back(static_cast<int>(i));
    const std::size_t n = used.size();
    if (n == 0)
        return;
    glm::dvec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
    for (const int i : used) {
        lo = glm::min(lo, points[static_cast<std::size_t>(i)]);
        hi = glm::max(hi, points[static_cast<std::size_t>(i)]);
    }
    glm::dvec3 bulk_lo(0.0), bulk_hi(0.0);
    bulkBox(points, used, bulk_lo, bulk_hi);
    auto largest = [](const glm::dvec3& v) { return std::max({v.x, v.y, v.z}); };
    if (largest(hi - lo) > 4.0 * largest(bulk_hi - bulk_lo)) { // far outliers: size the cells by the bulk
        lo = bulk_lo;
        hi = bulk_hi;
    }
    origin_ = lo;
    const glm::dvec3 e = hi - lo;
    if (!(cell_size > 0.0) || !std::isfinite(cell_size)) {
        // The spacing of n points spread over a line, a plane or a volume of the box: the largest
        // of the three is the one that matches how the points are really spread.
        const double dn = static_cast<double>(n);
        const double extent = std::max({e.x, e.y, e.z});
        const double area = std::max({e.x * e.y, e.y * e.z, e.x * e.z});
        cell_size = 2.0 * std::max({extent / dn, std::sqrt(area / dn), std::cbrt(e.x * e.y * e.z / dn)});
    }
    // As before issue 11: the occupancy rescale below only runs when the spacing estimate is 0
    // (every point in one place or on one axis-aligned line); the normals' tuning depends on it.
    const bool automatic = !(cell_size > 0.0);
    std::vector<std::pair<std::uint64_t, int>> keyed;
    keyed.reserve(n);
    auto bin = [&](double size) {
        cell_ = std::max(size, kMinCell);
        keyed.clear();
        for (const int i : used) {
            const glm::dvec3 c = glm::floor((points[static_cast<std::size_t>(i)] - origin_) / cell_);
            keyed.emplace_back(keyOf(static_cast<long long>(c.x), static_cast<long long>(c.y), static_cast<long long>(c.z)), i);
        }
        std::sort(keyed.begin(), keyed.end());
    };
    bin(cell_size);
    if (automatic && keyed.size() > 64) {
        // Outliers inflate the box: rescale once so occupied cells hold about 6 points, assuming
        // the points lie on surfaces (occupancy grows with the cell's area).
        std::size_t occupied = 1;
        for (std::size_t i = 1; i < keyed.size(); ++i)
            occupied += keyed[i].first != keyed[i - 1].first ? 1 : 0;
        const double occupancy = static_cast<double>(keyed.size()) / static_cast<double>(occupied);
        const double scale = std::clamp(std::sqrt(6.0 / occupancy), 0.25, 4.0);
        if (scale < 0.8 || scale > 1.25)
            bin(cell_ * scale);
    }
    // Within a cell, points sorted by position, so coincident ones form runs that a query takes
    // as one distance.
    auto position_less = [&](const std::pair<std::uint64_t, int>& a, const std::pair<std::uint64_t, int>& b) {
        if (a.first != b.first) return a.first < b.first;
        const glm::dvec3 &p = points[static_cast<std::size_t>(a.second)], &q = points[static_cast<std::size_t>(b.second)];
        if (p.x != q.x) return p.x < q.x;
        if (p.y != q.y) return p.y < q.y;
        if (p.z != q.z) return p.z < q.z;
        return a.second < b.second;
    };
    std::sort(keyed.begin(), keyed.end(), position_less);
    sorted_.resize(keyed.size());
    run_end_.resize(keyed.size());
    cells_.reserve(keyed.size() / 4 + 1);
    for (std::size_t i = 0; i < keyed.size(); ++i) {
        sorted_[i] = keyed[i].second;
        auto [it, added] = cells_.try_emplace(keyed[i].first, static_cast<int>(i), static_cast<int>(i) + 1);
        if (!added)
            it->second.second = static_cast<int>(i) + 1;
    }
    for (std::size_t i = keyed.size(); i-- > 0;) {
        const bool same_as_next = i + 1 < keyed.size() && keyed[i + 1].first == keyed[i].first &&
                                  points[static_cast<std::size_t>(keyed[i + 1].second)] ==
                                      points[static_cast<std::size_t>(keyed[i].second)];
        run_end_[i] = same_as_next ? run_end_[i + 1] : static_cast<int>(i) + 1;
    }
}

std::uint64_t PointHashGrid::keyOf(long long i, long long j, long long k) const
{
    constexpr long long mask = (1LL << 21) - 1;
    return (static_cast<std::uint64_t>(i & mask) << 42) | (static_cast<std::uint64_t>(j & mask) << 21) |
           static_cast<std::uint64_t>(k & mask);
}

std::size_t PointHashGrid::nearest(const glm::dvec3& query, int k, std::vector<std::pair<double, int>>& out,
                                   int max_shells) const
{
    out.clear();
    if (k <= 0 || cells_.empty() || !usablePoint(query))
        return 0;
    const glm::dvec3 rel = (query - origin_) / cell_;
    const glm::dvec3 cf = glm::floor(rel);
    const long long ci = static_cast<long long>(cf.x), cj = static_cast<long long>(cf.y),
                    ck = static_cast<long long>(cf.z);
    const auto ku = static_cast<std::size_t>(k);
    std::size_t examined = 0;
    auto consider = [&](long long i, long long j, long long kk) {
        const auto it = cells_.find(keyOf(i, j, kk));
        if (it == cells_.end())
            return;
        const int begin = it->second.first, end = it->second.second;
        // An overfull cell is sampled evenly: at most kMaxPointsExaminedPerCell distances.
        const int step = (end - begin + kMaxPointsExaminedPerCell - 1) / kMaxPointsExaminedPerCell;
        for (int s = begin; s < end;) {
            const int run_end = run_end_[static_cast<std::size_t>(s)];
            const glm::dvec3 d = points_[static_cast<std::size_t>(sorted_[static_cast<std::size_t>(s)])] - query;
            const double d2 = glm::dot(d, d);
            ++examined;
            // A run of coincident points: one distance, at most k of them kept.
            const int last = std::min(run_end, s + k);
            for (int r = s; r < last; ++r) {
                const int idx = sorted_[static_cast<std::size_t>(r)];
                if (out.size() < ku) {
                    out.emplace_back(d2, idx);
                    std::push_heap(out.begin(), out.end());
                } else if (d2 < out.front().first) {
                    std::pop_heap(out.begin(), out.end());
                    out.back() = {d2, idx};
                    std::push_heap(out.begin(), out.end());
                } else {
                    break;
                }
            }
            s = std::max(run_end, s + step);
        }
    };
    const glm::dvec3 frac = rel - cf; // position inside the centre cell, in cells
    const double inner = std::min({frac.x, frac.y, frac.z, 1.0 - frac.x, 1.0 - frac.y, 1.0 - frac.z});
    for (long long r = 0; r <= max_shells; ++r) {
        for (long long di = -r; di <= r; ++di)
            for (long long dj = -r; dj <= r; ++dj) {
                const bool edge = std::llabs(di) == r || std::llabs(dj) == r;
                for (long long dk = -r; dk <= r; dk += (edge ? 1 : std::max(1LL, 2 * r)))
                    consider(ci + di, cj + dj, ck + dk);
            }
        // Everything unvisited lies at least this far away.
        const double reach = (static_cast<double>(r) + inner) * cell_;
        if (out.size() == ku && out.front().first <= reach * reach)
            break;
    }
    std::sort_heap(out.begin(), out.end());
    return examined;
}

} // namespace lumis
