#include <lumis/core/polarization/fresnel.hpp>

#include <lumis/core/error.hpp>
#include <lumis/core/sphere/equirect.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <string>

namespace lumis {
namespace {

void checkIndex(double n, const char* what)
{
    if (!std::isfinite(n) || n <= 0.0)
        throw Error(std::string(what) + ": refractive index " + std::to_string(n) +
                    " must be a finite number > 0 (the ratio n_transmitted / n_incident, e.g. 1.5 for glass)");
}

void checkIncidence(double incidence_deg, const char* what)
{
    if (!(incidence_deg >= 0.0 && incidence_deg <= 90.0))
        throw Error(std::string(what) + ": angle of incidence " + std::to_string(incidence_deg) +
                    "° must lie in [0, 90]° (degrees from the surface normal)");
}

// Angle in [0, 180) of a direction given by its components along the local vertical and horizontal.
double analyserAngleDeg(double along_vertical, double along_horizontal)
{
    double a = equirect::degrees(std::atan2(along_horizontal, along_vertical));
    if (a < 0.0)
        a += 180.0;
    if (a >= 180.0)
        a -= 180.0;
    return a;
}

glm::dvec3 unit(const glm::dvec3& v, const char* what)
{
    const double len = glm::length(v);
    if (!(len > 0.0) || !std::isfinite(len))
        throw Error(std::string("reflection geometry: the ") + what + " must be a finite, non-zero vector");
    return v / len;
}

} // namespace

double FresnelReflectance::dolp() const
{
    const double sum = Rs + Rp;
    return sum > 0.0 ? (Rs - Rp) / sum : 0.0;
}

FresnelReflectance fresnelReflectance(double n, double incidence_deg)
{
    checkIndex(n, "Fresnel reflectance");
    checkIncidence(incidence_deg, "Fresnel reflectance");
    FresnelReflectance f;
    if (n == 1.0) { // no interface
        f.Ts = f.Tp = 1.0;
        return f;
    }
    // cos and sin exact at 0° and 90° (normal and grazing incidence).
    const double r = equirect::radians(incidence_deg);
    const double ci = incidence_deg == 90.0 ? 0.0 : std::cos(r);
    const double si = incidence_deg == 0.0 ? 0.0 : (incidence_deg == 90.0 ? 1.0 : std::sin(r));
    const double st2 = (si / n) * (si / n); // Snell: sin θt = sin θi / n
    std::complex<double> ct;
    if (st2 <= 1.0) {
        ct = std::sqrt(1.0 - st2);
    } else { // evanescent transmitted wave, decaying for Im cos θt > 0
        ct = {0.0, std::sqrt(st2 - 1.0)};
        f.total_internal_reflection = true;
    }
    f.rs = (ci - n * ct) / (ci + n * ct);
    f.rp = (n * ci - ct) / (n * ci + ct);
    f.Rs = std::norm(f.rs);
    f.Rp = std::norm(f.rp);
    if (f.total_internal_reflection) { // |rs| = |rp| = 1 exactly (a ratio of conjugates)
        f.Rs = f.Rp = 1.0;
    } else {
        const double flux = 4.0 * n * ci * ct.real();
        f.Ts = flux / std::norm(ci + n * ct);
        f.Tp = flux / std::norm(n * ci + ct);
    }
    return f;
}

double brewsterAngleDeg(double n)
{
    checkIndex(n, "Brewster's angle");
    return equirect::degrees(std::atan(n));
}

std::optional<double> criticalAngleDeg(double n)
{
    checkIndex(n, "critical angle");
    if (n >= 1.0)
        return std::nullopt;
    return equirect::degrees(std::asin(n));
}

double reflectedDegreeOfPolarization(double n, double incidence_deg)
{
    return fresnelReflectance(n, incidence_deg).dolp();
}

StokesVector reflectedStokes(double intensity, double n, double incidence_deg, double s_direction_deg)
{
    if (!std::isfinite(intensity) || intensity < 0.0)
        throw Error("reflected Stokes vector: incident intensity " + std::to_string(intensity) +
                    " must be finite and ≥ 0");
    if (!std::isfinite(s_direction_deg))
        throw Error("reflected Stokes vector: the s direction's angle must be finite");
    const FresnelReflectance f = fresnelReflectance(n, incidence_deg);
    const double polarized = 0.5 * intensity * (f.Rs - f.Rp);
    const DoubleAngle a = doubleAngle(s_direction_deg);
    return {0.5 * intensity * (f.Rs + f.Rp), polarized * a.cos2, polarized * a.sin2, 0.0};
}

LocalPolarizationFrame localPolarizationFrame(const glm::dvec3& direction)
{
    const glm::dvec3 d = unit(direction, "direction");
    const double az = equirect::azimuthOf(d);
    const glm::dvec3 horizontal(std::cos(az), -std::sin(az), 0.0); // ∂d/∂az, normalised
    return {glm::cross(horizontal, d), horizontal};
}

ReflectionGeometry reflectionGeometry(const glm::dvec3& view_direction, const glm::dvec3& surface_normal)
{
    const glm::dvec3 d = unit(view_direction, "view direction");
    const glm::dvec3 nrm = unit(surface_normal, "surface normal");
    ReflectionGeometry g;
    g.incidence_deg = equirect::degrees(std::acos(std::min(1.0, std::abs(glm::dot(d, nrm)))));
    const glm::dvec3 s = glm::cross(d, nrm); // ⟂ plane of incidence (which holds d and the normal)
    if (glm::length(s) < 1e-12)
        return g;
    const LocalPolarizationFrame frame = localPolarizationFrame(d);
    g.s_direction_deg = analyserAngleDeg(glm::dot(s, frame.vertical), glm::dot(s, frame.horizontal));
    return g;
}

} // namespace lumis
