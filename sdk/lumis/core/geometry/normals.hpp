#pragma once
// Normals of unorganised points (depth, feature points): k-nearest-neighbour PCA on a hash grid,
// oriented towards the sensor or propagated over the neighbour graph, plus a curvature per point.
#include <lumis/core/geometry/point_cloud.hpp>

#include <glm/vec3.hpp>

#include <cstddef>
#include <vector>

namespace lumis {

enum class NormalOrientation {
    TowardsSensor, // n · (cloud.sensor − p) ≥ 0: right for one scan seen from one place
    Propagate,     // agree with neighbours (minimum spanning tree over |n_i · n_j|), then each
                   // connected part faces away from the cloud's centroid by a vote of its points:
                   // outward for closed objects, not for a room seen from inside
};

struct NormalOptions {
    int neighbours = 16; // k of the PCA neighbourhood (at least 3 are needed)
    NormalOrientation orientation = NormalOrientation::TowardsSensor;
    int max_shells = 4; // how far (in grid cells) to look for neighbours; isolated points get none
    // A point whose mean neighbour distance exceeds this many times the median of its neighbours'
    // (or twice this many times the cloud's median) is an outlier; its normal is left undefined.
    // 0 keeps every point. A far, sparse part of a scan over 6× the median spacing is lost too.
    double outlier_ratio = 3.0;
};

struct NormalEstimate {
    // One per point: unit, or zero where undefined (a non-finite point, fewer than 3 neighbours,
    // all neighbours at one place, an outlier).
    std::vector<glm::dvec3> normals;
    // Surface variation λ0 / (λ0 + λ1 + λ2) of the neighbourhood's covariance: 0 on a plane, 1/3
    // for isotropic scatter; NaN where the normal is undefined.
    std::vector<double> curvature;
    std::size_t undefined = 0; // including the outliers
    std::size_t outliers = 0;
};

NormalEstimate estimateNormals(const PointCloud& cloud, const NormalOptions& options = {});

// Fills cloud.normals from estimateNormals (zero vectors where undefined) and returns the count
// of undefined normals.
std::size_t computeNormals(PointCloud& cloud, const NormalOptions& options = {});

} // namespace lumis
