// False-light rejection on a physically built room (tests/support/polarized_scene.hpp): without
// polarization the floor's mirror images of the lamps are lights; with four polarized captures
// they are rejected (reason, DoLP and AoLP as Fresnel says) and every lamp is kept. The noise
// floor scales with the signal, saturated regions are uncertain, rejected energy returns to the
// ambient, near-normal reflections are a documented limit, the thesis' filter chain keeps a white
// wall out, and bad input gets clear errors.
#include <lumis/core/error.hpp>
#include <lumis/core/lights/detect_incident_lights.hpp>
#include <lumis/core/polarization/false_light.hpp>
#include <lumis/core/polarization/fresnel.hpp>
#include <lumis/core/sphere/equirect.hpp>
#include "support/polarized_scene.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace {

using namespace lumis::test;

const std::vector<double> kFourAngles{0.0, 45.0, 90.0, 135.0};

PolarizedRoom twoLampRoom()
{
    PolarizedRoom room;
    room.width = 1024;
    // Incidence 40° (DoLP 0.50) and 60° (DoLP 0.98, near Brewster's 56.3°).
    room.lamps = {{directionFromDegrees(-40.0, 50.0), 2.0, {300.0, 280.0, 250.0}},
                  {directionFromDegrees(120.0, 30.0), 2.5, {200.0, 200.0, 230.0}}};
    room.read_sigma = 0.01;
    room.shot_gain = 0.002;
    return room;
}

// Lights within 0.2° of a lamp, and of the others.
int countNear(const std::vector<lumis::Light>& lights, const std::vector<glm::dvec3>& directions)
{
    int n = 0;
    for (const lumis::Light& l : lights)
        for (const glm::dvec3& d : directions)
            if (angleBetweenDeg(l.direction, d) < 0.2) {
                ++n;
                break;
            }
    return n;
}

TEST(FalseLights, FloorReflectionsAreLightsWithoutPolarizationAndRejectedWithIt)
{
    const PolarizedRoom room = twoLampRoom();
    PolarizedRoomTruth truth;
    const auto captures = renderPolarizedRoom(room, kFourAngles, &truth);
    ASSERT_EQ(truth.reflections.size(), 2u);

    const lumis::LightEstimate plain = lumis::detectIncidentLights(renderUnpolarizedRoom(room));
    EXPECT_EQ(countNear(plain.lights, truth.lamps), 2);
    EXPECT_EQ(countNear(plain.lights, truth.reflections), 2) << "the reflections should pass as lights without polarization";

    const lumis::StokesImage stokes = lumis::computeStokes(captures);
    lumis::LightEstimate judged = lumis::detectIncidentLights(stokes.intensity("S0"));
    ASSERT_EQ(countNear(judged.lights, truth.reflections), 2);
    lumis::rejectFalseLights(judged, stokes);
    EXPECT_EQ(judged.lights.size(), 2u);
    EXPECT_EQ(countNear(judged.lights, truth.lamps), 2);
    for (const lumis::Light& l : judged.lights) {
        EXPECT_TRUE(l.polarization.measured);
        EXPECT_LT(l.polarization.dolp, l.polarization.dolp_threshold);
    }
    int reflections = 0;
    for (const lumis::RejectedLight& r : judged.rejected) {
        if (r.reason != lumis::RejectionReason::Reflection)
            continue;
        ++reflections;
        for (std::size_t k = 0; k < truth.reflections.size(); ++k)
            if (angleBetweenDeg(r.light.direction, truth.reflections[k]) < 0.2) {
                EXPECT_NEAR(r.light.polarization.dolp, truth.reflection_dolp[k], 0.03) << r.detail;
                EXPECT_NEAR(r.light.polarization.aolp_deg, 90.0, 1.0); // s: horizontal
            }
        EXPECT_NE(r.detail.find("DoLP"), std::string::npos);
    }
    EXPECT_EQ(reflections, 2);
}

