// Linear polarizers: Malus's law in both formalisms, Jones and Mueller agreeing on any light
// (elliptical included), chains of films against their closed forms, the transmission range,
// the angle convention's exact points and the filter-chain parser's messages.
#include <lumis/core/error.hpp>
#include <lumis/core/polarization/polarizer.hpp>
#include "support/error_text.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>

namespace {

using lumis::FilterChain;
using lumis::StokesVector;
using cplx = std::complex<double>;

double rad(double deg) { return deg * std::numbers::pi / 180.0; }

using lumis::test::contains;
using lumis::test::errorOf;

void expectStokesNear(const StokesVector& a, const StokesVector& b, double tol)
{
    EXPECT_NEAR(a.s0, b.s0, tol);
    EXPECT_NEAR(a.s1, b.s1, tol);
    EXPECT_NEAR(a.s2, b.s2, tol);
    EXPECT_NEAR(a.s3, b.s3, tol);
}

TEST(Polarizer, DoubleAngleIsExactAtMultiplesOf45)
{
    EXPECT_EQ(lumis::doubleAngle(0).cos2, 1.0);
    EXPECT_EQ(lumis::doubleAngle(45).cos2, 0.0);
    EXPECT_EQ(lumis::doubleAngle(45).sin2, 1.0);
    EXPECT_EQ(lumis::doubleAngle(90).cos2, -1.0);
    EXPECT_EQ(lumis::doubleAngle(135).sin2, -1.0);
    EXPECT_EQ(lumis::doubleAngle(-45).sin2, -1.0);
    EXPECT_EQ(lumis::doubleAngle(225).sin2, 1.0);
    EXPECT_EQ(lumis::doubleAngle(-180).cos2, 1.0);
    EXPECT_NEAR(lumis::doubleAngle(30).cos2, 0.5, 1e-15);
    EXPECT_NEAR(lumis::doubleAngle(-100).sin2, std::sin(rad(-200)), 1e-15);
}

TEST(Polarizer, MalusLawJonesAndMueller)
{
    for (double light = -90.0; light <= 180.0; light += 27.5)
        for (double axis = -180.0; axis <= 360.0; axis += 7.5) {
            const double expected = std::pow(std::cos(rad(axis - light)), 2);
            const lumis::JonesVector e{std::cos(rad(light)), std::sin(rad(light))};
            const lumis::JonesVector out = lumis::linearPolarizerJones(axis) * e;
            EXPECT_NEAR(std::norm(out.v) + std::norm(out.h), expected, 1e-12) << light << " through " << axis;
            const StokesVector s = lumis::linearPolarizerMueller(axis) * lumis::partiallyPolarized(1.0, 1.0, light);
            EXPECT_NEAR(s.s0, expected, 1e-12) << light << " through " << axis;
            if (expected > 1e-6) { // what passes is polarized along the axis
                EXPECT_NEAR(s.dolp(), 1.0, 1e-9);
                const double d = std::fmod(std::abs(s.aolpDeg() - std::fmod(axis + 360.0, 180.0)), 180.0);
                EXPECT_LT(std::min(d, 180.0 - d), 1e-6);
            }
        }
}

TEST(Polarizer, UnpolarizedLightLosesExactlyHalf)
{
    for (double axis : {0.0, 17.0, 45.0, 90.0, 133.3, -60.0}) {
        const StokesVector s = lumis::linearPolarizerMueller(axis) * lumis::unpolarized(3.0);
        EXPECT_NEAR(s.s0, 1.5, 1e-15);
        EXPECT_NEAR(s.dolp(), 1.0, 1e-12);
    }
}

TEST(Polarizer, JonesAndMuellerAgreeOnAnyLight)
{
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0), angle(-180.0, 180.0);
    for (int trial = 0; trial < 50; ++trial) {
        FilterChain chain;
        const int films = 1 + trial % 4;
        for (int i = 0; i < films; ++i)
            chain.angles_deg.push_back(angle(rng));
        // A general (elliptical) field, and circular and linear ones.
        lumis::JonesVector e{cplx(u(rng), u(rng)), cplx(u(rng), u(rng))};
        if (trial == 0)
            e = {cplx(1, 0), cplx(0, 1)};
        if (trial == 1)
            e = {cplx(0.6, 0), cplx(-0.8, 0)};
        const StokesVector in = lumis::stokesFromJones(e);
        expectStokesNear(lumis::stokesFromJones(chain.jones() * e), chain.apply(in), 1e-12);
        // The Mueller matrix that the chain's Jones matrix implies is the chain's Mueller matrix.
        const lumis::MuellerMatrix from_jones = lumis::muellerFromJones(chain.jones());
        const lumis::MuellerMatrix m = chain.mueller();
        for (int r = 0; r < 4; ++r)
            for (int c = 0; c < 4; ++c)
                EXPECT_NEAR(from_jones.m[r][c], m.m[r][c], 1e-12) << r << "," << c;
    }
    // A fully polarized field has S0² = S1² + S2² + S3², S3 = 2 Im(conj(Ev) Eh).
    const StokesVector circ = lumis::stokesFromJones({cplx(1, 0), cplx(0, 1)});
    EXPECT_NEAR(circ.s3, 2.0, 1e-15);
    EXPECT_NEAR(circ.s1, 0.0, 1e-15);
}

