#include "editor_test_support.hpp"

#include <editor/core/picking.hpp>

#include <lumis/core/geometry/mesh.hpp>
#include <lumis/scene/document/document_file.hpp>
#include <lumis/scene/gltf/gltf_mesh_writer.hpp>

#include <glm/geometric.hpp>

using namespace lumis;
using namespace lumis::editor;
using lumis::test::expectNear;

namespace {

// A closed box of half-size h about the origin, 12 triangles, as a .glb.
void writeBox(const std::string& path, double h)
{
    Mesh m;
    for (int i = 0; i < 8; ++i)
        m.vertices.push_back({(i & 1) ? h : -h, (i & 2) ? h : -h, (i & 4) ? h : -h});
    const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& f : faces) {
        m.triangles.push_back({f[0], f[1], f[2]});
        m.triangles.push_back({f[0], f[2], f[3]});
    }
    writeMeshGlb(path, m);
}

struct World {
    test::ScratchFolder scratch;
    SceneDocument doc = test::emptyDocument();
    std::string box, sphere;
    World()
    {
        box = scratch.file("box.glb");
        writeBox(box, 0.25);
        sphere = test::sourcePath("data/models/sphere.glb");
        doc.setAssetsOutsideFolderAllowed(true); // absolute model paths
    }
    NodeId add(const std::string& name, const std::string& model, Transform t, NodeId parent = kNoNode)
    {
        Node n;
        n.name = name;
        n.transform = t;
        n.model = ModelComponent{model};
        AddNode add_node(std::move(n), parent);
        doc.apply(add_node);
        return add_node.id();
    }
};

Transform at(double x, double y, double z)
{
    Transform t;
    t.position = {x, y, z};
    return t;
}

Ray ray(glm::dvec3 origin, glm::dvec3 direction) { return Ray{origin, glm::normalize(direction)}; }

} // namespace

TEST(Picking, RayAgainstABox)
{
    const Aabb box{{-1, -1, -1}, {1, 1, 1}};
    EXPECT_NEAR(*intersectRayAabb(ray({0, -5, 0}, {0, 1, 0}), box), 4.0, 1e-12);
    EXPECT_NEAR(*intersectRayAabb(ray({-3, -3, 0}, {1, 1, 0}), box), std::sqrt(8.0), 1e-12); // through the edge
    EXPECT_EQ(*intersectRayAabb(ray({0, 0, 0}, {0, 0, 1}), box), 0.0);                       // starts inside
    EXPECT_FALSE(intersectRayAabb(ray({0, -5, 0}, {0, -1, 0}), box));                        // points away
    EXPECT_FALSE(intersectRayAabb(ray({0, -5, 1.5}, {0, 1, 0}), box));                       // parallel, above
    EXPECT_TRUE(intersectRayAabb(ray({0, -5, 1.0}, {0, 1, 0}), box));                        // parallel, on the face
    EXPECT_FALSE(intersectRayAabb(ray({2, -5, 0}, {0, 1, 0.1}), box));
}

TEST(Picking, RayAgainstATriangle)
{
    const glm::dvec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
    EXPECT_NEAR(*intersectRayTriangle(ray({0.2, 0.2, 3}, {0, 0, -1}), a, b, c), 3.0, 1e-12);
    EXPECT_NEAR(*intersectRayTriangle(ray({0.2, 0.2, -2}, {0, 0, 1}), a, b, c), 2.0, 1e-12); // the back side
    EXPECT_FALSE(intersectRayTriangle(ray({0.6, 0.6, 3}, {0, 0, -1}), a, b, c));           // outside the edge
    EXPECT_FALSE(intersectRayTriangle(ray({0.2, 0.2, 3}, {0, 0, 1}), a, b, c));            // behind the origin
    EXPECT_FALSE(intersectRayTriangle(ray({-1, 0.2, 0}, {1, 0, 0}), a, b, c));             // in its plane
    EXPECT_FALSE(intersectRayTriangle(ray({0, 0, 1}, {0, 0, -1}), a, a, c));               // degenerate
}

TEST(Picking, ModelBoundsInTheWorld)
{
    World w;
    Transform t = at(1, 2, 3);
    t.scale = {1, 2, 4};
    const NodeId box = w.add("box", w.box, t);
    Transform turned = at(0, 0, 1);
    turned.rotation_deg = {0, 0, 90};
    turned.scale = glm::dvec3(2.0);
    const NodeId parent = w.add("parent", w.box, turned);
    const NodeId child = w.add("child", w.box, at(1, 0, 0), parent);
    const NodeId empty = test::addNode(w.doc, "empty");
    SceneView view(w.doc);
    const auto b = modelWorldBounds(view, box);
    ASSERT_TRUE(b);
    expectNear(b->min, {0.75, 1.5, 2.0}, 1e-6);
    expectNear(b->max, {1.25, 2.5, 4.0}, 1e-6);
    // The child at local (1, 0, 0) under a parent turned 90° about Z and scaled 2: world (0, 2, 1), half-size 0.5.
    const auto c = modelWorldBounds(view, child);
    ASSERT_TRUE(c);
    expectNear(c->min, {-0.5, 1.5, 0.5}, 1e-6);
    expectNear(c->max, {0.5, 2.5, 1.5}, 1e-6);
    EXPECT_FALSE(modelWorldBounds(view, empty));
    EXPECT_FALSE(modelWorldBounds(view, 999));
    const auto both = subtreeWorldBounds(view, w.doc, parent);
    ASSERT_TRUE(both);
    expectNear(both->min, {-0.5, -0.5, 0.5}, 1e-6);
    expectNear(both->max, {0.5, 2.5, 1.5}, 1e-6);
    EXPECT_FALSE(subtreeWorldBounds(view, w.doc, empty));
}

