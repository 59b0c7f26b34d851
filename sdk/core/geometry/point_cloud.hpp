#pragma once
// Point clouds of the real scene (docs/geometry.md): from files (PLY, XYZ), from a depth image
// with its camera, or from a frame's feature points. World frame: lumis' (Z up, metres).
#include "core/environment/local_sample.hpp" // PinholeCamera

#include <glm/vec3.hpp>
#include <opencv2/core/mat.hpp>

#include <string>
#include <vector>

namespace lumis {

struct PointCloud {
    std::vector<glm::dvec3> points;
    std::vector<glm::dvec3> normals; // empty, or one unit normal per point
    std::vector<glm::vec3> colors;   // empty, or linear RGB per point
    glm::dvec3 sensor{0.0};          // where the points were seen from (normals face it)
    bool empty() const { return points.empty(); }
    std::size_t size() const { return points.size(); }
};

// What reading skipped: points with NaN/Inf coordinates (or normals) are dropped and counted.
struct PointCloudReport {
    long long read = 0;
    long long skipped_nonfinite = 0;
};

// Reads PLY (ASCII, binary little/big endian; vertex x y z [nx ny nz] [red green blue]) or XYZ
// (x y z [nx ny nz] per line). Throws lumis::Error naming the file and what was wrong (line or
// element, missing property, truncated data).
PointCloud readPointCloud(const std::string& path, PointCloudReport* report = nullptr);
// Writes PLY (binary little endian) or XYZ, by extension. Throws lumis::Error naming the file.
void writePointCloud(const std::string& path, const PointCloud& cloud);

// Back-projects a depth image (CV_32FC1 metres, or CV_16UC1 millimetres; 0, NaN and Inf are
// "no depth") through `camera` into world points; `stride` takes every n-th pixel.
PointCloud pointsFromDepth(const cv::Mat& depth, const PinholeCamera& camera, int stride = 1,
                           PointCloudReport* report = nullptr);

} // namespace lumis
