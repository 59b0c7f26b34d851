#pragma once
// A sparse signed distance field of oriented points on a voxel grid, kept only in a band around
// the points: per sample the weighted mean of n · (x − p) over nearby points (positive outside,
// along the normals), truncated, with its weight. Marching cubes meshes it (marching_cubes.hpp).
#include <lumis/core/geometry/point_cloud.hpp>

#include <glm/vec3.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <unordered_map>

namespace lumis {

// Limits (docs/geometry.md): the voxel size must lie in (0, kMaxVoxelSize] metres, and a field may
// hold at most kMaxSdfBlocks blocks of 8³ samples (each ~14 KB while it is built: ~1.8 GB in all);
// a finer voxel over a larger cloud is refused with an Error naming the voxel size and the box.
inline constexpr double kMaxVoxelSize = 1.0e3;
inline constexpr std::size_t kMaxSdfBlocks = std::size_t{1} << 17;
// Points farther than this many voxels from the origin are skipped and counted (the packed index
// range of blocks and marching-tetrahedra edges); when they are most of the cloud, an Error.
inline constexpr double kMaxSdfVoxelIndex = 5.0e5;

struct SdfSample {
    float distance = 0.0f;  // metres, positive outside
    float weight = 0.0f;    // sum of the point weights; 0 = not trusted
    float agreement = 0.0f; // |Σ w n| / Σ w: 1 when the points agree, ~0 when opposite normals meet
    int count = 0;          // points that contributed; 0 = no sample
};

// Samples at x = voxel_size · (i, j, k), grouped in dense 8³ blocks found by a hash map.
class SparseSdf {
public:
    static constexpr int kBlock = 8;
    struct Block {
        std::array<SdfSample, kBlock * kBlock * kBlock> samples{};
    };

    explicit SparseSdf(double voxel_size = 0.04);
    double voxelSize() const { return voxel_; }
    glm::dvec3 position(const glm::ivec3& ijk) const { return glm::dvec3(ijk) * voxel_; }

    const SdfSample* find(const glm::ivec3& ijk) const; // null where no sample is stored
    SdfSample& at(const glm::ivec3& ijk);               // creates the sample's block if needed
    Block& block(const glm::ivec3& block_index);        // creates it if needed
    void set(const glm::ivec3& ijk, float distance, float weight = 1.0f);
    std::size_t sampleCount() const; // samples with count > 0
    void reserveBlocks(std::size_t count);

    static std::int64_t blockKey(const glm::ivec3& block);
    static glm::ivec3 blockOf(const glm::ivec3& ijk);
    const std::unordered_map<std::int64_t, std::unique_ptr<Block>>& blocks() const { return blocks_; }
    static glm::ivec3 blockFromKey(std::int64_t key);

private:
    double voxel_;
    std::unordered_map<std::int64_t, std::unique_ptr<Block>> blocks_;
};

struct SdfOptions {
    double voxel_size = 0.04;  // metres
    double band_voxels = 2.0;  // samples within this distance of a point; also the truncation
    double sigma_voxels = 1.0; // Gaussian weight exp(−|x − p|² / 2σ²)
    int min_points = 3;        // fewer contributing points: weight set to 0 (isolated outliers)
};

struct SdfReport {
    std::size_t points_used = 0;
    std::size_t points_skipped = 0; // non-finite or beyond kMaxPointCoordinate, no unit normal, or
                                    // out of range (below)
    std::size_t points_out_of_range = 0; // farther than kMaxSdfVoxelIndex voxels from the origin
    std::size_t samples = 0;
    std::size_t untrusted = 0;   // samples under min_points
    std::size_t conflicting = 0; // samples where opposite normals meet (agreement < 0.5): thin parts
};

// Needs cloud.normals (one per point); points whose normal is not unit are skipped. Throws
// lumis::Error when the voxel size is not in (0, kMaxVoxelSize], band_voxels not in [0.5, 64] or
// sigma_voxels not in (0, 64], normals are missing for a non-empty cloud, most usable points are
// out of the index range, or the band needs more than kMaxSdfBlocks blocks (checked before any
// block is allocated). Cost is linear in the
// points (each touches at most (2·band + 1)³ samples), coincident points included.
SparseSdf buildSignedDistance(const PointCloud& cloud, const SdfOptions& options = {},
                              SdfReport* report = nullptr);

} // namespace lumis
