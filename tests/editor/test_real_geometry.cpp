#include "editor_test_support.hpp"

#include <editor/core/placement.hpp>
#include <editor/core/real_geometry.hpp>

#include <lumis/core/geometry/mesh.hpp>

#include <glm/geometric.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>

using namespace lumis;
using namespace lumis::editor;

namespace {

// A grid of (nx + 1) × (ny + 1) vertices over the rectangle [x0, x1] × [y0, y1] at height z,
// two triangles per cell, facing up.
void addGrid(Mesh& mesh, double x0, double x1, double y0, double y1, double z, int nx, int ny)
{
    const int base = static_cast<int>(mesh.vertices.size());
    for (int j = 0; j <= ny; ++j)
        for (int i = 0; i <= nx; ++i)
            mesh.vertices.push_back({x0 + (x1 - x0) * i / nx, y0 + (y1 - y0) * j / ny, z});
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            const int a = base + j * (nx + 1) + i, b = a + 1, c = a + nx + 1, d = c + 1;
            mesh.triangles.push_back({a, b, d});
            mesh.triangles.push_back({a, d, c});
        }
}

// A 3 m × 3 m floor at z = 0 (every 5 cm) and a 1 m × 0.6 m table top at z = 0.75 around
// (0.5, 0.5) (every 4 cm): what a scan of a room with a table holds, as far as planes go.
Mesh roomWithTable()
{
    Mesh mesh;
    addGrid(mesh, -1.5, 1.5, -1.5, 1.5, 0.0, 60, 60);
    addGrid(mesh, 0.0, 1.0, 0.2, 0.8, 0.75, 25, 15);
    return mesh;
}

SceneDocument documentIn(const test::ScratchFolder& folder, const std::string& real_mesh)
{
    SceneDocument doc = test::emptyDocument();
    doc.setFile(folder.file("scene.json"));
    SceneSettings s = doc.settings();
    s.real_mesh = real_mesh;
    s.catcher_z = 0.0;
    s.catcher_size = 6.0;
    SetSettings set(s);
    doc.apply(set);
    return doc;
}

} // namespace

TEST(RealGeometry, WireframeEdgesAreSharedOnceAndCappedEvenly)
{
    Mesh quad;
    quad.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    quad.triangles = {{0, 1, 2}, {0, 2, 3}};
    const MeshEdges edges = wireframeEdges(quad);
    EXPECT_EQ(edges.total, 5u); // four sides and the shared diagonal once
    EXPECT_EQ(edges.edges, (std::vector<std::array<int, 2>>{{0, 1}, {0, 2}, {0, 3}, {1, 2}, {2, 3}}));
    EXPECT_FALSE(edges.capped());

    Mesh grid;
    addGrid(grid, 0, 1, 0, 1, 0, 100, 100); // 3·100·100 + 2·100 edges
    const MeshEdges capped = wireframeEdges(grid, 1000);
    EXPECT_EQ(capped.total, 30200u);
    EXPECT_EQ(capped.edges.size(), 1000u);
    EXPECT_TRUE(capped.capped());
    // Spread over the mesh: the kept edges reach both ends of the vertex range.
    EXPECT_LT(capped.edges.front()[0], 100);
    EXPECT_GT(capped.edges.back()[0], 10000);
}

TEST(RealGeometry, PlaneOutlinesFromThePolygonOrTheExtent)
{
    Plane p;
    p.centre = {1, 2, 3};
    p.extent = {2, 1};
    const std::vector<glm::dvec3> rect = planeOutline(p);
    ASSERT_EQ(rect.size(), 4u);
    test::expectNear(rect[0], {0, 1.5, 3});
    test::expectNear(rect[2], {2, 2.5, 3});
    p.polygon = {{0, 0}, {1, 0}, {0, 1}};
    ASSERT_EQ(planeOutline(p).size(), 3u);
    test::expectNear(planeOutline(p)[1], {2, 2, 3});
    p.polygon_world = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {-1, 0, 0}};
    EXPECT_EQ(planeOutline(p).size(), 5u);
    EXPECT_TRUE(planeOutline(Plane{}).empty()); // no extent, no polygon
}

TEST(RealGeometry, ReadsTheMeshDetectsItsTableAndDropsOnIt)
{
    test::ScratchFolder folder;
    writeMesh(folder.file("room.obj"), roomWithTable());
    const SceneDocument doc = documentIn(folder, "room.obj");
    RealGeometryCache cache;
    const RealGeometry& g = cache.update(doc);
    EXPECT_EQ(g.error, "");
    ASSERT_TRUE(g.mesh);
    EXPECT_EQ(g.mesh->vertices.size(), 61u * 61u + 26u * 16u);
    // The catcher floor (the mesh's floor is the same plane) and the table top.
    ASSERT_EQ(g.planes.size(), 2u);
    EXPECT_EQ(g.planes[0].plane.role, PlaneRole::Floor);
    EXPECT_EQ(g.planes[0].plane.polygon_world.size(), 4u);
    const Plane& top = g.planes[1].plane;
    EXPECT_EQ(top.role, PlaneRole::Table);
    EXPECT_NEAR(std::abs(top.normal.z), 1.0, 1e-6);
    EXPECT_NEAR(top.offset * top.normal.z, 0.75, 1e-6);
    EXPECT_NEAR(top.extent.x, 1.0, 1e-6);
    EXPECT_NEAR(top.extent.y, 0.6, 1e-6);
    EXPECT_GE(planeOutline(top).size(), 4u);
    EXPECT_EQ(g.edges.total, 3u * 60 * 60 + 2u * 60 + 3u * 25 * 15 + 25u + 15u);

    // A 0.2 m box above the table lands on its top; beside it, on the floor.
    const Aabb above{{0.4, 0.4, 1.2}, {0.6, 0.6, 1.4}};
    auto t = dropTarget(above, g.planes);
    ASSERT_TRUE(t);
    EXPECT_EQ(t->plane_id, g.planes[1].id);
    EXPECT_NEAR(t->dz, 0.75 - 1.2, 1e-6);
    const Aabb beside{{-1.1, -1.1, 1.2}, {-0.9, -0.9, 1.4}};
    t = dropTarget(beside, g.planes);
    EXPECT_EQ(t->plane_id, 1);
    EXPECT_NEAR(t->dz, -1.2, 1e-12);
}

