#pragma once
// A pinhole camera in OpenCV's convention: x_cam = R x_world + t, +Z forward, +Y down,
// pixel = K x_cam / z. World is lumis' (Z up, metres). The AR camera of every capability that
// projects (local samples, Delaunay, tracking, rendering) is this one.
#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

namespace lumis {

struct PinholeCamera {
    double fx = 0, fy = 0, cx = 0, cy = 0; // intrinsics, pixels
    int width = 0, height = 0;             // image size, pixels
    glm::dmat3 rotation{1.0};              // R, world → camera
    glm::dvec3 translation{0.0};           // t, world → camera
    double near = 0.01;                    // metres: closer (or behind) does not project
};

} // namespace lumis