TEST(Picking, NearestVisibleModelUnderTheRay)
{
    World w;
    const NodeId front = w.add("front", w.box, at(0, 0, 0));
    const NodeId back = w.add("back", w.box, at(0, 2, 0));
    const NodeId hidden = w.add("hidden", w.box, at(2, 0, 0));
    SceneView view(w.doc);
    SetVisible hide(hidden, false);
    w.doc.apply(hide);

    const auto hit = pick(view, w.doc, ray({0, -5, 0}, {0, 1, 0}));
    ASSERT_TRUE(hit);
    EXPECT_EQ(hit->node, front);
    EXPECT_NEAR(hit->distance, 4.75, 1e-6);
    expectNear(hit->point, {0, -0.25, 0}, 1e-6);

    SetVisible hide_front(front, false);
    w.doc.apply(hide_front);
    const auto behind = pick(view, w.doc, ray({0, -5, 0}, {0, 1, 0}));
    ASSERT_TRUE(behind);
    EXPECT_EQ(behind->node, back);
    EXPECT_NEAR(behind->distance, 6.75, 1e-6);

    EXPECT_FALSE(pick(view, w.doc, ray({2, -5, 0}, {0, 1, 0})));    // only the hidden one there
    EXPECT_FALSE(pick(view, w.doc, ray({0, -5, 0}, {0, -1, 0})));   // looking away
    EXPECT_FALSE(pick(view, w.doc, ray({0, -5, 0}, {0, 1, 0}), 5)); // back is 6.75 away
}

TEST(Picking, TrianglesNotBoundsDecide)
{
    World w;
    Transform t = at(0, 0, 0);
    const NodeId ball = w.add("ball", w.sphere, t);
    SceneView view(w.doc);
    const auto bounds = modelWorldBounds(view, ball);
    ASSERT_TRUE(bounds);
    const glm::dvec3 centre = 0.5 * (bounds->min + bounds->max); // the model sits on its origin
    const double r = 0.5 * (bounds->max.x - bounds->min.x);
    ASSERT_GT(r, 0.0);
    // Through the box's corner region, outside the sphere (0.9 √2 r > r): no hit.
    EXPECT_FALSE(pick(view, w.doc, ray(centre + glm::dvec3(0.9 * r, -5, 0.9 * r), {0, 1, 0})));
    // Through the centre: the surface, within the tessellation's sagitta.
    const auto hit = pick(view, w.doc, ray(centre + glm::dvec3(0, -5, 0), {0, 1, 0}));
    ASSERT_TRUE(hit);
    EXPECT_EQ(hit->node, ball);
    EXPECT_NEAR(hit->distance, 5.0 - r, 0.02 * r);
}

TEST(Picking, AChildIsPickedAsItselfAndMovesWithItsParent)
{
    World w;
    Transform turned = at(0, 0, 1);
    turned.rotation_deg = {0, 0, 90};
    turned.scale = glm::dvec3(2.0);
    const NodeId parent = w.add("parent", w.box, turned);
    const NodeId child = w.add("child", w.box, at(1, 0, 0), parent);
    SceneView view(w.doc);
    // The child sits at world (0, 2, 1) with half-size 0.5: a ray down onto it.
    const auto hit = pick(view, w.doc, ray({0, 2, 5}, {0, 0, -1}));
    ASSERT_TRUE(hit);
    EXPECT_EQ(hit->node, child);
    EXPECT_NEAR(hit->distance, 3.5, 1e-6);
    const auto on_parent = pick(view, w.doc, ray({0, 0, 5}, {0, 0, -1}));
    ASSERT_TRUE(on_parent);
    EXPECT_EQ(on_parent->node, parent);
    // After a move the view follows the document, and picking with it.
    SetTransform move(parent, at(10, 0, 1));
    w.doc.apply(move);
    EXPECT_FALSE(pick(view, w.doc, ray({0, 0, 5}, {0, 0, -1})));
    const auto moved = pick(view, w.doc, ray({10, 0, 5}, {0, 0, -1}));
    ASSERT_TRUE(moved);
    EXPECT_EQ(moved->node, parent);
}

TEST(Picking, TheSampleRoomsSphereUnderItsPixelInTheArCamera)
{
    // What a click in the AR view does: the sample's camera, its sphere's centre projected into
    // a 1280 × 720 viewport, the ray back through that pixel.
    SceneDocument doc = loadSceneDocument(test::sourcePath("samples/ar_room/scene.json"), test::materialsFolder());
    SceneView view(doc);
    const Node* sphere = doc.findByName("sphere");
    ASSERT_NE(sphere, nullptr);
    const auto bounds = modelWorldBounds(view, sphere->id);
    ASSERT_TRUE(bounds);
    const ViewCamera camera = arViewCamera(doc.settings().camera, 1280, 720);
    const auto pixel = camera.project(0.5 * (bounds->min + bounds->max));
    ASSERT_TRUE(pixel);
    const auto hit = pick(view, doc, camera.ray(*pixel));
    ASSERT_TRUE(hit);
    EXPECT_EQ(hit->node, sphere->id);
    // 40 px to the side of the sphere's outline there is only the floor (not a document node).
    const auto edge = camera.project(glm::dvec3(bounds->max.x, 0.5 * (bounds->min.y + bounds->max.y), bounds->max.z));
    ASSERT_TRUE(edge);
    const double radius_px = glm::length(*edge - *pixel);
    EXPECT_FALSE(pick(view, doc, camera.ray(*pixel + glm::dvec2(radius_px + 40.0, 0.0))));
}
