// The shadow maps' fit (nodes/detail/shadow_fit.hpp), without GL: every caster corner lies inside
// the map with the penumbra margin around it, the depth range reaches the receivers under the
// casters and not the far end of a huge catcher, a positioned light's frustum holds the casters.
#include <lumis/scene/nodes/detail/shadow_fit.hpp>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include <array>
#include <cmath>
#include <stdexcept>

namespace {

using lumis::detail::ShadowFit;
using lumis::detail::ShadowLight;
using lumis::detail::WorldBox;

WorldBox box(glm::dvec3 min, glm::dvec3 max) { return {min, max, true}; }

glm::dvec3 fromDegrees(double azimuth, double elevation)
{
    const double az = glm::radians(azimuth), el = glm::radians(elevation);
    return {std::sin(az) * std::cos(el), std::cos(az) * std::cos(el), std::sin(el)};
}

std::array<glm::dvec3, 8> cornersOf(const WorldBox& b)
{
    std::array<glm::dvec3, 8> c;
    for (int i = 0; i < 8; ++i)
        c[static_cast<std::size_t>(i)] = {(i & 1) ? b.max.x : b.min.x, (i & 2) ? b.max.y : b.min.y, (i & 4) ? b.max.z : b.min.z};
    return c;
}

// A world point in the fit's normalised device coordinates.
glm::dvec3 ndc(const ShadowFit& fit, const glm::dvec3& p)
{
    const glm::dvec4 c = fit.projection * fit.view * glm::dvec4(p, 1.0);
    return glm::dvec3(c) / c.w;
}

const WorldBox kCasters = box({0.15, 0.35, 0.0}, {0.45, 0.65, 0.3}); // the sample's sphere, about
const WorldBox kCatcher = box({-3.0, -3.0, 0.0}, {3.0, 3.0, 0.0});   // a 6 m floor

TEST(ShadowFit, TheBoxHoldsEveryCasterCornerWithThePenumbraMargin)
{
    for (const double theta_deg : {0.0, 0.5, 1.89, 5.0})
        for (const auto& [azimuth, elevation] : {std::pair{30.0, 50.0}, std::pair{-100.0, 35.0}, std::pair{0.0, 90.0},
                                                 std::pair{170.0, 12.0}}) {
            SCOPED_TRACE(testing::Message() << "theta " << theta_deg << " az " << azimuth << " el " << elevation);
            ShadowLight light;
            light.direction = fromDegrees(azimuth, elevation);
            light.angular_radius = glm::radians(theta_deg);
            const ShadowFit fit = lumis::detail::fitDirectional(kCasters, kCatcher, light, 1024);
            EXPECT_FALSE(fit.perspective);
            // The deepest receiver under the casters: a corner's ray down to the floor z = 0.
            double h_max = 0.0;
            for (const glm::dvec3& p : cornersOf(kCasters))
                h_max = std::max(h_max, p.z / light.direction.z);
            // Each corner, moved across the light by the penumbra's half-width, is inside in x, y
            // (NDC within ±1), and the corner's depth is inside the depth range.
            const double margin = fit.penumbra_margin;
            EXPECT_GE(margin, 0.3 / light.direction.z * std::tan(light.angular_radius) - 1e-9);
            const glm::dvec3 across_x = glm::normalize(glm::cross(std::abs(light.direction.z) < 0.99 ? glm::dvec3(0, 0, 1)
                                                                                                    : glm::dvec3(0, 1, 0),
                                                                  light.direction));
            const glm::dvec3 across_y = glm::cross(light.direction, across_x);
            for (const glm::dvec3& p : cornersOf(kCasters))
                for (const glm::dvec3& offset : {across_x, -across_x, across_y, -across_y}) {
                    const glm::dvec3 q = ndc(fit, p + offset * margin);
                    EXPECT_LE(std::abs(q.x), 1.0);
                    EXPECT_LE(std::abs(q.y), 1.0);
                    EXPECT_GT(q.z, -1.0);
                    EXPECT_LT(q.z, 1.0);
                }
            // It reaches the floor under the casters…
            for (const glm::dvec3& p : cornersOf(kCasters)) {
                const glm::dvec3 floor_point = p - light.direction * (p.z / light.direction.z);
                EXPECT_LE(ndc(fit, floor_point).z, 1.0 + 1e-9);
            }
            // …and is fitted to the casters, not to the 6 m floor: at most the casters' extent
            // plus the margins (for a low light the casters' shadow is long, not the box).
            EXPECT_LT(fit.half_extent, 0.5 * std::sqrt(3.0) * 0.3 + margin + 0.01);
            const glm::dvec3 l = light.direction;
            const double casters_depth = 0.3 * (std::abs(l.x) + std::abs(l.y) + std::abs(l.z)); // the cube along l
            EXPECT_LT(fit.far_m, (casters_depth + h_max) * 1.02 + 0.02 + 1e-9);
        }
}

TEST(ShadowFit, ADirectionalMapWithoutReceiversEndsBelowTheCasters)
{
    ShadowLight light;
    light.direction = {0.0, 0.0, 1.0};
    const ShadowFit fit = lumis::detail::fitDirectional(kCasters, {}, light, 2048);
    EXPECT_NEAR(fit.far_m, 0.3 + 0.02, 1e-9);
    EXPECT_NEAR(fit.half_extent, 0.15 / (1.0 - 4.0 / 2048.0), 1e-9);
    EXPECT_DOUBLE_EQ(fit.source, 0.0);
}

TEST(ShadowFit, APositionedLightsFrustumHoldsTheCasters)
{
    for (const glm::dvec3 position : {glm::dvec3(0.3, 0.5, 2.0), glm::dvec3(-1.5, 0.2, 1.2), glm::dvec3(0.3, 0.5, 0.5)}) {
        SCOPED_TRACE(testing::Message() << "light at " << position.x << ", " << position.y << ", " << position.z);
        ShadowLight light;
        light.positioned = true;
        light.position = position;
        light.angular_radius = glm::radians(2.0);
        const ShadowFit fit = lumis::detail::fitPositioned(kCasters, kCatcher, light, 1024);
        EXPECT_TRUE(fit.perspective);
        const glm::dvec3 centre = 0.5 * (kCasters.min + kCasters.max);
        EXPECT_NEAR(fit.source, glm::length(centre - position) * std::tan(light.angular_radius), 1e-12);
        light.distance = 1.82; // seen from the panorama 1.82 m away: R = 1.82·tanθ
        EXPECT_NEAR(lumis::detail::fitPositioned(kCasters, kCatcher, light, 1024).source,
                    1.82 * std::tan(light.angular_radius), 1e-12);
        for (const glm::dvec3& p : cornersOf(kCasters)) {
            const glm::dvec3 q = ndc(fit, p);
            EXPECT_LT(std::abs(q.x), 1.0);
            EXPECT_LT(std::abs(q.y), 1.0);
            EXPECT_GT(q.z, -1.0);
            EXPECT_LT(q.z, 1.0);
            // The floor point behind the corner, seen from the light, is within the depth range.
            if (p.z < position.z) {
                const glm::dvec3 floor_point = position + (p - position) * (position.z / (position.z - p.z));
                if (std::abs(floor_point.x) <= 3.0 && std::abs(floor_point.y) <= 3.0) {
                    EXPECT_LE(ndc(fit, floor_point).z, 1.0 + 1e-9);
                }
            }
        }
    }
}

TEST(ShadowFit, BadInputIsRefusedByName)
{
    ShadowLight light;
    EXPECT_THROW(lumis::detail::fitDirectional({}, kCatcher, light, 1024), std::invalid_argument);
    light.direction = {0.0, 0.0, 2.0};
    try {
        lumis::detail::fitDirectional(kCasters, kCatcher, light, 1024);
        FAIL() << "a direction of length 2 was taken";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("light direction"), std::string::npos) << e.what();
    }
    WorldBox inverted = box({1.0, 0.0, 0.0}, {0.0, 1.0, 1.0});
    EXPECT_THROW(lumis::detail::fitPositioned(inverted, kCatcher, light, 1024), std::invalid_argument);
}

} // namespace
