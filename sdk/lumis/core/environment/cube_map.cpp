#include <lumis/core/environment/cube_map.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace lumis {

glm::dvec3 cubeFaceDirection(CubeFace face, double s, double t)
{
    const double sc = 2.0 * s - 1.0;
    const double tc = 2.0 * t - 1.0;
    switch (face) {
    case CubeFace::PositiveX: return {1.0, -tc, -sc};
    case CubeFace::NegativeX: return {-1.0, -tc, sc};
    case CubeFace::PositiveY: return {sc, 1.0, tc};
    case CubeFace::NegativeY: return {sc, -1.0, -tc};
    case CubeFace::PositiveZ: return {sc, -tc, 1.0};
    case CubeFace::NegativeZ: return {-sc, -tc, -1.0};
    }
    return {0.0, 0.0, 1.0};
}

CubeFace cubeFaceOf(const glm::dvec3& d, double& s, double& t)
{
    const double ax = std::abs(d.x), ay = std::abs(d.y), az = std::abs(d.z);
    CubeFace face;
    double sc, tc, ma;
    if (ax >= ay && ax >= az) {
        ma = ax;
        face = d.x >= 0.0 ? CubeFace::PositiveX : CubeFace::NegativeX;
        sc = d.x >= 0.0 ? -d.z : d.z;
        tc = -d.y;
    } else if (ay >= az) {
        ma = ay;
        face = d.y >= 0.0 ? CubeFace::PositiveY : CubeFace::NegativeY;
        sc = d.x;
        tc = d.y >= 0.0 ? d.z : -d.z;
    } else {
        ma = az;
        face = d.z >= 0.0 ? CubeFace::PositiveZ : CubeFace::NegativeZ;
        sc = d.z >= 0.0 ? d.x : -d.x;
        tc = -d.y;
    }
    if (!(ma > 0.0)) {
        s = t = 0.5;
        return CubeFace::PositiveZ;
    }
    s = 0.5 * (sc / ma + 1.0);
    t = 0.5 * (tc / ma + 1.0);
    return face;
}

namespace {
// ∫∫ da db / (1 + a² + b²)^{3/2} from (0, 0) to (a, b): the solid angle a face rectangle subtends.
double faceArea(double a, double b) { return std::atan2(a * b, std::sqrt(a * a + b * b + 1.0)); }
} // namespace

double cubeTexelSolidAngle(int c, int r, int size)
{
    const double a0 = 2.0 * c / size - 1.0, a1 = 2.0 * (c + 1) / size - 1.0;
    const double b0 = 2.0 * r / size - 1.0, b1 = 2.0 * (r + 1) / size - 1.0;
    return faceArea(a1, b1) - faceArea(a0, b1) - faceArea(a1, b0) + faceArea(a0, b0);
}

glm::dvec3 sampleCubeMap(const CubeMap& cube, const glm::dvec3& world_direction)
{
    double s = 0.5, t = 0.5;
    const CubeFace face = cubeFaceOf(worldToCube(world_direction), s, t);
    const cv::Mat& img = cube.face(face);
    const int n = cube.size;
    const double x = std::clamp(s * n - 0.5, 0.0, n - 1.0);
    const double y = std::clamp(t * n - 0.5, 0.0, n - 1.0);
    const int x0 = std::min(static_cast<int>(x), n - 2 < 0 ? 0 : n - 2);
    const int y0 = std::min(static_cast<int>(y), n - 2 < 0 ? 0 : n - 2);
    const int x1 = std::min(x0 + 1, n - 1), y1 = std::min(y0 + 1, n - 1);
    const double fx = x - x0, fy = y - y0;
    const auto at = [&](int xx, int yy) {
        const cv::Vec3f& p = img.at<cv::Vec3f>(yy, xx);
        return glm::dvec3(p[0], p[1], p[2]);
    };
    return (1 - fy) * ((1 - fx) * at(x0, y0) + fx * at(x1, y0)) + fy * ((1 - fx) * at(x0, y1) + fx * at(x1, y1));
}

} // namespace lumis