TEST(RealGeometry, TheCacheReloadsOnlyWhenTheMeshOrTheCatcherChanges)
{
    test::ScratchFolder folder;
    writeMesh(folder.file("room.obj"), roomWithTable());
    Mesh small;
    addGrid(small, 0, 1, 0, 1, 0.5, 2, 2);
    writeMesh(folder.file("small.obj"), small);
    SceneDocument doc = documentIn(folder, "room.obj");
    RealGeometryCache cache;
    cache.update(doc);
    cache.update(doc);
    EXPECT_EQ(cache.loads(), 1);
    SceneSettings s = doc.settings();
    s.estimate.detection_width = 512; // not the geometry's
    SetSettings width(s);
    doc.apply(width);
    cache.update(doc);
    EXPECT_EQ(cache.loads(), 1);
    s.catcher_z = 0.1; // the floor moves: planes again, the mesh kept
    SetSettings floor(s);
    doc.apply(floor);
    EXPECT_NEAR(cache.update(doc).planes[0].plane.offset, 0.1, 1e-12);
    EXPECT_EQ(cache.loads(), 2);
    s.real_mesh = "small.obj";
    SetSettings other(s);
    doc.apply(other);
    const RealGeometry& g = cache.update(doc);
    EXPECT_EQ(cache.loads(), 3);
    ASSERT_TRUE(g.mesh);
    EXPECT_EQ(g.mesh->vertices.size(), 9u);
    EXPECT_EQ(g.planes.size(), 1u); // 9 points make no plane: the floor alone
    s.real_mesh.clear();
    SetSettings none(s);
    doc.apply(none);
    EXPECT_FALSE(cache.update(doc).mesh);
    EXPECT_EQ(cache.geometry().planes.size(), 1u);
    EXPECT_EQ(cache.geometry().error, "");
}

TEST(RealGeometry, AnUnreadableMeshIsReportedAndTheFloorRemains)
{
    test::ScratchFolder folder;
    std::ofstream(folder.file("broken.ply")) << "ply\nformat ascii 1.0\nelement vertex 3\nend_header\n1 2\n";
    const SceneDocument doc = documentIn(folder, "broken.ply");
    RealGeometryCache cache;
    const RealGeometry& g = cache.update(doc);
    EXPECT_FALSE(g.mesh);
    EXPECT_NE(g.error.find("the scene's real mesh: "), std::string::npos) << g.error;
    EXPECT_NE(g.error.find("broken.ply"), std::string::npos) << g.error;
    ASSERT_EQ(g.planes.size(), 1u);
    EXPECT_EQ(g.planes[0].plane.role, PlaneRole::Floor);
    // Missing altogether: the same.
    const SceneDocument missing = documentIn(folder, "nowhere.obj");
    RealGeometryCache other;
    EXPECT_NE(other.update(missing).error.find("nowhere.obj"), std::string::npos) << other.geometry().error;
}

TEST(RealGeometry, TheScriptedRoomSamplesMeshHasItsTableAndCabinet)
{
    // samples/scripted_room/real_room.ply (real_room_generator.py, from data/ar's ground truth).
    SceneDocument doc = test::emptyDocument();
    doc.setFile(test::sourcePath("samples/scripted_room/scene.json"));
    SceneSettings s = doc.settings();
    s.real_mesh = "real_room.ply";
    s.catcher_size = 6.0;
    SetSettings set(s);
    doc.apply(set);
    RealGeometryCache cache;
    const RealGeometry& g = cache.update(doc);
    ASSERT_EQ(g.error, "");
    ASSERT_EQ(g.planes.size(), 3u); // the floor (the mesh's own is the catcher's), the table, the cabinet
    EXPECT_NEAR(g.planes[1].plane.offset, 0.75, 1e-4);
    EXPECT_NEAR(g.planes[1].plane.centre.x, -2.0, 1e-3);
    EXPECT_NEAR(g.planes[2].plane.offset, 1.0, 1e-4);
    EXPECT_FALSE(g.edges.capped());
    // A 0.2 m box held over the table lands on it, over the cabinet on that, in between on the floor.
    auto t = dropTarget(Aabb{{-2.1, 1.5, 1.5}, {-1.9, 1.7, 1.7}}, g.planes);
    EXPECT_EQ(t->plane_id, g.planes[1].id);
    EXPECT_NEAR(t->dz, 0.75 - 1.5, 1e-4);
    t = dropTarget(Aabb{{2.3, -2.0, 1.5}, {2.5, -1.8, 1.7}}, g.planes);
    EXPECT_EQ(t->plane_id, g.planes[2].id);
    EXPECT_NEAR(t->dz, 1.0 - 1.5, 1e-4);
    t = dropTarget(Aabb{{0.2, 0.0, 1.5}, {0.4, 0.2, 1.7}}, g.planes);
    EXPECT_EQ(t->plane_id, 1);
    EXPECT_NEAR(t->dz, -1.5, 1e-12);
    std::printf("real_room.ply: read in %.1f ms, planes in %.1f ms, %zu edges\n", g.read_ms, g.detect_ms, g.edges.total);
}
