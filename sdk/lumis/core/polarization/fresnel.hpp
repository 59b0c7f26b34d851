#pragma once
// The Fresnel equations for a smooth dielectric: how much of the light a glossy floor, a window
// or a screen reflects, and how strongly that reflection is polarized (s, E ⟂ plane of
// incidence, is reflected more than p; at Brewster's angle p vanishes). This is what makes a
// reflection tell-tale through a polarizer while an emitter's light is not (docs/polarization.md).
//
// `n` is the relative index n_transmitted / n_incident: 1.5 for air → glass; n < 1 for light
// inside the denser medium (glass → air: 1 / 1.5), where beyond the critical angle asin(n) the
// reflection is total: Rs = Rp = 1, T = 0, and unpolarized light stays unpolarized (only the
// s and p phases differ, which an ideal linear analyser does not see). n = 1 is no interface:
// nothing is reflected at any angle. Angles in degrees; incidence in [0, 90] from the normal.
#include <lumis/core/polarization/polarizer.hpp>

#include <glm/vec3.hpp>

#include <complex>
#include <optional>

namespace lumis {

struct FresnelReflectance {
    // Amplitude reflection coefficients E_r / E_i, complex beyond the critical angle:
    //   rs = (cos θi − n cos θt) / (cos θi + n cos θt),  rp = (n cos θi − cos θt) / (n cos θi + cos θt)
    // (so rs = −rp = (1 − n)/(1 + n) at normal incidence, both −1 at grazing incidence, rp = 0 at
    // Brewster's angle); beyond the critical angle cos θt = +i √(sin²θi / n² − 1).
    std::complex<double> rs, rp;
    double Rs = 0.0, Rp = 0.0; // intensity reflectances |rs|², |rp|²
    double Ts = 0.0, Tp = 0.0; // power transmittances (computed on their own: R + T = 1 is a check)
    bool total_internal_reflection = false;

    double unpolarized() const { return 0.5 * (Rs + Rp); } // reflectance of unpolarized light
    double dolp() const;                                  // (Rs − Rp) / (Rs + Rp), 0 when both are 0
};

// Throws lumis::Error for n ≤ 0 or non-finite, or an incidence outside [0, 90]° or NaN.
FresnelReflectance fresnelReflectance(double n, double incidence_deg);

// tan θ_B = n: p is not reflected at all (for any n > 0, also n < 1).
double brewsterAngleDeg(double n);
// asin(n) for n < 1; none for n ≥ 1.
std::optional<double> criticalAngleDeg(double n);

// Degree of polarization of the reflection of unpolarized light: 0 at normal incidence, 1 at
// Brewster's angle, back to 0 at grazing incidence (and under total internal reflection).
double reflectedDegreeOfPolarization(double n, double incidence_deg);

// The Stokes vector of the reflection of unpolarized light of intensity I, whose s direction
// (E ⟂ plane of incidence) lies at analyser angle `s_direction_deg` in the pixel's local frame:
// S0 = I (Rs + Rp)/2, linear polarization I (Rs − Rp)/2 along the s direction, S3 = 0.
// A horizontal floor or table seen anywhere has its s direction horizontal: 90°.
// Throws lumis::Error as fresnelReflectance, and for a negative or non-finite I or angle.
StokesVector reflectedStokes(double intensity, double n, double incidence_deg, double s_direction_deg);

// Where a specular reflection is seen along `view_direction` (camera → surface, world frame, any
// length) on a surface with normal `surface_normal`: its angle of incidence and the analyser
// angle of its s direction in the local frame of that panorama direction. At normal incidence
// the s direction is undefined (the reflection is unpolarized): 0 is returned.
struct ReflectionGeometry {
    double incidence_deg = 0.0;
    double s_direction_deg = 0.0;
};
ReflectionGeometry reflectionGeometry(const glm::dvec3& view_direction, const glm::dvec3& surface_normal);

// The local frame of a panorama direction that analyser angles are measured in: unit vectors
// along the local vertical (0°, towards +Z) and horizontal (90°, increasing azimuth). At the
// poles the frame of azimuth 0 is used.
struct LocalPolarizationFrame {
    glm::dvec3 vertical, horizontal;
};
LocalPolarizationFrame localPolarizationFrame(const glm::dvec3& direction);

} // namespace lumis
