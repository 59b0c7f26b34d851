// Cells are keyed by 21 bits per axis relative to the bounding box corner; the cell size is
// raised if needed so that every cell index fits.
#include "core/geometry/point_hash_grid.hpp"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace lumis {
namespace {

bool finite(const glm::dvec3& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

} // namespace

PointHashGrid::PointHashGrid(const std::vector<glm::dvec3>& points, double cell_size) : points_(points)
{
    glm::dvec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
    std::size_t n = 0;
    for (const auto& p : points)
        if (finite(p)) {
            lo = glm::min(lo, p);
            hi = glm::max(hi, p);
            ++n;
        }
    if (n == 0)
        return;
    origin_ = lo;
    const glm::dvec3 e = hi - lo;
    const double extent = std::max({e.x, e.y, e.z});
    if (!(cell_size > 0.0)) {
        // The spacing of n points spread over a line, a plane or a volume of the box: the largest
        // of the three is the one that matches how the points are really spread.
        const double dn = static_cast<double>(n);
        const double area = std::max({e.x * e.y, e.y * e.z, e.x * e.z});
        cell_size = std::max({extent / dn, std::sqrt(area / dn), std::cbrt(e.x * e.y * e.z / dn)});
        cell_size *= 2.0;
    }
    const bool automatic = !(cell_size > 0.0);
    std::vector<std::pair<std::uint64_t, int>> keyed;
    keyed.reserve(n);
    auto bin = [&](double size) {
        cell_ = std::max({size, extent / 1.0e6, 1e-9});
        keyed.clear();
        for (std::size_t i = 0; i < points.size(); ++i) {
            if (!finite(points[i]))
                continue;
            const glm::dvec3 c = glm::floor((points[i] - origin_) / cell_);
            keyed.emplace_back(keyOf(static_cast<long long>(c.x), static_cast<long long>(c.y),
                                     static_cast<long long>(c.z)),
                               static_cast<int>(i));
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
    sorted_.resize(keyed.size());
    cells_.reserve(keyed.size() / 4 + 1);
    for (std::size_t i = 0; i < keyed.size(); ++i) {
        sorted_[i] = keyed[i].second;
        auto [it, added] = cells_.try_emplace(keyed[i].first, static_cast<int>(i), static_cast<int>(i) + 1);
        if (!added)
            it->second.second = static_cast<int>(i) + 1;
    }
}

std::uint64_t PointHashGrid::keyOf(long long i, long long j, long long k) const
{
    constexpr long long mask = (1LL << 21) - 1;
    return (static_cast<std::uint64_t>(i & mask) << 42) | (static_cast<std::uint64_t>(j & mask) << 21) |
           static_cast<std::uint64_t>(k & mask);
}

void PointHashGrid::nearest(const glm::dvec3& query, int k, std::vector<std::pair<double, int>>& out,
                            int max_shells) const
{
    out.clear();
    if (k <= 0 || cells_.empty() || !finite(query))
        return;
    const glm::dvec3 rel = (query - origin_) / cell_;
    const glm::dvec3 cf = glm::floor(rel);
    const long long ci = static_cast<long long>(cf.x), cj = static_cast<long long>(cf.y),
                    ck = static_cast<long long>(cf.z);
    const auto ku = static_cast<std::size_t>(k);
    auto consider = [&](long long i, long long j, long long kk) {
        if (i < 0 || j < 0 || kk < 0 || i >= (1LL << 21) || j >= (1LL << 21) || kk >= (1LL << 21))
            return;
        const auto it = cells_.find(keyOf(i, j, kk));
        if (it == cells_.end())
            return;
        for (int s = it->second.first; s < it->second.second; ++s) {
            const int idx = sorted_[static_cast<std::size_t>(s)];
            const glm::dvec3 d = points_[static_cast<std::size_t>(idx)] - query;
            const double d2 = glm::dot(d, d);
            if (out.size() < ku) {
                out.emplace_back(d2, idx);
                std::push_heap(out.begin(), out.end());
            } else if (d2 < out.front().first) {
                std::pop_heap(out.begin(), out.end());
                out.back() = {d2, idx};
                std::push_heap(out.begin(), out.end());
            }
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
}

} // namespace lumis
