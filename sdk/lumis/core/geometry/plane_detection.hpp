#pragma once
// Planes of the real scene (floors, tables, walls, ceilings) found in a point cloud by RANSAC with
// a least-squares refit, one after another. A Plane carries a pose like an ARKit/ARCore plane
// anchor (centre, local X/Y in the plane, Z = normal), its convex polygon and its extent.
#include <lumis/core/geometry/point_cloud.hpp>

#include <glm/mat3x3.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <cstdint>
#include <vector>

namespace lumis {

enum class PlaneType {
    HorizontalUp,   // floor, table top: normal within the tolerance of +Z
    HorizontalDown, // ceiling, underside: normal within the tolerance of −Z
    Vertical,       // wall: normal within the tolerance of horizontal
    Other
};

// What a plane is in the room. With a sensor position (PointCloud::sensor_known) normals face the
// sensor, so a horizontal plane seen from below is a ceiling (or an underside). Without one, which
// side a plane was seen from is unknown, and roles come from heights alone: the lowest large
// horizontal plane is the floor (normal up); a horizontal plane is the ceiling (normal down) only
// when it is at least kMinCeilingHeight above the floor, at the top of the cloud and as large as a
// quarter of the floor; every other horizontal plane above the floor is a Table (normal up).
enum class PlaneRole {
    Floor,
    Ceiling,
    Table, // a horizontal surface above the floor that is not the ceiling: table, desk, shelf, seat
    Wall,
    Other  // sloped, or a horizontal patch below the floor
};
inline constexpr double kMinCeilingHeight = 2.0;  // metres above the floor, for a ceiling without a sensor
inline constexpr double kLargePlaneFraction = 0.25; // of the largest horizontal area: large enough to be a floor

struct Plane {
    glm::dvec3 normal{0.0, 0.0, 1.0}; // unit; faces the sensor (up for a floor seen from above)
    double offset = 0.0;              // the plane is n·x = offset; signed distance = n·x − offset
    glm::dvec3 centre{0.0};           // centre of the extent rectangle, on the plane
    glm::dmat3 orientation{1.0};      // columns: local X (longer extent), local Y, Z = normal
    glm::dvec2 extent{0.0};           // size along local X and Y, metres
    std::vector<glm::dvec2> polygon;  // convex hull in local X/Y about the centre, counter-clockwise
    std::vector<glm::dvec3> polygon_world; // the same vertices in the world
    PlaneType type = PlaneType::Other;
    PlaneRole role = PlaneRole::Other;
    int inliers = 0;
    double rms_distance = 0.0;        // RMS inlier distance to the plane, metres
    glm::dvec3 inlier_mean{0.0};      // statistics of the inliers, so planes can be merged
    glm::dmat3 inlier_covariance{0.0}; // (1/n) Σ (p − mean)(p − mean)ᵀ
};

struct PlaneDetectionOptions {
    double distance_threshold = 0.02; // metres: inlier band half-width (≈ 3–4 σ of the noise)
    int max_planes = 8;
    int min_inliers = 200;            // a plane needs at least this many points
    double confidence = 0.999;        // RANSAC stops once a better model is this unlikely
    int max_iterations = 2000;        // per plane
    int max_scored_points = 20000;    // hypotheses are scored on a random subset this large (0 = all)
    bool refit = true;                // least-squares (PCA) refit on the inliers
    bool reselect_after_refit = true; // pick the inliers again with the refit plane
    bool keep_largest_cluster = true; // split spatially separate inliers (two tables at one height)
    double cluster_cell = 0.05;       // metres: smallest grid cell of the connectivity flood fill;
                                      // it grows to twice the point spacing of sparse surfaces,
    double cluster_max_cell = 0.15;   // up to this, so scattered outliers do not form one plane
    double min_density_ratio = 0.05;  // a plane's points per m² of hull, relative to the first
                                      // (largest) plane's: sparser is a slice through outliers
    double angle_tolerance_deg = 10.0; // horizontal / vertical classification against Z up
    std::uint64_t seed = 1;           // deterministic RNG
};

// Finds up to max_planes planes, largest first, with their roles. Non-finite points and points
// beyond kMaxPointCoordinate are ignored; empty, tiny, collinear, coplanar-line or duplicate inputs
// give no plane. Throws lumis::Error for invalid options.
std::vector<Plane> detectPlanes(const PointCloud& cloud, const PlaneDetectionOptions& options = {});

// Classifies a unit normal against Z up.
PlaneType classifyPlane(const glm::dvec3& normal, double angle_tolerance_deg);

// Builds a Plane from inlier statistics and points on (or near) it: normal = smallest
// eigenvector of the covariance, oriented along `facing` (flipped when n·facing < 0), hull and
// extent from the points projected on the plane. Used by detection and by PlaneMap merging.
Plane planeFromStatistics(const glm::dvec3& mean, const glm::dmat3& covariance, int inliers,
                          const glm::dvec3& facing, const std::vector<glm::dvec3>& points,
                          double angle_tolerance_deg);

} // namespace lumis
