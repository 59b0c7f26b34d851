// The Fresnel equations against their closed forms: normal incidence, Brewster's angle, grazing
// incidence, energy conservation, the sin/tan form, total internal reflection (n < 1) and its
// phase; the reflection's Stokes vector seen through an analyser; the geometry that puts a floor's
// s direction at 90°; and the errors.
#include <lumis/core/error.hpp>
#include <lumis/core/polarization/fresnel.hpp>
#include <lumis/core/sphere/equirect.hpp>
#include "support/error_text.hpp"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

namespace {

using lumis::fresnelReflectance;
using lumis::FresnelReflectance;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

double rad(double deg) { return deg * std::numbers::pi / 180.0; }
double deg(double r) { return r * 180.0 / std::numbers::pi; }

using lumis::test::contains;
using lumis::test::errorOf;

TEST(Fresnel, NormalIncidence)
{
    for (double n : {1.33, 1.5, 2.42, 0.5, 1.0 / 1.5}) {
        const FresnelReflectance f = fresnelReflectance(n, 0.0);
        const double r = (n - 1.0) / (n + 1.0);
        EXPECT_NEAR(f.Rs, r * r, 1e-15) << n;
        EXPECT_NEAR(f.Rp, r * r, 1e-15) << n;
        EXPECT_NEAR(f.rs.real(), -r, 1e-15) << n;
        EXPECT_NEAR(f.rp.real(), r, 1e-15) << n;
        EXPECT_EQ(f.dolp(), 0.0) << n;
        EXPECT_NEAR(f.unpolarized(), r * r, 1e-15);
    }
    EXPECT_NEAR(fresnelReflectance(1.5, 0.0).Rs, 0.04, 1e-15); // glass: 4 %
}

TEST(Fresnel, BrewstersAngleReflectsNoP)
{
    for (double n : {1.33, 1.5, 2.42, 1.0 / 1.5}) {
        const double brewster = lumis::brewsterAngleDeg(n);
        EXPECT_NEAR(brewster, deg(std::atan(n)), 1e-12);
        const FresnelReflectance f = fresnelReflectance(n, brewster);
        EXPECT_NEAR(f.Rp, 0.0, 1e-28) << n;
        EXPECT_NEAR(f.dolp(), 1.0, 1e-12) << n;
        EXPECT_NEAR(lumis::reflectedDegreeOfPolarization(n, brewster), 1.0, 1e-12);
        // θi + θt = 90° there, so rs = −sin(θi − θt) = (1 − n²)/(1 + n²).
        EXPECT_NEAR(f.Rs, std::pow((n * n - 1.0) / (n * n + 1.0), 2), 1e-14) << n;
        EXPECT_LT(lumis::reflectedDegreeOfPolarization(n, brewster - 2.0), 0.999);
        EXPECT_LT(lumis::reflectedDegreeOfPolarization(n, brewster + 2.0), 0.999);
    }
    EXPECT_NEAR(lumis::brewsterAngleDeg(1.5), 56.3099, 1e-4);
}

TEST(Fresnel, GrazingIncidenceReflectsEverythingUnpolarized)
{
    const FresnelReflectance f = fresnelReflectance(1.5, 90.0);
    EXPECT_EQ(f.Rs, 1.0);
    EXPECT_EQ(f.Rp, 1.0);
    EXPECT_EQ(f.dolp(), 0.0);
    EXPECT_EQ(f.Ts + f.Tp, 0.0);
    double last_r = 0.0, last_dolp = 1.0;
    for (double a : {80.0, 89.0, 89.9, 89.99, 89.999}) {
        const FresnelReflectance g = fresnelReflectance(1.5, a);
        EXPECT_GT(g.unpolarized(), last_r) << a;
        EXPECT_LT(g.dolp(), last_dolp) << a;
        last_r = g.unpolarized();
        last_dolp = g.dolp();
    }
    EXPECT_GT(last_r, 0.9998);
    EXPECT_LT(last_dolp, 1e-4);
}

TEST(Fresnel, EnergyIsConserved)
{
    for (double n : {1.2, 1.5, 2.42, 0.75, 1.0 / 1.5})
        for (double a = 0.0; a <= 90.0; a += 0.5) {
            const FresnelReflectance f = fresnelReflectance(n, a);
            EXPECT_NEAR(f.Rs + f.Ts, 1.0, 1e-12) << n << " at " << a;
            EXPECT_NEAR(f.Rp + f.Tp, 1.0, 1e-12) << n << " at " << a;
            EXPECT_GE(f.Rs, f.Rp - 1e-15) << n << " at " << a; // s always reflects more
        }
}

TEST(Fresnel, MatchesTheSineAndTangentForm)
{
    for (double n : {1.33, 1.5, 2.0})
        for (double a = 1.0; a < 90.0; a += 3.7) {
            const double ti = rad(a), tt = std::asin(std::sin(ti) / n);
            const FresnelReflectance f = fresnelReflectance(n, a);
            EXPECT_NEAR(f.rs.real(), -std::sin(ti - tt) / std::sin(ti + tt), 1e-12) << a;
            EXPECT_NEAR(f.rp.real(), std::tan(ti - tt) / std::tan(ti + tt), 1e-12) << a;
            EXPECT_EQ(f.rs.imag(), 0.0);
        }
}

TEST(Fresnel, TotalInternalReflection)
{
    const double n = 1.0 / 1.5; // inside glass, towards air
    ASSERT_TRUE(lumis::criticalAngleDeg(n).has_value());
    const double critical = *lumis::criticalAngleDeg(n);
    EXPECT_NEAR(critical, 41.8103, 1e-4);
    EXPECT_FALSE(lumis::criticalAngleDeg(1.5).has_value());
    EXPECT_FALSE(fresnelReflectance(n, critical - 0.5).total_internal_reflection);
    EXPECT_LT(fresnelReflectance(n, critical - 0.5).unpolarized(), 0.9);
    EXPECT_GT(fresnelReflectance(n, critical - 1e-9).unpolarized(), 0.999); // continuous at the critical angle
    for (double a : {critical + 1e-6, 45.0, 60.0, 89.0, 90.0}) {
        const FresnelReflectance f = fresnelReflectance(n, a);
        EXPECT_TRUE(f.total_internal_reflection) << a;
        EXPECT_EQ(f.Rs, 1.0);
        EXPECT_EQ(f.Rp, 1.0);
        EXPECT_NEAR(std::abs(f.rs), 1.0, 1e-12);
        EXPECT_NEAR(std::abs(f.rp), 1.0, 1e-12);
        EXPECT_EQ(f.Ts + f.Tp, 0.0);
        EXPECT_EQ(f.dolp(), 0.0);
        // Phase of s: tan(δs/2) = √(sin²θ − n²) / cos θ.
        const double si = std::sin(rad(a)), ci = std::cos(rad(a));
        if (a < 90.0) {
            EXPECT_NEAR(std::abs(std::arg(f.rs)), 2.0 * std::atan(std::sqrt(si * si - n * n) / ci), 1e-9) << a;
        }
    }
}

TEST(Fresnel, NoInterfaceReflectsNothing)
{
    for (double a : {0.0, 45.0, 90.0}) {
        const FresnelReflectance f = fresnelReflectance(1.0, a);
        EXPECT_EQ(f.unpolarized(), 0.0);
        EXPECT_EQ(f.Ts, 1.0);
        EXPECT_EQ(f.dolp(), 0.0);
    }
}

TEST(Fresnel, ReflectedStokesThroughAnAnalyser)
{
    // Through an analyser along the s direction the reflection of I is I·Rs/2, along p I·Rp/2.
    for (double s_dir : {0.0, 90.0, 30.0, 171.0})
        for (double a : {10.0, 40.0, 56.31, 75.0}) {
            const FresnelReflectance f = fresnelReflectance(1.5, a);
            const lumis::StokesVector s = lumis::reflectedStokes(2.0, 1.5, a, s_dir);
            EXPECT_NEAR(s.s0, f.Rs + f.Rp, 1e-14);
            EXPECT_NEAR(s.dolp(), f.dolp(), 1e-12);
            EXPECT_EQ(s.s3, 0.0);
            EXPECT_NEAR((lumis::linearPolarizerMueller(s_dir) * s).s0, f.Rs, 1e-14);
            EXPECT_NEAR((lumis::linearPolarizerMueller(s_dir + 90.0) * s).s0, f.Rp, 1e-14);
            if (f.dolp() > 1e-6) {
                const double d = std::abs(s.aolpDeg() - s_dir);
                EXPECT_LT(std::min(d, 180.0 - d), 1e-6);
            }
        }
    const lumis::StokesVector floor = lumis::reflectedStokes(1.0, 1.5, lumis::brewsterAngleDeg(1.5), 90.0);
    EXPECT_NEAR(floor.s1, -floor.s0, 1e-15); // horizontal, fully polarized
    EXPECT_NEAR(floor.s2, 0.0, 1e-15);
    EXPECT_EQ(lumis::reflectedStokes(0.0, 1.5, 30.0, 0.0).s0, 0.0);
}

TEST(Fresnel, LocalFrameFollowsThePanorama)
{
    // Horizontal = towards increasing column, vertical = towards the row above, both ⟂ the direction.
    const int w = 512, h = 256;
    for (int j : {0, 3, 100, 128, 200, 255})
        for (int i : {0, 1, 130, 256, 400, 511}) {
            const glm::dvec3 d = lumis::equirect::directionFromPixel(i, j, w, h);
            const lumis::LocalPolarizationFrame f = lumis::localPolarizationFrame(d);
            const glm::dvec3 right = glm::normalize(lumis::equirect::directionFromPixel(i + 1e-4, j, w, h) - d);
            const glm::dvec3 up = glm::normalize(lumis::equirect::directionFromPixel(i, j - 1e-4, w, h) - d);
            EXPECT_GT(glm::dot(f.horizontal, right), 1.0 - 1e-6) << i << "," << j;
            EXPECT_GT(glm::dot(f.vertical, up), 1.0 - 1e-6) << i << "," << j;
            EXPECT_NEAR(glm::dot(f.vertical, d), 0.0, 1e-12);
            EXPECT_NEAR(glm::dot(f.horizontal, d), 0.0, 1e-12);
            EXPECT_NEAR(glm::length(f.vertical), 1.0, 1e-12);
        }
    const lumis::LocalPolarizationFrame pole = lumis::localPolarizationFrame({0.0, 0.0, 1.0});
    EXPECT_NEAR(glm::dot(pole.vertical, glm::dvec3(0.0, -1.0, 0.0)), 1.0, 1e-12); // azimuth 0's limit
}

TEST(Fresnel, ReflectionGeometry)
{
    // A horizontal floor: s is horizontal (90°) wherever the reflection is seen.
    for (double az : {-170.0, -90.0, 0.0, 33.0, 120.0})
        for (double el : {-5.0, -30.0, -60.0, -89.0}) {
            const glm::dvec3 d = lumis::equirect::directionFromAngles(rad(az), rad(el));
            const lumis::ReflectionGeometry g = lumis::reflectionGeometry(d * 3.0, {0.0, 0.0, 1.0});
            EXPECT_NEAR(g.incidence_deg, 90.0 + el, 1e-9);
            EXPECT_NEAR(std::abs(g.s_direction_deg - 90.0), 0.0, 1e-9) << az << "," << el;
        }
    // A wall ahead (normal towards the camera) seen 20° to the side: s is vertical (0°).
    const lumis::ReflectionGeometry wall =
        lumis::reflectionGeometry(lumis::equirect::directionFromAngles(rad(20.0), 0.0), {0.0, -1.0, 0.0});
    EXPECT_NEAR(wall.incidence_deg, 20.0, 1e-9);
    EXPECT_NEAR(std::min(wall.s_direction_deg, 180.0 - wall.s_direction_deg), 0.0, 1e-9);
    // A tilted surface straight ahead: s = d × n = (1, 0, 1)/√2 in (right, ahead, up): 45°.
    const lumis::ReflectionGeometry tilted = lumis::reflectionGeometry({0.0, 1.0, 0.0}, {-1.0, -1.0, 1.0});
    EXPECT_NEAR(tilted.incidence_deg, deg(std::acos(1.0 / std::sqrt(3.0))), 1e-9);
    EXPECT_NEAR(tilted.s_direction_deg, 45.0, 1e-9);
    EXPECT_EQ(lumis::reflectionGeometry({0.0, 1.0, 0.0}, {0.0, -1.0, 0.0}).s_direction_deg, 0.0); // normal incidence
    EXPECT_TRUE(contains(errorOf([] { lumis::reflectionGeometry({0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}); }), "view direction"));
    EXPECT_TRUE(contains(errorOf([] { lumis::reflectionGeometry({0.0, 1.0, 0.0}, {0.0, NAN, 1.0}); }), "surface normal"));
}

TEST(Fresnel, Errors)
{
    for (double n : {0.0, -1.5, kNaN, kInf}) {
        const std::string e = errorOf([n] { fresnelReflectance(n, 10.0); });
        EXPECT_TRUE(contains(e, "refractive index")) << e;
        EXPECT_TRUE(contains(e, "> 0")) << e;
        EXPECT_TRUE(contains(errorOf([n] { lumis::brewsterAngleDeg(n); }), "Brewster's angle: refractive index"));
        EXPECT_TRUE(contains(errorOf([n] { lumis::criticalAngleDeg(n); }), "critical angle: refractive index"));
        EXPECT_TRUE(contains(errorOf([n] { lumis::reflectedDegreeOfPolarization(n, 10.0); }), "refractive index"));
    }
    for (double a : {-1.0, 90.5, 180.0, kNaN}) {
        const std::string e = errorOf([a] { fresnelReflectance(1.5, a); });
        EXPECT_TRUE(contains(e, "angle of incidence")) << e;
        EXPECT_TRUE(contains(e, "[0, 90]")) << e;
    }
    EXPECT_TRUE(contains(errorOf([] { lumis::reflectedStokes(-1.0, 1.5, 10.0, 0.0); }), "incident intensity"));
    EXPECT_TRUE(contains(errorOf([] { lumis::reflectedStokes(NAN, 1.5, 10.0, 0.0); }), "incident intensity"));
    EXPECT_TRUE(contains(errorOf([] { lumis::reflectedStokes(1.0, 1.5, 10.0, INFINITY); }), "s direction"));
    EXPECT_TRUE(contains(errorOf([] { lumis::reflectedStokes(1.0, -2.0, 10.0, 0.0); }), "refractive index"));
}

} // namespace
