#pragma once
// Linear Stokes parameters of a 360° scene from captures through a linear polarizer at known
// angles (docs/polarization.md). A capture at analyser angle α sees
//   I(α) = ½ (S0 + S1 cos 2α + S2 sin 2α),
// and three or more angles give S0, S1, S2 per pixel by least squares. Angles are measured in
// each pixel's local tangent frame of the panorama, from the local vertical (towards +Z, image up)
// towards the local horizontal (increasing azimuth, image right): 0° = vertical, 90° = horizontal.
#include <lumis/core/image/panorama.hpp>

#include <opencv2/core/mat.hpp>

#include <limits>
#include <array>
#include <string>
#include <vector>

namespace lumis {

struct PolarizedCapture {
    double analyser_deg = 0.0; // polarizer angle of this capture
    Panorama image;            // linear RGB through the polarizer (HDR or LDR)
};

struct StokesImage {
    cv::Mat s0;           // CV_32FC3: total intensity per channel (the unpolarized panorama)
    cv::Mat s1, s2;       // CV_32FC1: linear Stokes components of the luminance
    cv::Mat residual_var; // CV_32FC1: per-pixel variance of the fit residual (empty with 3 angles)
    cv::Mat saturated;    // CV_8UC1: 255 where any capture reached its clip level
    int angles = 0;       // captures used
    std::vector<double> analyser_deg; // their angles, in order (the noise model needs them)
    float clip_level = std::numeric_limits<float>::infinity(); // of the captures (LDR: 1)

    // Degree and angle (degrees, [0, 180)) of linear polarization of the luminance at a pixel.
    double dolp(int x, int y) const;
    double aolpDeg(int x, int y) const;
    // S0 as a panorama (for light detection).
    Panorama intensity(const std::string& source) const;
};

// Least-squares Stokes from ≥ 3 captures at distinct angles (mod 180°), all of one size and 2:1.
// Throws lumis::Error naming the capture for fewer than 3 angles, degenerate angle sets (all equal
// mod 90° …), size mismatches or empty images. NaN/Inf pixels give NaN Stokes there.
// residual_var = Σ_k r_k² / (K − 3) of the luminance fit: unbiased for one capture's luminance
// noise variance, so Var(S1) ≈ noise_gain[1] · residual_var (see stokesLeastSquares). A non-finite
// value in any channel of any capture makes the whole pixel NaN (s0, s1, s2, residual_var); +Inf
// also counts as saturated, NaN does not.
StokesImage computeStokes(const std::vector<PolarizedCapture>& captures);
// The same into `out`, whose buffers are reused when the size is unchanged (a live stream).
void computeStokes(const std::vector<PolarizedCapture>& captures, StokesImage& out);

// The fit for one angle set, computed once per call: S_i = Σ_k pinv[i][k] I_k (the 3×K
// pseudo-inverse of the rows ½ (1, cos 2α_k, sin 2α_k)). noise_gain[i] = Σ_k pinv[i][k]² is
// Var(S_i) per unit variance of one capture's pixel, = diag((AᵀA)⁻¹) (0/45/90/135: 1 for S0, 2 for
// S1 and S2; 0/60/120: 4/3 and 8/3).
// Throws lumis::Error for non-finite angles, fewer than 3 distinct angles (mod 180°) or a set
// whose normal matrix is (numerically) singular.
struct StokesLeastSquares {
    std::array<std::vector<double>, 3> pinv;
    std::array<double, 3> noise_gain{};
};
StokesLeastSquares stokesLeastSquares(const std::vector<double>& analyser_deg);

} // namespace lumis
