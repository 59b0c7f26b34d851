// What a scene document gives its behaviours without live detection (behaviour_scene.hpp): the
// catcher floor and the real mesh's planes, a still estimate of the panorama; and the scripted
// sample (samples/scripted_room) run headless as `lumis run` runs it.
#include "test_bind_support.hpp"

#include <lumis/lua/behaviour_scene.hpp>
#include <lumis/scene/document/document_file.hpp>

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/trigonometric.hpp>

#include <cmath>

namespace {

using namespace lumis;
using lumis::test::errorsOf;
using lumis::test::ScriptScene;

TEST(BehaviourScene, TheCatcherIsTheFloorPlane)
{
    ScriptScene s;
    SceneSettings settings = s.doc.settings();
    settings.catcher_z = 0.25;
    settings.catcher_size = 4.0;
    SetSettings command(settings);
    s.doc.apply(command);
    const std::vector<TrackedPlane> planes = scenePlanes(s.doc);
    ASSERT_EQ(planes.size(), 1u);
    EXPECT_EQ(planes[0].id, 1);
    EXPECT_EQ(planes[0].plane.role, PlaneRole::Floor);
    EXPECT_EQ(planes[0].plane.normal, glm::dvec3(0, 0, 1));
    EXPECT_EQ(planes[0].plane.offset, 0.25);
    EXPECT_EQ(planes[0].plane.extent, glm::dvec2(4, 4));
    EXPECT_FALSE(readSceneMesh(s.doc));
    EXPECT_FALSE(stillEstimate(s.doc)); // no panorama
}

// A grid of points on z = h over [x0, x0 + w] × [y0, y0 + w], as mesh vertices.
void addGrid(Mesh& mesh, double x0, double y0, double w, double h, int n)
{
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
            mesh.vertices.push_back({x0 + w * i / (n - 1), y0 + w * j / (n - 1), h});
}

TEST(BehaviourScene, PlanesOfTheRealMeshBesideTheFloor)
{
    ScriptScene s;
    Mesh mesh;
    addGrid(mesh, -2, -2, 4, 0.0, 40);     // the floor again: not a second floor
    addGrid(mesh, 0.5, 0.5, 0.8, 0.7, 25); // a table top
    const std::vector<TrackedPlane> planes = scenePlanes(s.doc, &mesh);
    ASSERT_EQ(planes.size(), 2u);
    EXPECT_EQ(planes[1].id, 2);
    EXPECT_NEAR(std::abs(planes[1].plane.offset), 0.7, 1e-9);
    EXPECT_EQ(planes[1].plane.type, PlaneType::HorizontalUp);
    EXPECT_EQ(planes[1].plane.role, PlaneRole::Table);
}

TEST(BehaviourScene, TheScriptedRoomSample)
{
    const std::filesystem::path root = lumis::test::repository();
    SceneDocument doc = loadSceneDocument((root / "samples/scripted_room/scene.json").string(),
                                          (root / "materials").string());
    const std::optional<LightEstimate> estimate = stillEstimate(doc);
    ASSERT_TRUE(estimate);
    ASSERT_FALSE(estimate->lights.empty()); // the warm lamp
    const Light& lamp = estimate->lights.front();

    BehaviourHost host(doc);
    host.setEstimate(*estimate);
    host.setPlanes(scenePlanes(doc));
    for (int k = 0; k < 90; ++k)
        host.update(1.0 / 30.0);
    ASSERT_EQ(host.errors().size(), 0u) << errorsOf(host);
    const auto transform = [&](const char* name) { return doc.findByName(name)->transform; };
    // spin.lua at 40°/s for 3 s, from its 60° tilt.
    EXPECT_NEAR(transform("turntable").rotation_deg.z, 120.0, 1e-9);
    EXPECT_EQ(transform("turntable").rotation_deg.x, 60.0);
    // follow_main_light.lua at 60°/s has reached the lamp within 3 s (it is less than 180° away).
    EXPECT_NEAR(transform("watcher").rotation_deg.x, lamp.elevation_deg, 1e-9);
    EXPECT_NEAR(std::remainder(transform("watcher").rotation_deg.z + lamp.azimuth_deg, 360.0), 0.0, 1e-9);
    // place_on_plane.lua: on the catcher floor (z = 0), 0.15 above it.
    EXPECT_EQ(transform("ball").position, glm::dvec3(0.65, 0.15, 0.15));
}

} // namespace
