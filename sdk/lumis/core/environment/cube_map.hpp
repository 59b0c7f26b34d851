#pragma once
// Cube maps: six square faces in OpenGL order (+X, −X, +Y, −Y, +Z, −Z) of *cube space*, which is
// the world rotated so that its up (+Z) is the cube's +Y, as OpenGL cube maps expect:
//   cube = (x, z, −y)_world,  world = (x, −z, y)_cube        (docs/conventions.md)
// Face texel (column c, row r) of an N×N face is at s = (c + 0.5)/N, t = (r + 0.5)/N, and looks
// along the OpenGL cube-map direction of (s, t) (row 0 is t = 0: upload rows in memory order).
#include <glm/vec3.hpp>
#include <opencv2/core/mat.hpp>

#include <array>

namespace lumis {

enum class CubeFace : int { PositiveX = 0, NegativeX, PositiveY, NegativeY, PositiveZ, NegativeZ };
inline constexpr int kCubeFaces = 6;

inline glm::dvec3 worldToCube(const glm::dvec3& w) { return {w.x, w.z, -w.y}; }
inline glm::dvec3 cubeToWorld(const glm::dvec3& c) { return {c.x, -c.z, c.y}; }

// Cube-space direction (not normalised) of face coordinates s, t in [0, 1] (OpenGL's table).
glm::dvec3 cubeFaceDirection(CubeFace face, double s, double t);

// The face a cube-space direction hits and its (s, t) in [0, 1] (OpenGL's selection rule).
CubeFace cubeFaceOf(const glm::dvec3& cube_direction, double& s, double& t);

// Solid angle of texel (c, r) of an N×N face: exact (difference of the face's area function).
double cubeTexelSolidAngle(int c, int r, int size);

struct CubeMap {
    int size = 0;                       // N: each face is N×N
    std::array<cv::Mat, kCubeFaces> faces; // CV_32FC3 linear RGB, or CV_8UC3 sRGB (R, G, B order)

    bool empty() const { return size == 0; }
    cv::Mat& face(CubeFace f) { return faces[static_cast<std::size_t>(f)]; }
    const cv::Mat& face(CubeFace f) const { return faces[static_cast<std::size_t>(f)]; }
};

// Bilinear lookup of a float cube map in a world direction (edges clamp within the face).
glm::dvec3 sampleCubeMap(const CubeMap& cube, const glm::dvec3& world_direction);

} // namespace lumis
