#include <lumis/core/polarization/polarizer.hpp>

#include <lumis/core/error.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>
#include <string>

namespace lumis {
namespace {

using cplx = std::complex<double>;

// The Pauli matrices in the (vertical, horizontal) basis: S_i = E† σ_i E.
const std::array<JonesMatrix, 4>& pauli()
{
    static const std::array<JonesMatrix, 4> sigma = {
        JonesMatrix{{{{cplx(1, 0), cplx(0, 0)}, {cplx(0, 0), cplx(1, 0)}}}},
        JonesMatrix{{{{cplx(1, 0), cplx(0, 0)}, {cplx(0, 0), cplx(-1, 0)}}}},
        JonesMatrix{{{{cplx(0, 0), cplx(1, 0)}, {cplx(1, 0), cplx(0, 0)}}}},
        JonesMatrix{{{{cplx(0, 0), cplx(0, -1)}, {cplx(0, 1), cplx(0, 0)}}}},
    };
    return sigma;
}

JonesMatrix adjoint(const JonesMatrix& j)
{
    JonesMatrix a;
    for (int r = 0; r < 2; ++r)
        for (int c = 0; c < 2; ++c)
            a.m[r][c] = std::conj(j.m[c][r]);
    return a;
}

std::string trimmed(std::string_view s)
{
    const auto first = s.find_first_not_of(" \t");
    if (first == std::string_view::npos)
        return {};
    const auto last = s.find_last_not_of(" \t");
    return std::string(s.substr(first, last - first + 1));
}

} // namespace

DoubleAngle doubleAngle(double angle_deg)
{
    double t = std::fmod(2.0 * angle_deg, 360.0); // exact
    if (t < 0.0)
        t += 360.0;
    if (t == 0.0)
        return {1.0, 0.0};
    if (t == 90.0)
        return {0.0, 1.0};
    if (t == 180.0)
        return {-1.0, 0.0};
    if (t == 270.0)
        return {0.0, -1.0};
    const double r = t * (std::numbers::pi / 180.0);
    return {std::cos(r), std::sin(r)};
}

double StokesVector::dolp() const
{
    if (s0 <= 0.0)
        return 0.0;
    return std::hypot(s1, s2) / s0;
}

double StokesVector::aolpDeg() const
{
    double a = 0.5 * std::atan2(s2, s1) * (180.0 / std::numbers::pi);
    if (a < 0.0)
        a += 180.0;
    return a >= 180.0 ? a - 180.0 : a;
}

StokesVector unpolarized(double intensity) { return {intensity, 0.0, 0.0, 0.0}; }

StokesVector partiallyPolarized(double intensity, double dolp, double aolp_deg)
{
    if (!std::isfinite(intensity) || intensity < 0.0)
        throw Error("partially polarized light: intensity " + std::to_string(intensity) +
                    " must be finite and ≥ 0");
    if (!(dolp >= 0.0 && dolp <= 1.0))
        throw Error("partially polarized light: degree of polarization " + std::to_string(dolp) +
                    " must lie in [0, 1]");
    if (!std::isfinite(aolp_deg))
        throw Error("partially polarized light: angle of polarization must be finite");
    const DoubleAngle a = doubleAngle(aolp_deg);
    return {intensity, intensity * dolp * a.cos2, intensity * dolp * a.sin2, 0.0};
}

MuellerMatrix MuellerMatrix::identity()
{
    MuellerMatrix r;
    for (int i = 0; i < 4; ++i)
        r.m[i][i] = 1.0;
    return r;
}

StokesVector MuellerMatrix::operator*(const StokesVector& s) const
{
    const std::array<double, 4> in = {s.s0, s.s1, s.s2, s.s3};
    std::array<double, 4> out{};
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c)
            out[r] += m[r][c] * in[c];
    return {out[0], out[1], out[2], out[3]};
}

MuellerMatrix MuellerMatrix::operator*(const MuellerMatrix& rhs) const
{
    MuellerMatrix p;
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c)
            for (int k = 0; k < 4; ++k)
                p.m[r][c] += m[r][k] * rhs.m[k][c];
    return p;
}

JonesMatrix JonesMatrix::identity()
{
    JonesMatrix r;
    r.m[0][0] = r.m[1][1] = 1.0;
    return r;
}

JonesVector JonesMatrix::operator*(const JonesVector& e) const
{
    return {m[0][0] * e.v + m[0][1] * e.h, m[1][0] * e.v + m[1][1] * e.h};
}

