#pragma once
// Point clouds of the real scene (docs/geometry.md): from files (PLY, XYZ), from a depth image
// with its camera, or from a frame's feature points. World frame: lumis' (Z up, metres).
#include <lumis/core/spatial/pinhole_camera.hpp>
#include <lumis/core/geometry/coordinate_limits.hpp>

#include <glm/vec3.hpp>
#include <opencv2/core/mat.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace lumis {

// Limits on files from outside (docs/geometry.md). A point cloud file larger than this is refused
// before it is read: 1 GiB is 89 M points of binary float x y z, and at most ~4 GiB of points in
// memory for the densest ASCII file.
inline constexpr std::uintmax_t kMaxPointCloudFileBytes = std::uintmax_t{1} << 30;
// Points beyond kMaxPointCoordinate (±10⁹ m, lumis/core/geometry/coordinate_limits.hpp) are dropped
// at load and counted; every geometry algorithm ignores them like NaN.

struct PointCloud {
    std::vector<glm::dvec3> points;
    std::vector<glm::dvec3> normals; // empty, or one unit normal per point
    std::vector<glm::vec3> colors;   // empty, or linear RGB per point
    glm::dvec3 sensor{0.0};          // where the points were seen from (normals face it)
    // False when a file gave no sensor position (an .xyz or PLY without a "sensor" comment):
    // sensor is then only the origin, and detectPlanes classifies horizontal planes by height.
    bool sensor_known = true;
    bool empty() const { return points.empty(); }
    std::size_t size() const { return points.size(); }
};

// What reading skipped: points with NaN/Inf coordinates (or normals), and points beyond
// kMaxPointCoordinate, are dropped and counted.
struct PointCloudReport {
    long long read = 0;
    long long skipped_nonfinite = 0;
    long long skipped_out_of_range = 0;
};

// Reads PLY (ASCII, binary little/big endian; vertex x y z [nx ny nz] [red green blue]) or XYZ
// (x y z [nx ny nz] per line). Throws lumis::Error naming the file and what was wrong (line or
// element, missing property, truncated data, a count the file cannot hold, a folder, device or
// FIFO, a file over kMaxPointCloudFileBytes).
PointCloud readPointCloud(const std::string& path, PointCloudReport* report = nullptr);
// Writes PLY (binary little endian) or XYZ, by extension. Throws lumis::Error naming the file.
void writePointCloud(const std::string& path, const PointCloud& cloud);

// Back-projects a depth image (CV_32FC1 metres, or CV_16UC1 millimetres; 0, NaN and Inf are
// "no depth") through `camera` into world points; `stride` takes every n-th pixel.
PointCloud pointsFromDepth(const cv::Mat& depth, const PinholeCamera& camera, int stride = 1,
                           PointCloudReport* report = nullptr);

} // namespace lumis
