// The light/ambient split of LightEstimate: ambient_sh is the map without its detected lights,
// so ambient + the lights as direct lights adds up to the map, counting nothing twice.
#include <lumis/core/environment/spherical_harmonics.hpp>
#include <lumis/core/lights/detect_incident_lights.hpp>
#include <lumis/core/sphere/equirect.hpp>
#include "support/synthetic_panorama.hpp"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <cmath>
#include <random>

namespace {

using lumis::test::directionFromDegrees;

constexpr double kY00 = 0.282095;

lumis::Panorama roomWithLamps(lumis::test::Background background)
{
    lumis::test::SyntheticScene s;
    s.width = 1024;
    s.background_kind = background;
    s.background = {0.5, 0.5, 0.5};
    s.lights = {{directionFromDegrees(40.0, 35.0), 3.0, {300, 250, 200}},
                {directionFromDegrees(-120.0, 10.0), 1.5, {100, 150, 300}}};
    return lumis::test::renderSyntheticPanorama(s);
}

TEST(AmbientSh, UniformRoomWithoutItsLampsIsUniform)
{
    const lumis::LightEstimate est = lumis::detectIncidentLights(roomWithLamps(lumis::test::Background::Uniform));
    ASSERT_EQ(est.lights.size(), 2u);
    const double l00 = 0.5 * kY00 * 4.0 * lumis::equirect::kPi;
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(est.ambient_sh.coefficients[0][c], l00, 0.005 * l00);
        for (std::size_t k = 1; k < 9; ++k)
            EXPECT_NEAR(est.ambient_sh.coefficients[k][c], 0.0, 0.005 * l00) << k;
    }
    // The whole map's SH does hold the lamps: its L00 is larger by their excess irradiance.
    double excess = 0.0;
    for (const lumis::Light& l : est.lights)
        excess += l.irradiance_rgb.r - 0.5 * l.solid_angle_sr;
    EXPECT_NEAR(est.sh.coefficients[0].r - est.ambient_sh.coefficients[0].r, excess * kY00, 0.01 * excess * kY00);
}

TEST(AmbientSh, AmbientPlusDirectLightsGivesTheMapsIrradiance)
{
    const lumis::Panorama pano = roomWithLamps(lumis::test::Background::Textured);
    const lumis::LightEstimate est = lumis::detectIncidentLights(pano);
    ASSERT_EQ(est.lights.size(), 2u);
    // Brute-force irradiance of the map for a few normals, against ambient SH + the lights as
    // distant lights of their measured excess (each disc replaced by the background around it).
    std::mt19937 rng(5);
    std::normal_distribution<double> n;
    double worst = 0.0;
    for (int k = 0; k < 24; ++k) {
        const glm::dvec3 normal = glm::normalize(glm::dvec3(n(rng), n(rng), n(rng)));
        glm::dvec3 brute(0.0);
        for (int j = 0; j < pano.height(); ++j) {
            const double d_omega = lumis::equirect::pixelSolidAngle(j, pano.width(), pano.height());
            for (int i = 0; i < pano.width(); ++i) {
                const double c = glm::dot(normal, lumis::equirect::directionFromPixel(i, j, pano.width(), pano.height()));
                if (c <= 0.0)
                    continue;
                const cv::Vec3f p = pano.rgb.at<cv::Vec3f>(j, i);
                brute += glm::dvec3(p[0], p[1], p[2]) * (c * d_omega);
            }
        }
        glm::dvec3 split = lumis::shIrradiance(est.ambient_sh, normal);
        for (const lumis::Light& l : est.lights) {
            const glm::dvec3 background = glm::dvec3(0.5) * l.solid_angle_sr; // what the disc hides
            split += (l.irradiance_rgb - background) * std::max(0.0, glm::dot(normal, l.direction));
        }
        worst = std::max(worst, glm::length(split - brute) / glm::length(brute));
    }
    // What is left is the order-2 truncation of a smooth textured room (the lamps, which order 2
    // cannot represent, are no longer in the harmonics).
    RecordProperty("worst_relative_error", std::to_string(worst));
    EXPECT_LT(worst, 0.03);
}

} // namespace