TEST(Polarizer, CrossedPolarizersPassNothing)
{
    const FilterChain crossed{{0.0, 90.0}};
    EXPECT_EQ(crossed.transmissionUnpolarized(), 0.0);
    EXPECT_EQ(crossed.transmissionRange().max, 0.0);
    const FilterChain tilted{{30.0, 120.0}};
    EXPECT_NEAR(tilted.transmissionUnpolarized(), 0.0, 1e-16);
    EXPECT_NEAR(tilted.transmissionRange().max, 0.0, 1e-15);
}

TEST(Polarizer, FortyFiveDegreesBetweenCrossedPolarizersPassesAnEighth)
{
    const FilterChain chain{{0.0, 45.0, 90.0}};
    EXPECT_DOUBLE_EQ(chain.transmissionUnpolarized(), 0.125);
    const lumis::TransmissionRange range = chain.transmissionRange();
    EXPECT_NEAR(range.min, 0.0, 1e-16);
    EXPECT_DOUBLE_EQ(range.max, 0.25);
    const StokesVector out = chain.apply(lumis::unpolarized(2.0));
    EXPECT_DOUBLE_EQ(out.s0, 0.25);
    EXPECT_NEAR(out.dolp(), 1.0, 1e-12);
    EXPECT_NEAR(out.aolpDeg(), 90.0, 1e-9); // leaves along the last film
    EXPECT_DOUBLE_EQ(FilterChain{}.transmissionUnpolarized(), 1.0);
    EXPECT_DOUBLE_EQ(FilterChain{}.transmissionRange().min, 1.0);
}

TEST(Polarizer, PartiallyPolarizedLightThroughChainsMatchesTheClosedForm)
{
    // Out = I/2 (1 + p cos 2(θ1 − φ)) Π cos²(θ_{i+1} − θ_i).
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> angle(-180.0, 180.0), unit(0.0, 1.0);
    for (int trial = 0; trial < 40; ++trial) {
        const double intensity = 0.1 + 10.0 * unit(rng), p = trial % 5 == 0 ? 1.0 : unit(rng), phi = angle(rng);
        FilterChain chain;
        for (int i = 0; i < 1 + trial % 4; ++i)
            chain.angles_deg.push_back(angle(rng));
        double expected = 0.5 * intensity * (1.0 + p * std::cos(2.0 * rad(chain.angles_deg[0] - phi)));
        for (std::size_t i = 1; i < chain.angles_deg.size(); ++i)
            expected *= std::pow(std::cos(rad(chain.angles_deg[i] - chain.angles_deg[i - 1])), 2);
        const StokesVector out = chain.apply(lumis::partiallyPolarized(intensity, p, phi));
        EXPECT_NEAR(out.s0, expected, 1e-12 * intensity);
        if (expected > 1e-9) {
            EXPECT_NEAR(out.dolp(), 1.0, 1e-9); // any polarizer output is fully polarized
        }
    }
}

TEST(Polarizer, TransmissionRangeIsTheExtremeOverInputAngles)
{
    for (const FilterChain& chain : {FilterChain{{10.0}}, FilterChain{{0.0, 30.0}}, FilterChain{{5.0, 70.0, 100.0}}}) {
        double lo = 1e9, hi = -1e9;
        for (double a = 0.0; a < 180.0; a += 0.01) {
            const double t = chain.apply(lumis::partiallyPolarized(1.0, 1.0, a)).s0;
            lo = std::min(lo, t);
            hi = std::max(hi, t);
        }
        const lumis::TransmissionRange range = chain.transmissionRange();
        EXPECT_NEAR(range.min, lo, 1e-8);
        EXPECT_NEAR(range.max, hi, 1e-8);
        EXPECT_NEAR(chain.transmissionUnpolarized(), 0.5 * (range.min + range.max), 1e-12);
    }
}

