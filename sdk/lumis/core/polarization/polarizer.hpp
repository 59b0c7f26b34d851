#pragma once
// Ideal linear polarizers as Mueller (Stokes, 4×4) and Jones (field, 2×2 complex) matrices, and
// chains of them — the thesis' stack of polarizing films in front of the 360° camera.
// Angles as in stokes.hpp: in the pixel's local tangent frame, 0° = local vertical (image up),
// 90° = local horizontal (image right). Stokes: S1 > 0 is vertical, S2 > 0 is at 45°, and
// S3 = 2 Im(conj(E_v) E_h) (its sign only matters for circular light, which no part of lumis makes).
#include <array>
#include <complex>
#include <string_view>
#include <vector>

namespace lumis {

// cos 2α and sin 2α for an analyser angle in degrees, exact (0, ±1) at multiples of 45° so that
// the 0/45/90/135 fit reduces to its closed form bit for bit.
struct DoubleAngle {
    double cos2 = 1.0, sin2 = 0.0;
};
DoubleAngle doubleAngle(double angle_deg);

struct StokesVector {
    double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;

    // Degree of linear polarization √(S1² + S2²) / S0 (0 when S0 ≤ 0) and its angle in [0, 180).
    double dolp() const;
    double aolpDeg() const;
};

StokesVector unpolarized(double intensity);
// Throws lumis::Error for a negative or non-finite intensity or a DoLP outside [0, 1].
StokesVector partiallyPolarized(double intensity, double dolp, double aolp_deg);

// Row-major: m[row][column]; out = m · in.
struct MuellerMatrix {
    std::array<std::array<double, 4>, 4> m{};

    static MuellerMatrix identity();
    StokesVector operator*(const StokesVector& s) const;
    MuellerMatrix operator*(const MuellerMatrix& rhs) const;
};

// The field along the local vertical (0°) and horizontal (90°).
struct JonesVector {
    std::complex<double> v, h;
};

struct JonesMatrix {
    std::array<std::array<std::complex<double>, 2>, 2> m{};

    static JonesMatrix identity();
    JonesVector operator*(const JonesVector& e) const;
    JonesMatrix operator*(const JonesMatrix& rhs) const;
};

// An ideal linear polarizer whose transmission axis is at `angle_deg`.
MuellerMatrix linearPolarizerMueller(double angle_deg);
JonesMatrix linearPolarizerJones(double angle_deg);

// The Stokes vector of a fully polarized field, and the Mueller matrix a Jones matrix acts as
// on any (also partially polarized) light: M_ij = ½ tr(J† σ_i J σ_j).
StokesVector stokesFromJones(const JonesVector& e);
MuellerMatrix muellerFromJones(const JonesMatrix& j);

// What an unpolarized and a polarized input can at most and at least get through.
struct TransmissionRange {
    double min = 1.0, max = 1.0;
};

// Polarizing films in the order the light crosses them (angles_deg[0] first). Empty: no filter.
struct FilterChain {
    std::vector<double> angles_deg;

    MuellerMatrix mueller() const;
    JonesMatrix jones() const;
    StokesVector apply(const StokesVector& in) const;
    // Fraction of unpolarized light that passes (0°, 45°, 90°: 1/8).
    double transmissionUnpolarized() const;
    // Min and max over fully polarized inputs of every angle (0°, 45°, 90°: 0 … 1/4).
    TransmissionRange transmissionRange() const;
};

// "0,45,90" (spaces allowed, degrees, any finite values). Throws lumis::Error naming the text
// and the item that is not an angle.
FilterChain parseFilterChain(std::string_view text);

} // namespace lumis
