// Light detection on the path-traced panoramas of data/panoramas against their ground truth
// (the figures in docs/lights.md come from bench/lights_report; this guards them).
#include <lumis/core/image/image_io.hpp>
#include <lumis/core/lights/detect_incident_lights.hpp>
#include "support/light_dataset.hpp"
#include "support/synthetic_panorama.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

namespace {

using lumis::test::DatasetScene;

const std::vector<DatasetScene>& dataset()
{
    static const std::vector<DatasetScene> scenes = lumis::test::loadLightDataset(LUMIS_DATA_DIR);
    return scenes;
}

TEST(LightDataset, HasTheEightScenes)
{
    EXPECT_EQ(dataset().size(), 8u);
}

TEST(LightDataset, SphereModeOnHdrFindsEveryLightWithinATenthOfADegree)
{
    for (const DatasetScene& scene : dataset()) {
        const lumis::LightEstimate est = lumis::detectIncidentLights(lumis::loadPanorama(scene.hdr_path));
        const auto score = lumis::test::scoreDetection(scene, est);
        EXPECT_EQ(score.missed, 0) << scene.id;
        EXPECT_LE(score.max_error_deg(), 0.1) << scene.id;
        // The only false lights are the perfect-mirror images of the lamps (polarization's job).
        EXPECT_EQ(score.false_lights, score.false_reflections) << scene.id;
        if (scene.id != "mirror_floor")
            EXPECT_EQ(score.false_lights, 0) << scene.id;
        else
            EXPECT_LE(score.false_lights, 2);
    }
}

TEST(LightDataset, SphereModeOnLdrWhereNothingAroundTheLightClips)
{
    for (const std::string id : {"sun_high", "seam_lamp", "calib_markers", "no_light_uniform_sky"}) {
        const DatasetScene* scene = nullptr;
        for (const DatasetScene& s : dataset())
            if (s.id == id)
                scene = &s;
        ASSERT_NE(scene, nullptr) << id;
        const lumis::LightEstimate est = lumis::detectIncidentLights(lumis::loadPanorama(scene->ldr_path));
        const auto score = lumis::test::scoreDetection(*scene, est);
        EXPECT_EQ(score.missed, 0) << id;
        EXPECT_EQ(score.false_lights, 0) << id;
        EXPECT_LE(score.max_error_deg(), 0.1) << id;
    }
}

TEST(LightDataset, RadiiAndColoursMatchTheEmitters)
{
    for (const DatasetScene& scene : dataset()) {
        if (scene.id == "sun_high" || scene.id == "calib_markers")
            continue; // sub-pixel sun; markers are 2.8 px wide
        const lumis::LightEstimate est = lumis::detectIncidentLights(lumis::loadPanorama(scene.hdr_path));
        for (const auto& truth : scene.lights) {
            const lumis::Light* best = nullptr;
            for (const lumis::Light& l : est.lights)
                if (lumis::test::angleBetweenDeg(l.direction, truth.direction) < 0.5)
                    best = &l;
            ASSERT_NE(best, nullptr) << scene.id;
            EXPECT_NEAR(best->angular_radius_deg, truth.angular_radius_deg, 0.06 * truth.angular_radius_deg)
                << scene.id;
            const glm::dvec3 c = truth.radiance / std::max({truth.radiance.r, truth.radiance.g, truth.radiance.b});
            for (int k = 0; k < 3; ++k)
                EXPECT_NEAR(best->color[k], c[k], 0.02) << scene.id << " channel " << k;
        }
    }
}

TEST(LightDataset, ThesisModeSplitsTheSeamLamp)
{
    for (const DatasetScene& scene : dataset()) {
        if (scene.id != "seam_lamp")
            continue;
        lumis::LightDetectionOptions thesis;
        thesis.mode = lumis::LightDetectionMode::Thesis;
        const lumis::LightEstimate est = lumis::detectIncidentLights(lumis::loadPanorama(scene.hdr_path), thesis);
        int near_lamp = 0;
        for (const lumis::Light& l : est.lights)
            near_lamp += lumis::test::angleBetweenDeg(l.direction, scene.lights[0].direction) < 8.0 ? 1 : 0;
        EXPECT_GE(near_lamp, 2) << "the thesis pipeline sees the seam lamp as two lights";
    }
}

} // namespace