TEST(Polarizer, DegreeAndAngleOfPolarization)
{
    EXPECT_NEAR(lumis::partiallyPolarized(2.0, 0.3, 170.0).aolpDeg(), 170.0, 1e-9);
    EXPECT_NEAR(lumis::partiallyPolarized(2.0, 0.3, -10.0).aolpDeg(), 170.0, 1e-9);
    EXPECT_NEAR(lumis::partiallyPolarized(2.0, 0.3, 179.999).aolpDeg(), 179.999, 1e-9);
    EXPECT_EQ(lumis::partiallyPolarized(2.0, 0.3, 180.0).aolpDeg(), 0.0);
    EXPECT_NEAR(lumis::partiallyPolarized(2.0, 0.3, 0.001).aolpDeg(), 0.001, 1e-9);
    EXPECT_NEAR(lumis::partiallyPolarized(2.0, 0.3, 77.0).dolp(), 0.3, 1e-15);
    const double below_zero = StokesVector{1.0, 1.0, -1e-17, 0.0}.aolpDeg(); // a hair below 180
    EXPECT_GE(below_zero, 0.0);
    EXPECT_LT(below_zero, 180.0);
    EXPECT_EQ((StokesVector{0.0, 0.0, 0.0, 0.0}.dolp()), 0.0);
    EXPECT_EQ((StokesVector{-1.0, 0.5, 0.0, 0.0}.dolp()), 0.0);
    EXPECT_TRUE(std::isnan((StokesVector{1.0, std::nan(""), 0.0, 0.0}.dolp())));
}

TEST(Polarizer, PartiallyPolarizedRejectsImpossibleLight)
{
    EXPECT_TRUE(contains(errorOf([] { lumis::partiallyPolarized(1.0, 1.5, 0.0); }), "1.5"));
    EXPECT_TRUE(contains(errorOf([] { lumis::partiallyPolarized(1.0, -0.1, 0.0); }), "[0, 1]"));
    EXPECT_TRUE(contains(errorOf([] { lumis::partiallyPolarized(1.0, std::nan(""), 0.0); }), "[0, 1]"));
    EXPECT_TRUE(contains(errorOf([] { lumis::partiallyPolarized(-1.0, 0.5, 0.0); }), "intensity"));
    EXPECT_TRUE(contains(errorOf([] { lumis::partiallyPolarized(INFINITY, 0.5, 0.0); }), "intensity"));
    EXPECT_TRUE(contains(errorOf([] { lumis::partiallyPolarized(1.0, 0.5, std::nan("")); }), "angle"));
}

TEST(Polarizer, ParsesFilterChains)
{
    EXPECT_EQ(lumis::parseFilterChain("0,45,90").angles_deg, (std::vector<double>{0.0, 45.0, 90.0}));
    EXPECT_EQ(lumis::parseFilterChain(" 0 , -45.5,+90 ").angles_deg, (std::vector<double>{0.0, -45.5, 90.0}));
    EXPECT_EQ(lumis::parseFilterChain("30").angles_deg, (std::vector<double>{30.0}));
    EXPECT_DOUBLE_EQ(lumis::parseFilterChain("0,45,90").transmissionUnpolarized(), 0.125);
}

TEST(Polarizer, FilterChainErrorsNameTheBadText)
{
    const std::string empty = errorOf([] { lumis::parseFilterChain("  "); });
    EXPECT_TRUE(contains(empty, "is empty")) << empty;
    EXPECT_TRUE(contains(empty, "e.g. 0,45,90")) << empty;
    const std::string word = errorOf([] { lumis::parseFilterChain("0,abc,90"); });
    EXPECT_TRUE(contains(word, "filter chain '0,abc,90'")) << word;
    EXPECT_TRUE(contains(word, "'abc' is not an angle")) << word;
    const std::string missing = errorOf([] { lumis::parseFilterChain("0,,90"); });
    EXPECT_TRUE(contains(missing, "angle 2 is missing")) << missing;
    EXPECT_TRUE(contains(errorOf([] { lumis::parseFilterChain("0,45,"); }), "angle 3 is missing"));
    EXPECT_TRUE(contains(errorOf([] { lumis::parseFilterChain("45deg"); }), "'45deg' is not an angle"));
    EXPECT_TRUE(contains(errorOf([] { lumis::parseFilterChain("0,nan"); }), "'nan' is not an angle"));
    EXPECT_TRUE(contains(errorOf([] { lumis::parseFilterChain("1e999"); }), "'1e999' is not an angle"));
    EXPECT_TRUE(contains(errorOf([] { lumis::parseFilterChain("0;45"); }), "'0;45' is not an angle"));
}

} // namespace