TEST(FalseLights, TheNoiseFloorScalesWithTheSignal)
{
    // The same unpolarized lamp at two brightnesses, with read noise only: the DoLP threshold of
    // the dim one is ~10× higher (σ/S0), and neither is called a reflection.
    PolarizedRoom room;
    room.width = 512;
    room.mirror_lamps = false;
    room.white_wall = false;
    room.background = {0.2, 0.2, 0.2};
    room.lamps = {{directionFromDegrees(0.0, 40.0), 4.0, {200.0, 200.0, 200.0}},
                  {directionFromDegrees(150.0, 40.0), 4.0, {20.0, 20.0, 20.0}}};
    room.read_sigma = 0.5;
    lumis::StokesImage stokes = lumis::computeStokes(renderPolarizedRoom(room, kFourAngles));
    lumis::LightEstimate e = lumis::detectIncidentLights(stokes.intensity("S0"));
    ASSERT_EQ(e.lights.size(), 2u);
    lumis::FalseLightOptions o;
    o.min_dolp = 0.0; // the noise floor alone
    lumis::rejectFalseLights(e, stokes, o);
    ASSERT_EQ(e.lights.size(), 2u);
    const lumis::Light& bright = e.lights[0].irradiance > e.lights[1].irradiance ? e.lights[0] : e.lights[1];
    const lumis::Light& dim = &bright == &e.lights[0] ? e.lights[1] : e.lights[0];
    EXPECT_NEAR(dim.polarization.dolp_threshold / bright.polarization.dolp_threshold, 10.0, 2.5);

    // Three captures carry no redundancy: the model decides, and without one nothing is polarized.
    const std::vector<double> three{0.0, 60.0, 120.0};
    stokes = lumis::computeStokes(renderPolarizedRoom(room, three));
    e = lumis::detectIncidentLights(stokes.intensity("S0"));
    o.noise.read_sigma = 0.5;
    lumis::rejectFalseLights(e, stokes, o);
    EXPECT_EQ(e.lights.size(), 2u);
    for (const lumis::Light& l : e.lights)
        EXPECT_GT(l.polarization.dolp_threshold, 0.0);
}

TEST(FalseLights, SaturatedRegionsAreUncertainNotJudged)
{
    PolarizedRoom room = twoLampRoom();
    auto captures = renderPolarizedRoom(room, kFourAngles);
    for (lumis::PolarizedCapture& c : captures)
        c.image = toLowDynamicRange(c.image, 0.5); // the lamps and their reflections clip
    const lumis::StokesImage stokes = lumis::computeStokes(captures);
    lumis::LightEstimate e = lumis::detectIncidentLights(stokes.intensity("S0"));
    lumis::LightEstimate strict = e;
    lumis::rejectFalseLights(e, stokes);
    int uncertain = 0;
    for (const lumis::Light& l : e.lights)
        uncertain += l.polarization.uncertain ? 1 : 0;
    EXPECT_GE(uncertain, 2);
    lumis::FalseLightOptions o;
    o.reject_uncertain = true;
    lumis::rejectFalseLights(strict, stokes, o);
    int rejected_uncertain = 0;
    for (const lumis::RejectedLight& r : strict.rejected)
        rejected_uncertain += r.reason == lumis::RejectionReason::Uncertain ? 1 : 0;
    EXPECT_EQ(rejected_uncertain, uncertain);
}

TEST(FalseLights, RejectedReflectionsStillLightTheSceneThroughTheAmbient)
{
    const PolarizedRoom room = twoLampRoom();
    const lumis::StokesImage stokes = lumis::computeStokes(renderPolarizedRoom(room, kFourAngles));
    lumis::LightEstimate e = lumis::detectIncidentLights(stokes.intensity("S0"));
    const glm::dvec3 before = e.ambient_sh.coefficients[0];
    lumis::rejectFalseLights(e, stokes);
    glm::dvec3 added(0.0);
    for (const lumis::RejectedLight& r : e.rejected)
        if (r.reason == lumis::RejectionReason::Reflection)
            added += r.light.irradiance_rgb * 0.282095; // Y00
    EXPECT_GT(added.g, 0.0);
    EXPECT_NEAR(e.ambient_sh.coefficients[0].g - before.g, added.g, 1e-9 + 1e-6 * added.g);
}

TEST(FalseLights, NearNormalReflectionsCannotBeToldApart)
{
    // A lamp 5° from the zenith: its reflection's DoLP is (Rs − Rp)/(Rs + Rp) ≈ 0.004 — no
    // polarizer can see it. It stays a light (docs/polarization.md lists this limit).
    PolarizedRoom room;
    room.width = 1024;
    room.lamps = {{directionFromDegrees(30.0, 85.0), 2.0, {300.0, 300.0, 300.0}}};
    room.read_sigma = 0.01;
    PolarizedRoomTruth truth;
    const lumis::StokesImage stokes = lumis::computeStokes(renderPolarizedRoom(room, kFourAngles, &truth));
    EXPECT_LT(truth.reflection_dolp[0], 0.02);
    lumis::LightEstimate e = lumis::detectIncidentLights(stokes.intensity("S0"));
    lumis::rejectFalseLights(e, stokes);
    EXPECT_EQ(countNear(e.lights, truth.reflections), 1);
}

