// The light estimate's bindings: estimate.get/lights/main_light/total_irradiance/ready/sh, the
// light tables and sh:irradiance(normal) against shIrradiance of the estimate's ambient SH.
#include "test_bind_support.hpp"

#include <lumis/core/environment/spherical_harmonics.hpp>

#include <gtest/gtest.h>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include <cmath>
#include <cstdio>

namespace {

using namespace lumis;
using lumis::test::errorsOf;
using lumis::test::printed;
using lumis::test::ScriptScene;

Light light(int id, glm::dvec3 direction, double irradiance)
{
    Light l;
    l.id = id;
    l.direction = glm::normalize(direction);
    l.azimuth_deg = glm::degrees(std::atan2(l.direction.x, l.direction.y));
    l.elevation_deg = glm::degrees(std::asin(l.direction.z));
    l.color = {1.0, 0.9, 0.7};
    l.intensity = 40.0 * irradiance;
    l.irradiance = irradiance;
    l.irradiance_rgb = glm::dvec3(irradiance);
    l.shadow_softness = 0.25;
    l.angular_radius_deg = 3.5;
    return l;
}

LightEstimate twoLamps()
{
    LightEstimate e;
    e.lights = {light(7, {0, 1, 1}, 2.0), light(9, {-1, 0, 0.2}, 0.5)};
    e.total_irradiance = 6.5;
    e.timestamp_s = 1.25;
    // An ambient SH with a non-trivial band 1 and 2 so the evaluation checks the whole series.
    for (int k = 0; k < 9; ++k)
        e.ambient_sh.coefficients[static_cast<std::size_t>(k)] = glm::dvec3(0.3 - 0.02 * k, 0.2 + 0.01 * k,
                                                                            0.1 + 0.03 * (k % 3));
    e.sh = e.ambient_sh;
    e.sh.coefficients[0] += glm::dvec3(1.0);
    return e;
}

std::string format(const char* pattern, double a, double b, double c)
{
    char text[128];
    std::snprintf(text, sizeof text, pattern, a, b, c);
    return text;
}

TEST(BindEstimate, BeforeTheFirstEstimate)
{
    ScriptScene s;
    s.add("probe", s.write("probe.lua", R"(return { on_start = function(self)
        local e = estimate.get()
        print(e.state, #e.lights, e.main_light == nil, estimate.main_light() == nil, estimate.ready(), estimate.total_irradiance())
    end })"));
    BehaviourHost host(s.doc);
    host.update(0.1);
    ASSERT_EQ(host.errors().size(), 0u) << errorsOf(host);
    ASSERT_EQ(printed(host).size(), 1u);
    EXPECT_EQ(printed(host)[0], "none\t0\ttrue\ttrue\tfalse\t0.0");
}

TEST(BindEstimate, LightsMainLightAndTotals)
{
    ScriptScene s;
    s.add("probe", s.write("probe.lua", R"(return { on_start = function(self)
        local e = estimate.get()
        print(e.state, #e.lights, e.total_irradiance, e.timestamp, estimate.ready())
        local m = estimate.main_light()
        print(m.id, m.irradiance, m.intensity, m.softness, m.angular_radius, m.saturated, m.colour.g, m.irradiance_rgb.b)
        print(string.format("%.6f %.6f %.6f %.4f %.4f", m.direction.x, m.direction.y, m.direction.z, m.azimuth, m.elevation))
        local second = estimate.lights()[2]
        print(second.id, e.main_light.id, e.lights[2].id, estimate.total_irradiance())
    end })"));
    BehaviourHost host(s.doc);
    host.setEstimate(twoLamps());
    host.update(0.1);
    ASSERT_EQ(host.errors().size(), 0u) << errorsOf(host);
    const std::vector<std::string> lines = printed(host);
    ASSERT_EQ(lines.size(), 4u);
    EXPECT_EQ(lines[0], "ok\t2\t6.5\t1.25\ttrue");
    EXPECT_EQ(lines[1], "7\t2.0\t80.0\t0.25\t3.5\tfalse\t0.9\t2.0");
    const glm::dvec3 d = glm::normalize(glm::dvec3(0, 1, 1));
    EXPECT_EQ(lines[2], format("%.6f %.6f %.6f", d.x, d.y, d.z) + " 0.0000 45.0000");
    EXPECT_EQ(lines[3], "9\t7\t9\t6.5");
}

TEST(BindEstimate, ShIrradianceEvaluatesTheAmbientSh)
{
    ScriptScene s;
    s.add("probe", s.write("probe.lua", R"(return { on_start = function(self)
        local sh = estimate.sh()
        for _, n in ipairs({{0, 0, 1}, {1, 0, 0}, {0, -1, 0}, {1, 2, -2}}) do
            local e = sh:irradiance(n)
            print(string.format("%.12g %.12g %.12g", e.r, e.g, e.b))
        end
        local full = estimate.get().full_sh:irradiance(0, 0, 1)
        print(string.format("%.12g %.12g %.12g", full.r, full.g, full.b))
        local r = estimate.get().sh:radiance({x = 0, y = 0, z = 2})
        print(string.format("%.12g %.12g %.12g", r.r, r.g, r.b))
        sh:irradiance(0, 0, 0)
    end })"));
    const LightEstimate e = twoLamps();
    BehaviourHost host(s.doc);
    host.setEstimate(e);
    host.update(0.1);
    const std::vector<std::string> lines = printed(host);
    ASSERT_EQ(lines.size(), 6u) << errorsOf(host);
    const glm::dvec3 normals[] = {{0, 0, 1}, {1, 0, 0}, {0, -1, 0}, glm::normalize(glm::dvec3(1, 2, -2))};
    for (int k = 0; k < 4; ++k) {
        const glm::dvec3 want = shIrradiance(e.ambient_sh, normals[k]);
        EXPECT_EQ(lines[static_cast<std::size_t>(k)], format("%.12g %.12g %.12g", want.r, want.g, want.b)) << k;
    }
    const glm::dvec3 full = shIrradiance(e.sh, {0, 0, 1});
    EXPECT_EQ(lines[4], format("%.12g %.12g %.12g", full.r, full.g, full.b));
    const glm::dvec3 radiance = shRadiance(e.ambient_sh, {0, 0, 1});
    EXPECT_EQ(lines[5], format("%.12g %.12g %.12g", radiance.r, radiance.g, radiance.b));
    // A zero normal is the script's error.
    ASSERT_EQ(host.errors().size(), 1u);
    EXPECT_NE(host.errors()[0].text.find("bad argument #2 to 'sh:irradiance' (a non-zero direction expected)"), std::string::npos)
        << errorsOf(host);
}

TEST(BindEstimate, TheEstimateIsReadOnlyAndEachCallGetsAFreshTable)
{
    ScriptScene s;
    s.add("probe", s.write("probe.lua", R"(return { on_start = function(self)
        local e = estimate.get()
        e.lights[1].irradiance = 1000
        e.total_irradiance = -1
        print(estimate.main_light().irradiance, estimate.total_irradiance())
    end })"));
    BehaviourHost host(s.doc);
    host.setEstimate(twoLamps());
    host.update(0.1);
    ASSERT_EQ(printed(host).size(), 1u) << errorsOf(host);
    EXPECT_EQ(printed(host)[0], "2.0\t6.5");
}

} // namespace
