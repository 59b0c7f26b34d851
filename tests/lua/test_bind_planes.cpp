// planes (all, get, nearest, raycast), the real-scene mesh's ray cast, the AR camera (ray,
// project, position, size), time and log — each against closed-form geometry.
#include "test_bind_support.hpp"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <cmath>
#include <cstdio>

namespace {

using namespace lumis;
using lumis::test::downwardCamera;
using lumis::test::errorsOf;
using lumis::test::printed;
using lumis::test::room;
using lumis::test::ScriptScene;

std::string onStart(const std::string& body) { return "return { on_start = function(self)\n" + body + "\nend }\n"; }

TEST(BindPlanes, AllAndGet)
{
    ScriptScene s;
    s.add("probe", s.write("probe.lua", onStart(R"(
        local all = planes.all()
        print(#all, all[2].id, all[2].role, all[2].type, all[2].offset, all[2].normal.z, all[2].centre.x, all[2].extent.x)
        print(planes.get(6).role, planes.get(6).normal.x, planes.get(6).offset, planes.get(5) == nil))")));
    BehaviourHost host(s.doc);
    host.setPlanes(room());
    host.update(0.1);
    ASSERT_EQ(printed(host).size(), 2u) << errorsOf(host);
    EXPECT_EQ(printed(host)[0], "3\t4\ttable\thorizontal_up\t0.75\t1.0\t1.5\t0.8");
    EXPECT_EQ(printed(host)[1], "wall\t1.0\t-2.0\ttrue");
}

TEST(BindPlanes, NearestMeasuresToThePolygon)
{
    ScriptScene s;
    s.add("probe", s.write("probe.lua", onStart(R"(
        local function show(p, d) print(p and p.id or "none", d and string.format("%.9f", d) or "") end
        show(planes.nearest({0.1, 0.2, 0.5}, "horizontal_up"))
        show(planes.nearest(1.5, 1.6, 1.0, "horizontal_up"))
        show(planes.nearest({x = 1.5, y = 1.5, z = 0.3}, "horizontal_up"))
        show(planes.nearest({3, 3, 0.8}, "horizontal_up"))
        show(planes.nearest({-1.5, 0, 1}))
        show(planes.nearest({0, 0, 1}, "ceiling"))
        planes.nearest({0, 0, 0}, "shelf"))")));
    BehaviourHost host(s.doc);
    host.setPlanes(room());
    host.update(0.1);
    const std::vector<std::string> lines = printed(host);
    ASSERT_EQ(lines.size(), 6u) << errorsOf(host);
    EXPECT_EQ(lines[0], "1\t0.500000000");
    EXPECT_EQ(lines[1], "4\t0.250000000");
    EXPECT_EQ(lines[2], "1\t0.300000000"); // under the table, nearer the floor
    // Outside both polygons: the table's corner (1.9, 1.9, 0.75) is nearer than the floor's (2, 2, 0).
    char table_corner[32];
    std::snprintf(table_corner, sizeof table_corner, "4\t%.9f", glm::length(glm::dvec3(1.1, 1.1, 0.05)));
    EXPECT_EQ(lines[3], table_corner);
    EXPECT_EQ(lines[4], "6\t0.500000000"); // any kind: the wall is 0.5 m away
    EXPECT_EQ(lines[5], "none\t");
    ASSERT_EQ(host.errors().size(), 1u);
    EXPECT_NE(host.errors()[0].text.find("bad argument #2 to 'planes.nearest' (a plane role (floor, ceiling, table, wall, other)"),
              std::string::npos)
        << errorsOf(host);
}

TEST(BindPlanes, RaycastHitsTheNearestPolygon)
{
    ScriptScene s;
    s.add("probe", s.write("probe.lua", onStart(R"(
        local function show(h)
            if not h then print("miss") return end
            print(h.plane, h.distance, h.point.x, h.point.y, h.point.z, h.normal.z)
        end
        show(planes.raycast({0, 0, 2}, {0, 0, -1}))
        show(planes.raycast({1.5, 1.5, 2}, {0, 0, -5}))
        show(planes.raycast({5, 0, 1}, {0, 0, -1}))
        show(planes.raycast({5, 0, 1}, {0, 0, -1}, {infinite = true}))
        show(planes.raycast({0, 0, 1}, {1, 0, 0}))
        show(planes.raycast({0.5, 0, -1}, {0, 0, 1}))
        show(planes.raycast(0, 0, 1, -1, 0, 0))
        show(planes.raycast({0, 0, 2}, {0, 0, 1})))")));
    BehaviourHost host(s.doc);
    host.setPlanes(room());
    host.update(0.1);
    ASSERT_EQ(host.errors().size(), 0u) << errorsOf(host);
    const std::vector<std::string> lines = printed(host);
    ASSERT_EQ(lines.size(), 8u);
    EXPECT_EQ(lines[0], "1\t2.0\t0.0\t0.0\t0.0\t1.0");
    EXPECT_EQ(lines[1], "4\t1.25\t1.5\t1.5\t0.75\t1.0");
    EXPECT_EQ(lines[2], "miss");                         // beyond the floor's polygon
    EXPECT_EQ(lines[3], "4\t0.25\t5.0\t0.0\t0.75\t1.0"); // unbounded, the table top is first
    EXPECT_EQ(lines[4], "miss");                         // along the floor, away from the wall
    EXPECT_EQ(lines[5], "1\t1.0\t0.5\t0.0\t0.0\t-1.0");  // from below: the normal faces the ray
    EXPECT_EQ(lines[6], "6\t2.0\t-2.0\t0.0\t1.0\t0.0");
    EXPECT_EQ(lines[7], "miss");
}

TEST(BindPlanes, RaycastOfTheRealSceneMesh)
{
    ScriptScene s;
    s.add("probe", s.write("probe.lua", onStart(R"(
        print(mesh.available())
        local h = mesh.raycast({0.2, 0.3, 5}, {0, 0, -1})
        print(h.mesh, h.plane, h.distance, h.point.x, h.point.y, h.point.z, h.normal.z)
        print(mesh.raycast({3, 0, 5}, {0, 0, -1}) == nil, mesh.raycast({0.2, 0.3, 0.5}, {0, 0, -1}) == nil)
        h = mesh.raycast({0, 0, 0}, {0.5, 0.5, 2})
        print(string.format("%.9f %.9f %.9f %.9f", h.point.x, h.point.y, h.point.z, h.distance)))")));
    Mesh quad;
    quad.vertices = {{-1, -1, 1}, {1, -1, 1}, {1, 1, 1}, {-1, 1, 1}};
    quad.triangles = {{0, 1, 2}, {0, 2, 3}};
    BehaviourHost host(s.doc);
    host.setRealMesh(quad);
    host.update(0.1);
    ASSERT_EQ(host.errors().size(), 0u) << errorsOf(host);
    const std::vector<std::string> lines = printed(host);
    ASSERT_EQ(lines.size(), 4u);
    EXPECT_EQ(lines[0], "true");
    EXPECT_EQ(lines[1], "true\tnil\t4.0\t0.2\t0.3\t1.0\t1.0");
    EXPECT_EQ(lines[2], "true\ttrue");
    char want[96];
    std::snprintf(want, sizeof want, "%.9f %.9f %.9f %.9f", 0.25, 0.25, 1.0, std::sqrt(0.25 * 0.25 * 2 + 1.0));
    EXPECT_EQ(lines[3], want);
}

TEST(BindPlanes, NoMeshNoHit)
{
    ScriptScene s;
    s.add("probe", s.write("probe.lua", onStart("print(mesh.available(), mesh.raycast({0, 0, 1}, {0, 0, -1}))")));
    BehaviourHost host(s.doc);
    host.update(0.1);
    ASSERT_EQ(printed(host).size(), 1u) << errorsOf(host);
    EXPECT_EQ(printed(host)[0], "false\tnil");
}

TEST(BindPlanes, CameraRaysAndProjection)
{
    ScriptScene s;
    SceneSettings settings = s.doc.settings();
    settings.camera = downwardCamera();
    SetSettings command(settings);
    s.doc.apply(command);
    s.add("probe", s.write("probe.lua", onStart(R"(
        local w, h = camera.size()
        local c = camera.position()
        print(w, h, c.x, c.y, c.z)
        local o, d = camera.ray(419.5, 139.5)
        print(string.format("%.9f %.9f %.9f | %.9f %.9f %.9f", o.x, o.y, o.z, d.x, d.y, d.z))
        local hit = planes.raycast(o, d)
        print(string.format("%.9f %.9f %.9f", hit.point.x, hit.point.y, hit.point.z))
        local x, y = camera.project(hit.point)
        print(string.format("%.6f %.6f", x, y), camera.project({0, 0, 5})))")));
    BehaviourHost host(s.doc);
    host.setPlanes(room());
    host.update(0.1);
    ASSERT_EQ(host.errors().size(), 0u) << errorsOf(host);
    const std::vector<std::string> lines = printed(host);
    ASSERT_EQ(lines.size(), 4u);
    EXPECT_EQ(lines[0], "640\t480\t0.5\t-0.25\t3.0");
    // Pixel (419.5, 139.5) is 100 px right and 100 px up of the centre: direction (0.2, 0.2, −1).
    const glm::dvec3 d = glm::normalize(glm::dvec3(0.2, 0.2, -1));
    char want[128];
    std::snprintf(want, sizeof want, "%.9f %.9f %.9f | %.9f %.9f %.9f", 0.5, -0.25, 3.0, d.x, d.y, d.z);
    EXPECT_EQ(lines[1], want);
    EXPECT_EQ(lines[2], "1.100000000 0.350000000 0.000000000");
    EXPECT_EQ(lines[3], "419.500000 139.500000\tnil"); // a point behind the camera does not project
}

TEST(BindPlanes, NoCameraIsAClearError)
{
    ScriptScene s;
    s.add("probe", s.write("probe.lua", onStart("camera.ray(1, 2)")));
    BehaviourHost host(s.doc);
    host.update(0.1);
    ASSERT_EQ(host.errors().size(), 1u);
    EXPECT_NE(host.errors()[0].text.find("camera.ray: the scene has no AR camera (its settings give no intrinsics)"), std::string::npos)
        << errorsOf(host);
}

TEST(BindTime, NowDtAndFrame)
{
    ScriptScene s;
    s.add("clock", s.write("clock.lua",
                           "return { on_update = function(self, dt) print(time.frame(), time.now(), time.dt(), dt) end }"));
    BehaviourHost host(s.doc);
    host.update(0.5);
    host.update(0.25);
    host.update(0.25);
    ASSERT_EQ(host.errors().size(), 0u) << errorsOf(host);
    const std::vector<std::string> lines = printed(host);
    ASSERT_EQ(lines.size(), 3u);
    EXPECT_EQ(lines[0], "1\t0.5\t0.5\t0.5");
    EXPECT_EQ(lines[1], "2\t0.75\t0.25\t0.25");
    EXPECT_EQ(lines[2], "3\t1.0\t0.25\t0.25");
    EXPECT_EQ(host.time(), 1.0);
}

TEST(BindLog, LevelsFileAndLine)
{
    ScriptScene s;
    const NodeId speaker = s.add("speaker", s.write("speaker.lua", onStart(R"(
        log.info("a", 1, 2.5, true, nil, {})
        log.warn("careful")
        log.error("bad")
        print("printed", 3))")));
    BehaviourHost host(s.doc);
    std::vector<BehaviourLogEntry> sunk;
    host.setLogSink([&](const BehaviourLogEntry& e) { sunk.push_back(e); });
    host.update(0.1);
    const auto& log = host.log();
    ASSERT_EQ(log.size(), 4u);
    EXPECT_EQ(sunk.size(), 4u);
    const std::string file = s.dir.file("speaker.lua");
    EXPECT_EQ(log[0].text, "a 1 2.5 true nil table");
    EXPECT_EQ(log[0].level, BehaviourLogLevel::Info);
    EXPECT_EQ(log[0].file, file);
    EXPECT_EQ(log[0].line, 3);
    EXPECT_EQ(log[0].node, speaker);
    EXPECT_EQ(log[1].level, BehaviourLogLevel::Warning);
    EXPECT_EQ(log[1].describe(), file + ":4: warning: careful (node " + std::to_string(speaker) + ")");
    EXPECT_EQ(log[2].level, BehaviourLogLevel::Error);
    EXPECT_EQ(log[2].line, 5);
    EXPECT_EQ(log[3].text, "printed\t3");
    EXPECT_EQ(log[3].file, file);
    EXPECT_EQ(log[3].line, 6);
    // log.error reports; it does not stop the behaviour.
    EXPECT_EQ(host.errors().size(), 1u);
    EXPECT_FALSE(host.paused(speaker));
}

} // namespace