TEST(FalseLights, TheFilterChainKeepsAClippedWhiteWallOut)
{
    // An 8-bit camera exposed so that the white wall clips: without films the wall is a light.
    PolarizedRoom room = twoLampRoom();
    room.mirror_lamps = false;
    room.read_sigma = room.shot_gain = 0.0;
    const lumis::FilterChain none;
    const lumis::Panorama bare = renderThroughFilterChain(room, none, 0.6);
    const lumis::LightEstimate without = lumis::detectIncidentLights(bare);
    const glm::dvec3 wall = directionFromDegrees(90.0, 5.0);
    int wall_lights = 0;
    for (const lumis::Light& l : without.lights)
        wall_lights += angleBetweenDeg(l.direction, wall) < 20.0 ? 1 : 0;
    EXPECT_EQ(wall_lights, 1) << "the clipped wall should pass as a light without the films";

    // Through vertical, 45°, horizontal films (1/8 of unpolarized light) at the same exposure.
    const lumis::FilterChain chain = lumis::parseFilterChain("0,45,90");
    const lumis::FilterChainDetection d = lumis::adaptToFilterChain({}, chain, 1.0f);
    EXPECT_DOUBLE_EQ(d.transmission, 0.125);
    EXPECT_DOUBLE_EQ(d.max_transmission, 0.25);
    EXPECT_DOUBLE_EQ(d.static_threshold, 0.25);
    const lumis::LightEstimate with = lumis::detectThroughFilterChain(renderThroughFilterChain(room, chain, 0.6), chain);
    EXPECT_EQ(with.lights.size(), 2u);
    EXPECT_EQ(countNear(with.lights, {room.lamps[0].direction, room.lamps[1].direction}), 2);
    for (const lumis::Light& l : with.lights)
        EXPECT_GT(angleBetweenDeg(l.direction, wall), 20.0);

    EXPECT_THROW(lumis::adaptToFilterChain({}, lumis::parseFilterChain("0,90"), 1.0f), lumis::Error); // blocks everything
}

TEST(FalseLights, BadInputGetsClearErrors)
{
    const PolarizedRoom room = twoLampRoom();
    const lumis::StokesImage stokes = lumis::computeStokes(renderPolarizedRoom(room, kFourAngles));
    lumis::LightEstimate small;
    small.width = 512;
    small.height = 256;
    try {
        lumis::rejectFalseLights(small, stokes);
        FAIL() << "a size mismatch must be an error";
    } catch (const lumis::Error& e) {
        EXPECT_NE(std::string(e.what()).find("1024x512"), std::string::npos) << e.what();
    }
    lumis::FalseLightOptions o;
    o.min_dolp = 1.5;
    EXPECT_THROW(lumis::validate(o), lumis::Error);
    o = {};
    o.noise.read_sigma = -1.0;
    EXPECT_THROW(lumis::validate(o), lumis::Error);
}

TEST(FalseLights, SoftBrightRegionsAreRejectedAsGlareAndListed)
{
    // A hot spot on a wall (smooth falloff, no edge) next to a real lamp: the detector rejects it
    // as glare and says why; nothing is dropped silently.
    SyntheticScene s;
    s.width = 1024;
    s.background = {0.5, 0.5, 0.5};
    s.lights = {{directionFromDegrees(0.0, 40.0), 2.0, {400.0, 400.0, 400.0}}};
    lumis::Panorama pano = renderSyntheticPanorama(s);
    const glm::dvec3 spot = directionFromDegrees(100.0, 10.0);
    for (int y = 0; y < pano.height(); ++y)
        for (int x = 0; x < pano.width(); ++x) {
            const double theta = angleBetweenDeg(lumis::equirect::directionFromPixel(x, y, pano.width(), pano.height()), spot);
            pano.rgb.at<cv::Vec3f>(y, x) += cv::Vec3f::all(static_cast<float>(10.0 * std::exp(-0.5 * theta * theta / 25.0)));
        }
    const lumis::LightEstimate e = lumis::detectIncidentLights(pano);
    ASSERT_EQ(e.lights.size(), 1u);
    bool glare = false;
    for (const lumis::RejectedLight& r : e.rejected)
        if (r.reason == lumis::RejectionReason::Glare && angleBetweenDeg(r.light.direction, spot) < 3.0) {
            glare = true;
            EXPECT_FALSE(r.detail.empty());
        }
    EXPECT_TRUE(glare);
    EXPECT_STREQ(lumis::toString(lumis::RejectionReason::Reflection), "reflection");
}

} // namespace
