// Scatter: each point adds w·n·(x − p), w and w·n to every sample within the band; a final pass
// divides. Blocks are visited once per point, so most of the work avoids the hash map.
#include <lumis/core/geometry/signed_distance.hpp>

#include <lumis/core/error.hpp>
#include <lumis/core/geometry/coordinate_limits.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <unordered_set>
#include <vector>

namespace lumis {
namespace {

constexpr int kB = SparseSdf::kBlock;

int floorDiv(int a, int b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }
int sampleIndex(const glm::ivec3& local) { return (local.z * kB + local.y) * kB + local.x; }

std::string number(double v)
{
    char text[32];
    std::snprintf(text, sizeof text, "%.6g", v);
    return text;
}

std::string box(const glm::dvec3& lo, const glm::dvec3& hi)
{
    return "(" + number(lo.x) + ", " + number(lo.y) + ", " + number(lo.z) + ") – (" + number(hi.x) + ", " +
           number(hi.y) + ", " + number(hi.z) + ") m";
}

} // namespace

SparseSdf::SparseSdf(double voxel_size) : voxel_(voxel_size)
{
    if (!(voxel_size > 0.0) || !(voxel_size <= kMaxVoxelSize))
        throw Error("signed distance: the voxel size must lie in (0, " + number(kMaxVoxelSize) + "] m, got " +
                    number(voxel_size));
}

std::int64_t SparseSdf::blockKey(const glm::ivec3& b)
{
    constexpr std::int64_t mask = (1LL << 21) - 1;
    return ((static_cast<std::int64_t>(b.x) & mask) << 42) | ((static_cast<std::int64_t>(b.y) & mask) << 21) |
           (static_cast<std::int64_t>(b.z) & mask);
}

glm::ivec3 SparseSdf::blockFromKey(std::int64_t key)
{
    auto unpack = [](std::int64_t v) {
        v &= (1LL << 21) - 1;
        return static_cast<int>(v >= (1LL << 20) ? v - (1LL << 21) : v);
    };
    return {unpack(key >> 42), unpack(key >> 21), unpack(key)};
}

glm::ivec3 SparseSdf::blockOf(const glm::ivec3& ijk)
{
    return {floorDiv(ijk.x, kB), floorDiv(ijk.y, kB), floorDiv(ijk.z, kB)};
}

const SdfSample* SparseSdf::find(const glm::ivec3& ijk) const
{
    const glm::ivec3 b = blockOf(ijk);
    const auto it = blocks_.find(blockKey(b));
    if (it == blocks_.end())
        return nullptr;
    const SdfSample& s = it->second->samples[static_cast<std::size_t>(sampleIndex(ijk - b * kB))];
    return s.count > 0 ? &s : nullptr;
}

SparseSdf::Block& SparseSdf::block(const glm::ivec3& block_index)
{
    auto& b = blocks_[blockKey(block_index)];
    if (!b)
        b = std::make_unique<Block>();
    return *b;
}

SdfSample& SparseSdf::at(const glm::ivec3& ijk)
{
    const glm::ivec3 b = blockOf(ijk);
    return block(b).samples[static_cast<std::size_t>(sampleIndex(ijk - b * kB))];
}

void SparseSdf::set(const glm::ivec3& ijk, float distance, float weight)
{
    SdfSample& s = at(ijk);
    s.distance = distance;
    s.weight = weight;
    s.agreement = 1.0f;
    s.count = std::max(s.count, 1);
}

void SparseSdf::reserveBlocks(std::size_t count) { blocks_.reserve(count); }

std::size_t SparseSdf::sampleCount() const
{
    std::size_t n = 0;
    for (const auto& [key, block] : blocks_)
        for (const SdfSample& s : block->samples)
            n += s.count > 0 ? 1 : 0;
    return n;
}

SparseSdf buildSignedDistance(const PointCloud& cloud, const SdfOptions& options, SdfReport* report)
{
    SparseSdf sdf(options.voxel_size);
    SdfReport stats;
    if (!cloud.points.empty() && cloud.normals.size() != cloud.points.size())
        throw Error("signed distance: the cloud needs one normal per point (" + std::to_string(cloud.points.size()) +
                    " points, " + std::to_string(cloud.normals.size()) + " normals); run computeNormals first");
    if (!(options.band_voxels >= 0.5 && options.band_voxels <= 64.0))
        throw Error("signed distance: band_voxels must lie in [0.5, 64], got " + number(options.band_voxels));
    if (!(options.sigma_voxels > 0.0 && options.sigma_voxels <= 64.0))
        throw Error("signed distance: sigma_voxels must lie in (0, 64], got " + number(options.sigma_voxels));
    const double voxel = options.voxel_size;
    // Everything below is in voxel units, so no huge or tiny voxel size overflows a product.
    const double band = options.band_voxels;
    const double sigma = std::max(0.1, options.sigma_voxels);
    const double inv2s2 = 1.0 / (2.0 * sigma * sigma);
    // Which points take part, and their box (for the error that names it).
    std::vector<char> use(cloud.points.size(), 0);
    glm::dvec3 lo_box(std::numeric_limits<double>::max()), hi_box(-std::numeric_limits<double>::max());
    for (std::size_t i = 0; i < cloud.points.size(); ++i) {
        const glm::dvec3 p = cloud.points[i];
        const double len = glm::length(cloud.normals[i]);
        if (!usablePoint(p) || !std::isfinite(len) || std::abs(len - 1.0) > 1e-3) {
            ++stats.points_skipped;
            continue;
        }
        if (std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)}) / voxel > kMaxSdfVoxelIndex) {
            ++stats.points_skipped;
            ++stats.points_out_of_range;
            continue;
        }
        use[i] = 1;
        lo_box = glm::min(lo_box, p);
        hi_box = glm::max(hi_box, p);
        ++stats.points_used;
    }
    if (stats.points_out_of_range > stats.points_used)
        throw Error("signed distance: " + std::to_string(stats.points_out_of_range) + " of " +
                    std::to_string(stats.points_out_of_range + stats.points_used) + " points lie more than " +
                    number(kMaxSdfVoxelIndex) + " voxels (of " + number(voxel) +
                    " m) from the origin, beyond the grid's index range; use a larger voxel size or move the cloud "
                    "near the origin");
    // Every block a point's band box touches, counted before any is allocated (a superset of those
    // the scatter creates): a voxel too fine for the cloud is refused here, not by std::bad_alloc.
    {
        std::unordered_set<std::int64_t> touched;
        for (std::size_t i = 0; i < cloud.points.size(); ++i) {
            if (!use[i])
                continue;
            const glm::dvec3 p = cloud.points[i] / voxel;
            const glm::ivec3 blo = SparseSdf::blockOf(glm::ivec3(glm::ceil(p - band)));
            const glm::ivec3 bhi = SparseSdf::blockOf(glm::ivec3(glm::floor(p + band)));
            for (int bz = blo.z; bz <= bhi.z; ++bz)
                for (int by = blo.y; by <= bhi.y; ++by)
                    for (int bx = blo.x; bx <= bhi.x; ++bx)
                        touched.insert(SparseSdf::blockKey({bx, by, bz}));
            if (touched.size() > kMaxSdfBlocks)
                throw Error("signed distance: at a voxel size of " + number(voxel) + " m the band around the points in the box " +
                            box(lo_box, hi_box) + " needs more than " + std::to_string(kMaxSdfBlocks) +
                            " blocks of 8³ samples (kMaxSdfBlocks, ~1.8 GB); use a larger voxel size");
        }
        sdf.reserveBlocks(touched.size());
    }
    // Sum of n along with w·d: the block sample temporarily holds Σ w·d in `distance` and
    // Σ w·n in a side array indexed like the blocks.
    std::unordered_map<std::int64_t, std::vector<glm::vec3>> normal_sums;

    for (std::size_t i = 0; i < cloud.points.size(); ++i) {
        if (!use[i])
            continue;
        const glm::dvec3 p = cloud.points[i] / voxel;
        const glm::dvec3 n = cloud.normals[i];
        const glm::ivec3 lo(glm::ceil(p - band)), hi(glm::floor(p + band));
        const glm::ivec3 blo = SparseSdf::blockOf(lo), bhi = SparseSdf::blockOf(hi);
        for (int bz = blo.z; bz <= bhi.z; ++bz)
            for (int by = blo.y; by <= bhi.y; ++by)
                for (int bx = blo.x; bx <= bhi.x; ++bx) {
                    const glm::ivec3 b(bx, by, bz);
                    const glm::ivec3 from = glm::max(lo, b * kB), to = glm::min(hi, b * kB + (kB - 1));
                    SparseSdf::Block* block = nullptr;
                    std::vector<glm::vec3>* nsum = nullptr;
                    for (int z = from.z; z <= to.z; ++z)
                        for (int y = from.y; y <= to.y; ++y)
                            for (int x = from.x; x <= to.x; ++x) {
                                const glm::dvec3 xp = glm::dvec3(x, y, z) - p;
                                const double d2 = glm::dot(xp, xp);
                                if (d2 > band * band)
                                    continue;
                                if (!block) {
                                    block = &sdf.block(b);
                                    nsum = &normal_sums[SparseSdf::blockKey(b)];
                                    if (nsum->empty())
                                        nsum->assign(block->samples.size(), glm::vec3(0.0f));
                                }
                                const double w = std::exp(-d2 * inv2s2);
                                const double d = std::clamp(glm::dot(n, xp), -band, band) * voxel;
                                const auto idx = static_cast<std::size_t>(sampleIndex(glm::ivec3(x, y, z) - b * kB));
                                SdfSample& s = block->samples[idx];
                                s.distance += static_cast<float>(w * d);
                                s.weight += static_cast<float>(w);
                                ++s.count;
                                (*nsum)[idx] += glm::vec3(n * w);
                            }
                }
    }
    for (const auto& [key, block] : sdf.blocks()) {
        const std::vector<glm::vec3>& nsum = normal_sums[key];
        for (std::size_t idx = 0; idx < block->samples.size(); ++idx) {
            SdfSample& s = block->samples[idx];
            if (s.count == 0)
                continue;
            ++stats.samples;
            if (s.weight > 0.0f) {
                s.distance /= s.weight;
                s.agreement = nsum.empty() ? 1.0f : glm::length(nsum[idx]) / s.weight;
            }
            if (s.agreement < 0.5f)
                ++stats.conflicting;
            if (s.count < options.min_points) {
                s.weight = 0.0f;
                ++stats.untrusted;
            }
        }
    }
    if (report)
        *report = stats;
    return sdf;
}

} // namespace lumis
