#pragma once
// The thesis' per-frame mesh of feature points: project a frame's world points into the camera
// image, Delaunay-triangulate them in 2D (cv::Subdiv2D) and lift the triangles back to 3D.
// Subdiv2D throws or returns wrong triangles on duplicates and collinear input (NOTES-deps.md):
// everything it cannot take is filtered first and counted in the report. Point content never
// throws; only an unusable camera does.
#include <lumis/core/spatial/pinhole_camera.hpp>
#include <lumis/core/geometry/mesh.hpp>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <string>
#include <vector>

namespace lumis {

struct DelaunayOptions {
    double duplicate_tolerance_px = 1e-3; // closer points are one point (the first one is kept)
    double collinear_tolerance_px = 1e-3; // all points within this of one line: no triangles
    double max_edge_length = 0.0;         // metres in 3D; longer-edged triangles dropped (0: keep)
};

enum class DelaunayStatus {
    Ok,           // triangulated (possibly zero triangles after the edge-length filter)
    TooFewPoints, // fewer than 3 usable points
    Collinear,    // all usable points on (or within collinear_tolerance_px of) one line
    Failed,       // cv::Subdiv2D threw; message says what
};

struct DelaunayReport {
    int input = 0;              // points given
    int nonfinite = 0;          // NaN/Inf coordinates (3D, or 2D after projection)
    int behind_camera = 0;      // camera depth <= camera.near
    int outside_image = 0;      // projected outside [0, width) × [0, height)
    int duplicates = 0;         // within duplicate_tolerance_px of an earlier kept point
    int used = 0;               // points given to Subdiv2D
    int virtual_triangles = 0;  // touching Subdiv2D's outer virtual vertices (dropped)
    int slivers = 0;            // height <= 1e-6 × largest |coordinate| (float-rounding artefacts), dropped
    int long_edge_triangles = 0; // dropped by max_edge_length
    int triangles = 0;          // kept
    double collinearity = 0.0;  // sqrt(smaller / larger eigenvalue) of the 2D covariance
    double max_line_distance_px = 0.0; // largest distance of a used point from the principal line
    DelaunayStatus status = DelaunayStatus::Ok;
    std::string message;        // why, when status != Ok
};

// 2D Delaunay triangles over `points` (indices into it), each with cross(b − a, c − a) > 0 in
// (x, y). Non-finite points and duplicates are skipped and counted in `report` (reset first).
std::vector<std::array<int, 3>> delaunay2D(const std::vector<glm::dvec2>& points, const DelaunayOptions& options,
                                           DelaunayReport& report);

struct FrameMesh {
    Mesh mesh;               // used points (world) and triangles, facing the camera
    std::vector<int> source; // mesh vertex → index into the input points
    std::vector<glm::dvec2> pixels; // mesh vertex → its projection
    DelaunayReport report;
};

// Projects `world_points` through `camera`, drops what cannot be seen (behind, outside, NaN),
// triangulates and lifts. Triangles are oriented counter-clockwise seen from the camera.
// Throws lumis::Error only for a camera with non-finite or non-positive intrinsics / size.
FrameMesh triangulateFrame(const std::vector<glm::dvec3>& world_points, const PinholeCamera& camera,
                           const DelaunayOptions& options = {});

} // namespace lumis