JonesMatrix JonesMatrix::operator*(const JonesMatrix& rhs) const
{
    JonesMatrix p;
    for (int r = 0; r < 2; ++r)
        for (int c = 0; c < 2; ++c)
            p.m[r][c] = m[r][0] * rhs.m[0][c] + m[r][1] * rhs.m[1][c];
    return p;
}

MuellerMatrix linearPolarizerMueller(double angle_deg)
{
    const DoubleAngle a = doubleAngle(angle_deg);
    const double c = a.cos2, s = a.sin2;
    MuellerMatrix p;
    p.m[0] = {0.5, 0.5 * c, 0.5 * s, 0.0};
    p.m[1] = {0.5 * c, 0.5 * c * c, 0.5 * c * s, 0.0};
    p.m[2] = {0.5 * s, 0.5 * c * s, 0.5 * s * s, 0.0};
    return p;
}

JonesMatrix linearPolarizerJones(double angle_deg)
{
    // Projector onto the transmission axis (cos θ, sin θ); cos² θ = (1 + cos 2θ)/2 etc. keeps
    // it exact at multiples of 45°, like the Mueller form.
    const DoubleAngle a = doubleAngle(angle_deg);
    JonesMatrix p;
    p.m[0][0] = 0.5 * (1.0 + a.cos2);
    p.m[0][1] = p.m[1][0] = 0.5 * a.sin2;
    p.m[1][1] = 0.5 * (1.0 - a.cos2);
    return p;
}

StokesVector stokesFromJones(const JonesVector& e)
{
    const cplx cross = std::conj(e.v) * e.h;
    return {std::norm(e.v) + std::norm(e.h), std::norm(e.v) - std::norm(e.h), 2.0 * cross.real(), 2.0 * cross.imag()};
}

MuellerMatrix muellerFromJones(const JonesMatrix& j)
{
    const JonesMatrix ja = adjoint(j);
    MuellerMatrix m;
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) {
            const JonesMatrix t = ja * pauli()[static_cast<std::size_t>(r)] * j * pauli()[static_cast<std::size_t>(c)];
            m.m[r][c] = 0.5 * (t.m[0][0] + t.m[1][1]).real();
        }
    return m;
}

MuellerMatrix FilterChain::mueller() const
{
    MuellerMatrix m = MuellerMatrix::identity();
    for (double a : angles_deg)
        m = linearPolarizerMueller(a) * m;
    return m;
}

JonesMatrix FilterChain::jones() const
{
    JonesMatrix j = JonesMatrix::identity();
    for (double a : angles_deg)
        j = linearPolarizerJones(a) * j;
    return j;
}

StokesVector FilterChain::apply(const StokesVector& in) const { return mueller() * in; }

double FilterChain::transmissionUnpolarized() const { return mueller().m[0][0]; }

TransmissionRange FilterChain::transmissionRange() const
{
    // Out = M00 + M01 s1 + M02 s2 + M03 s3 over the unit (Poincaré) sphere of fully polarized inputs.
    const MuellerMatrix m = mueller();
    const double swing = std::sqrt(m.m[0][1] * m.m[0][1] + m.m[0][2] * m.m[0][2] + m.m[0][3] * m.m[0][3]);
    return {std::max(0.0, m.m[0][0] - swing), m.m[0][0] + swing};
}

FilterChain parseFilterChain(std::string_view text)
{
    const std::string hint = " (give the polarizer angles in degrees, in the order the light crosses them, "
                             "separated by commas, e.g. 0,45,90)";
    if (trimmed(text).empty())
        throw Error("filter chain '" + std::string(text) + "' is empty" + hint);
    FilterChain chain;
    std::size_t start = 0;
    for (int index = 1;; ++index) {
        const std::size_t comma = text.find(',', start);
        const std::string item = trimmed(text.substr(start, comma == std::string_view::npos ? text.npos : comma - start));
        const std::string where = "filter chain '" + std::string(text) + "': ";
        if (item.empty())
            throw Error(where + "angle " + std::to_string(index) + " is missing" + hint);
        const char* first = item.data() + (item.front() == '+' ? 1 : 0);
        const char* last = item.data() + item.size();
        double value = 0.0;
        const auto [ptr, ec] = std::from_chars(first, last, value);
        if (ec != std::errc() || ptr != last || !std::isfinite(value))
            throw Error(where + "'" + item + "' is not an angle" + hint);
        chain.angles_deg.push_back(value);
        if (comma == std::string_view::npos)
            break;
        start = comma + 1;
    }
    return chain;
}

} // namespace lumis
