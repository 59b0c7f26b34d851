#pragma once
// Order-2 spherical harmonics (9 RGB coefficients) of a radiance map, and the diffuse irradiance
// they give (Ramamoorthi & Hanrahan 2001). The coefficients are radiance coefficients
// L_lm = ∫ L(ω) Y_lm(ω) dω of the standard real basis in world coordinates (not pre-convolved),
// in the order L00, L1−1, L10, L11, L2−2, L2−1, L20, L21, L22 (docs/conventions.md):
//   Y00 = 0.282095, Y1−1 = 0.488603 y, Y10 = 0.488603 z, Y11 = 0.488603 x,
//   Y2−2 = 1.092548 xy, Y2−1 = 1.092548 yz, Y20 = 0.315392 (3z² − 1), Y21 = 1.092548 xz,
//   Y22 = 0.546274 (x² − y²).
#include <glm/vec3.hpp>
#include <opencv2/core/mat.hpp>

#include <array>

namespace lumis {

struct SphericalHarmonics {
    std::array<glm::dvec3, 9> coefficients{}; // RGB per basis function, in the order above

    SphericalHarmonics& operator+=(const SphericalHarmonics& o);
    SphericalHarmonics& operator-=(const SphericalHarmonics& o);
    SphericalHarmonics& operator*=(double s);
};

// The nine basis functions at a unit direction, in the order above.
std::array<double, 9> shBasis(const glm::dvec3& direction);

// Adds radiance `rgb` arriving from `direction` over solid angle `solid_angle` (a small light).
void addToSh(SphericalHarmonics& sh, const glm::dvec3& direction, const glm::dvec3& rgb, double solid_angle);

struct ShProjectionOptions {
    // Project a block-averaged copy at most this wide (0 = every pixel). Order-2 harmonics need
    // little resolution; docs/environment.md gives the error each width costs.
    int max_width = 256;
};

// What a projection could not take as it was.
struct ShProjectionCounts {
    long long nonfinite = 0; // pixels with a NaN/Inf channel: ignored (their solid angle is black)
    long long saturated = 0; // block-mean channels beyond float's range (within rounding of
                             // FLT_MAX): stored as ±FLT_MAX
};

// Projects an equirectangular CV_32FC3 linear-RGB map (2:1) with exact per-pixel solid angles.
// Every finite value is used as it is (negative ones too: the projection is linear), in double
// wherever float sums could overflow, so the coefficients are finite for every finite map
// (|L| ≤ FLT_MAX gives |L_lm| < 1.6e39). NaN/Inf pixels are ignored and counted in `nonfinite`.
SphericalHarmonics projectToSh(const cv::Mat& equirect_rgb, const ShProjectionOptions& options = {},
                               long long* nonfinite = nullptr);
SphericalHarmonics projectToSh(const cv::Mat& equirect_rgb, const ShProjectionOptions& options,
                               ShProjectionCounts& counts);

// Irradiance E(n) = ∫ L(ω) max(0, n·ω) dω at unit normal n from radiance coefficients, using
// the clamped-cosine convolution Â0 = π, Â1 = 2π/3, Â2 = π/4.
glm::dvec3 shIrradiance(const SphericalHarmonics& sh, const glm::dvec3& normal);

// Radiance reconstructed in a direction (the truncated series).
glm::dvec3 shRadiance(const SphericalHarmonics& sh, const glm::dvec3& direction);

// Damps band l by the Lanczos σ-factor sinc(l / 3)^strength (strength 0 = unchanged, 1 = the
// standard window: bands scaled 1, 0.827, 0.414) to tame ringing around very bright sources.
SphericalHarmonics windowSh(const SphericalHarmonics& sh, double strength = 1.0);

} // namespace lumis
