#pragma once
// The equirectangular mapping every part of lumis shares (docs/design.md, docs/conventions.md):
//   u = (i + 0.5) / W left to right, v = (j + 0.5) / H top to bottom,
//   elevation el = π (0.5 − v)  (v = 0 is the zenith, +Z),
//   azimuth   az = 2π (u − 0.5) measured from +Y towards +X,
//   d = (sin az · cos el, cos az · cos el, sin el).
// The image centre looks along +Y, u = 0.75 along +X, the seam u = 0 ≡ 1 along −Y.
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <cmath>
#include <numbers>

namespace lumis::equirect {

inline constexpr double kPi = std::numbers::pi;

inline glm::dvec3 directionFromAngles(double azimuth, double elevation)
{
    const double ce = std::cos(elevation);
    return {std::sin(azimuth) * ce, std::cos(azimuth) * ce, std::sin(elevation)};
}

inline glm::dvec3 directionFromUv(double u, double v)
{
    return directionFromAngles(2.0 * kPi * (u - 0.5), kPi * (0.5 - v));
}

// Pixel coordinates may be fractional; (i, j) = (0, 0) is the centre of the top-left pixel.
inline glm::dvec3 directionFromPixel(double i, double j, int width, int height)
{
    return directionFromUv((i + 0.5) / width, (j + 0.5) / height);
}

// Azimuth in (−π, π], from +Y towards +X. Zero for the poles.
// (atan2 alone gives −π for x = −0 behind the camera, and ±π at a pole with a signed zero y.)
inline double azimuthOf(const glm::dvec3& d)
{
    if (d.x == 0.0 && d.y == 0.0)
        return 0.0;
    const double a = std::atan2(d.x, d.y);
    return a <= -kPi ? kPi : a;
}

// Elevation in [−π/2, π/2]; tolerant of directions that are not exactly unit length.
inline double elevationOf(const glm::dvec3& d)
{
    return std::atan2(d.z, std::sqrt(d.x * d.x + d.y * d.y));
}

// u in [0, 1), v in [0, 1].
inline glm::dvec2 uvFromDirection(const glm::dvec3& d)
{
    double u = azimuthOf(d) / (2.0 * kPi) + 0.5;
    if (u >= 1.0)
        u -= 1.0;
    return {u, 0.5 - elevationOf(d) / kPi};
}

inline double degrees(double radians) { return radians * (180.0 / kPi); }
inline double radians(double degrees) { return degrees * (kPi / 180.0); }

// Exact solid angle of a pixel in row j: (2π/W)(sin el_top − sin el_bottom).
// (docs/design.md's (2π/W)(π/H) cos el is its midpoint form, larger by the factor
// (Δ/2)/sin(Δ/2) ≈ 1 + Δ²/24 with Δ = π/H: 1.6e-6 at H = 512, 3.9e-7 at H = 1024. This one
// sums to exactly 4π.)
inline double pixelSolidAngle(int j, int width, int height)
{
    const double top = kPi * (0.5 - static_cast<double>(j) / height);
    const double bottom = kPi * (0.5 - static_cast<double>(j + 1) / height);
    return (2.0 * kPi / width) * (std::sin(top) - std::sin(bottom));
}

} // namespace lumis::equirect
