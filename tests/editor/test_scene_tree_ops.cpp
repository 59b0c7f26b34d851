#include "editor_test_support.hpp"

#include <editor/core/scene_tree_ops.hpp>
#include <editor/core/transform_math.hpp>

#include <lumis/scene/document/document_file.hpp>
#include <support/error_text.hpp>

#include <fstream>

using namespace lumis;
using namespace lumis::editor;
using lumis::test::expectNear;
using test::addNode;
using test::errorOf;
namespace fs = std::filesystem;

namespace {

std::vector<std::string> namesOf(const SceneDocument& doc, const std::vector<NodeId>& ids)
{
    std::vector<std::string> out;
    for (NodeId id : ids)
        out.push_back(doc.node(id)->name);
    return out;
}

Transform at(double x, double y, double z)
{
    Transform t;
    t.position = {x, y, z};
    return t;
}

} // namespace

TEST(SceneTreeOps, CopyNames)
{
    SceneDocument doc = test::emptyDocument();
    addNode(doc, "ball");
    EXPECT_EQ(copyName(doc, "ball"), "ball 2");
    addNode(doc, "ball 2");
    EXPECT_EQ(copyName(doc, "ball"), "ball 3");
    EXPECT_EQ(copyName(doc, "ball 2"), "ball 3");
    EXPECT_EQ(copyName(doc, "ball 9"), "ball 10");
    EXPECT_EQ(copyName(doc, "table top"), "table top 2");
    EXPECT_EQ(copyName(doc, "room 2b"), "room 2b 2");
}

TEST(SceneTreeOps, DuplicateCopiesTheSubtreeAsOneStep)
{
    SceneDocument doc = test::emptyDocument();
    const NodeId lamp = addNode(doc, "lamp", kNoNode, at(1, 0, 0));
    const NodeId shade = addNode(doc, "shade", lamp);
    const NodeId bulb = addNode(doc, "bulb", shade);
    const NodeId other = addNode(doc, "other");
    // A script on the shade that names the bulb (inside the copy) and `other` (outside it).
    ScriptComponent script{"spin.lua", {{"target", NodeRef{bulb}}, {"look_at", NodeRef{other}}, {"speed", 2.0}}};
    AttachScript attach(shade, script);
    doc.apply(attach);
    CommandStack stack(doc);
    const std::vector<NodeId> copies = duplicateNodes(stack, doc, {lamp, bulb}); // the bulb goes with the lamp
    ASSERT_EQ(copies.size(), 1u);
    const Node& copy = *doc.node(copies[0]);
    EXPECT_EQ(copy.name, "lamp 2");
    EXPECT_EQ(copy.transform.position, glm::dvec3(1, 0, 0));
    EXPECT_EQ(doc.roots(), (std::vector<NodeId>{lamp, copies[0], other})); // right after the original
    ASSERT_EQ(copy.children.size(), 1u);
    const Node& shade_copy = *doc.node(copy.children[0]);
    EXPECT_EQ(shade_copy.name, "shade"); // only the copied root is renamed
    ASSERT_EQ(shade_copy.children.size(), 1u);
    const NodeId bulb_copy = shade_copy.children[0];
    EXPECT_NE(bulb_copy, bulb);
    EXPECT_EQ(std::get<NodeRef>(shade_copy.script->properties.at("target")).id, bulb_copy);
    EXPECT_EQ(std::get<NodeRef>(shade_copy.script->properties.at("look_at")).id, other);
    EXPECT_EQ(std::get<double>(shade_copy.script->properties.at("speed")), 2.0);
    EXPECT_EQ(doc.nodeCount(), 7u);
    stack.undo(); // one step removes all three copies
    EXPECT_EQ(doc.nodeCount(), 4u);
    EXPECT_FALSE(stack.canUndo());
    stack.redo();
    EXPECT_EQ(doc.nodeCount(), 7u);
    EXPECT_EQ(doc.node(copies[0])->name, "lamp 2"); // the same ids on redo
}

TEST(SceneTreeOps, DuplicateAChildKeepsItUnderItsParent)
{
    SceneDocument doc = test::emptyDocument();
    const NodeId table = addNode(doc, "table");
    const NodeId a = addNode(doc, "cup", table), b = addNode(doc, "plate", table);
    CommandStack stack(doc);
    const auto copies = duplicateNodes(stack, doc, {a});
    EXPECT_EQ(namesOf(doc, doc.node(table)->children), (std::vector<std::string>{"cup", "cup 2", "plate"}));
    EXPECT_EQ(doc.node(copies[0])->parent, table);
    (void)b;
    EXPECT_THROW(duplicateNodes(stack, doc, {12345}), Error);
    EXPECT_EQ(doc.nodeCount(), 4u);
}

TEST(SceneTreeOps, DeleteRemovesSubtreesAsOneStep)
{
    SceneDocument doc = test::emptyDocument();
    const NodeId a = addNode(doc, "a"), a1 = addNode(doc, "a1", a), b = addNode(doc, "b"), c = addNode(doc, "c");
    CommandStack stack(doc);
    deleteNodes(stack, doc, {a1, a, c});
    EXPECT_EQ(doc.roots(), std::vector<NodeId>{b});
    stack.undo();
    EXPECT_EQ(doc.roots(), (std::vector<NodeId>{a, b, c}));
    EXPECT_EQ(doc.node(a)->children, std::vector<NodeId>{a1});
    EXPECT_FALSE(stack.canUndo());
    // An unknown id refuses the whole delete.
    EXPECT_THROW(deleteNodes(stack, doc, {b, 999}), Error);
    EXPECT_NE(doc.node(b), nullptr);
}

TEST(SceneTreeOps, RenameAndVisibility)
{
    SceneDocument doc = test::emptyDocument();
    const NodeId a = addNode(doc, "a");
    CommandStack stack(doc);
    renameNode(stack, a, "sphere");
    setNodeVisible(stack, a, false);
    EXPECT_EQ(doc.node(a)->name, "sphere");
    EXPECT_FALSE(doc.node(a)->visible);
    stack.undo();
    EXPECT_TRUE(doc.node(a)->visible);
    stack.undo();
    EXPECT_EQ(doc.node(a)->name, "a");
    EXPECT_THROW(renameNode(stack, 77, "x"), Error);
}

TEST(SceneTreeOps, DropRulesRefuseCyclesAndSelf)
{
    SceneDocument doc = test::emptyDocument();
    const NodeId a = addNode(doc, "a"), a1 = addNode(doc, "a1", a), a11 = addNode(doc, "a11", a1), b = addNode(doc, "b");
    EXPECT_EQ(reparentRefusal(doc, a, a, DropPlace::Into), "cannot drop 'a' onto itself");
    EXPECT_EQ(reparentRefusal(doc, a, a11, DropPlace::Into), "cannot move 'a' into its own subtree ('a11' is inside it)");
    EXPECT_EQ(reparentRefusal(doc, a, a11, DropPlace::Before), "cannot move 'a' into its own subtree ('a1' is inside it)");
    EXPECT_EQ(reparentRefusal(doc, a, b, DropPlace::Into), "");
    EXPECT_EQ(reparentRefusal(doc, a11, kNoNode, DropPlace::Into), ""); // to the roots
    EXPECT_EQ(reparentRefusal(doc, a11, kNoNode, DropPlace::After), "nothing to drop 'a11' before or after");
    EXPECT_EQ(reparentRefusal(doc, 99, b, DropPlace::Into), "node 99 is not in the document");
    CommandStack stack(doc);
    EXPECT_THROW(reparentByDrop(stack, doc, a, a11, DropPlace::Into, false), Error);
    EXPECT_FALSE(stack.canUndo());
}

TEST(SceneTreeOps, DropRulesRefuseTooDeepATree)
{
    SceneDocument doc = test::emptyDocument();
    NodeId chain = addNode(doc, "level 1");
    for (int i = 2; i <= kMaxSceneDocumentTreeDepth; ++i)
        chain = addNode(doc, "level " + std::to_string(i), chain);
    const NodeId pair = addNode(doc, "pair"), pair_child = addNode(doc, "pair child", pair);
    (void)pair_child;
    EXPECT_EQ(reparentRefusal(doc, pair, chain, DropPlace::Into),
              "cannot move 'pair' there: the tree would be 66 levels deep (at most 64)");
    EXPECT_EQ(reparentRefusal(doc, pair, chain, DropPlace::After), "cannot move 'pair' there: the tree would be 65 levels deep (at most 64)");
    EXPECT_EQ(reparentRefusal(doc, pair, doc.node(chain)->parent, DropPlace::After), "");
}

TEST(SceneTreeOps, DropBeforeAfterAndIntoWithTheRightIndex)
{
    SceneDocument doc = test::emptyDocument();
    const NodeId a = addNode(doc, "a"), b = addNode(doc, "b"), c = addNode(doc, "c"), d = addNode(doc, "d");
    CommandStack stack(doc);
    reparentByDrop(stack, doc, a, c, DropPlace::After, false); // from before the target
    EXPECT_EQ(namesOf(doc, doc.roots()), (std::vector<std::string>{"b", "c", "a", "d"}));
    reparentByDrop(stack, doc, d, b, DropPlace::Before, false); // from after it
    EXPECT_EQ(namesOf(doc, doc.roots()), (std::vector<std::string>{"d", "b", "c", "a"}));
    reparentByDrop(stack, doc, a, b, DropPlace::Into, false);
    EXPECT_EQ(namesOf(doc, doc.roots()), (std::vector<std::string>{"d", "b", "c"}));
    EXPECT_EQ(doc.node(b)->children, std::vector<NodeId>{a});
    reparentByDrop(stack, doc, c, a, DropPlace::Before, false); // into b's children, before a
    EXPECT_EQ(doc.node(b)->children, (std::vector<NodeId>{c, a}));
    stack.undo();
    stack.undo();
    stack.undo();
    stack.undo();
    EXPECT_EQ(namesOf(doc, doc.roots()), (std::vector<std::string>{"a", "b", "c", "d"}));
}

TEST(SceneTreeOps, DropKeepsTheWorldTransformWhenAsked)
{
    SceneDocument doc = test::emptyDocument();
    Transform p = at(1, 2, 0);
    p.rotation_deg = {0, 0, 90};
    p.scale = glm::dvec3(2.0);
    const NodeId parent = addNode(doc, "parent", kNoNode, p);
    Transform ball_t = at(0.5, 0.5, 0.3);
    ball_t.rotation_deg = {0, 0, 10};
    const NodeId ball = addNode(doc, "ball", kNoNode, ball_t);
    const NodeId other = addNode(doc, "other", kNoNode, ball_t);
    CommandStack stack(doc);
    const glm::dmat4 before = worldMatrix(doc, ball);
    reparentByDrop(stack, doc, ball, parent, DropPlace::Into, true);
    EXPECT_EQ(doc.node(ball)->parent, parent);
    const glm::dmat4 after = worldMatrix(doc, ball);
    for (int col = 0; col < 4; ++col)
        expectNear(glm::dvec3(after[col]), glm::dvec3(before[col]), 1e-9);
    expectNear(doc.node(ball)->transform.scale, glm::dvec3(0.5), 1e-12);
    stack.undo(); // one step: parent and transform together
    EXPECT_EQ(doc.node(ball)->parent, kNoNode);
    EXPECT_EQ(doc.node(ball)->transform, ball_t);
    // Without keep_world the local transform stays, so it moves in the world.
    reparentByDrop(stack, doc, other, parent, DropPlace::Into, false);
    EXPECT_EQ(doc.node(other)->transform, ball_t);
}

TEST(SceneTreeOps, AddModelNodeStoresThePathRelativeToTheScene)
{
    test::ScratchFolder scratch;
    fs::create_directories(scratch.path() / "models");
    fs::copy_file(test::sourcePath("data/models/sphere.glb"), scratch.path() / "models" / "ball.glb");
    std::ofstream(scratch.file("room.json")) << R"({"lumis_scene": 1, "next_id": 1, "settings": {}, "nodes": []})";
    SceneDocument doc = loadSceneDocument(scratch.file("room.json"), test::materialsFolder());
    CommandStack stack(doc);
    const NodeId ball = addModelNode(stack, doc, scratch.file("models/ball.glb"), kNoNode, at(0, 0, 0.5));
    const Node& n = *doc.node(ball);
    EXPECT_EQ(n.name, "ball");
    EXPECT_EQ(n.model->path, "models/ball.glb");
    ASSERT_TRUE(n.material);
    EXPECT_EQ(n.material->name, "lambert");
    EXPECT_EQ(n.transform.position.z, 0.5);
    const NodeId again = addModelNode(stack, doc, scratch.file("models/ball.glb"), ball);
    EXPECT_EQ(doc.node(again)->name, "ball 2");
    EXPECT_EQ(doc.node(again)->parent, ball);
    stack.undo();
    stack.undo();
    EXPECT_EQ(doc.nodeCount(), 0u);

    const std::string missing = errorOf([&] { addModelNode(stack, doc, scratch.file("models/none.glb")); });
    EXPECT_NE(missing.find("none.glb: no such file"), std::string::npos) << missing;
    fs::copy_file(test::sourcePath("data/models/sphere.glb"), scratch.path().parent_path() / "outside_ball.glb",
                  fs::copy_options::overwrite_existing);
    const std::string outside = errorOf([&] {
        addModelNode(stack, doc, (scratch.path().parent_path() / "outside_ball.glb").string());
    });
    EXPECT_NE(outside.find("outside the scene's folder"), std::string::npos) << outside;
    fs::remove(scratch.path().parent_path() / "outside_ball.glb");
    EXPECT_EQ(doc.nodeCount(), 0u);
}

TEST(SceneTreeOps, AddLightNode)
{
    SceneDocument doc = test::emptyDocument();
    CommandStack stack(doc);
    const NodeId lamp = addLightNode(stack, doc, VirtualLightKind::Spot, kNoNode, at(0, 0, 2));
    const Node& n = *doc.node(lamp);
    EXPECT_EQ(n.name, "spot light");
    ASSERT_TRUE(n.light);
    EXPECT_EQ(n.light->kind, VirtualLightKind::Spot);
    EXPECT_TRUE(n.light->enabled);
    EXPECT_FALSE(n.model);
    EXPECT_EQ(doc.node(addLightNode(stack, doc, VirtualLightKind::Spot))->name, "spot light 2");
    EXPECT_EQ(doc.node(addLightNode(stack, doc, VirtualLightKind::Point, lamp))->parent, lamp);
    EXPECT_EQ(doc.node(addLightNode(stack, doc, VirtualLightKind::Directional))->name, "directional light");
    EXPECT_THROW(addLightNode(stack, doc, VirtualLightKind::Point, 999), Error);
}

// Reordering siblings by dropping a node on the gap before or after another (the tree panel's
// top and bottom quarters of a row).
TEST(TreeReorder, TheRowsQuartersAreBeforeIntoAndAfter)
{
    EXPECT_EQ(dropPlaceInRow(0.0), DropPlace::Before);
    EXPECT_EQ(dropPlaceInRow(0.24), DropPlace::Before);
    EXPECT_EQ(dropPlaceInRow(0.25), DropPlace::Into);
    EXPECT_EQ(dropPlaceInRow(0.5), DropPlace::Into);
    EXPECT_EQ(dropPlaceInRow(0.75), DropPlace::Into);
    EXPECT_EQ(dropPlaceInRow(0.76), DropPlace::After);
    EXPECT_EQ(dropPlaceInRow(1.0), DropPlace::After);
}

TEST(TreeReorder, MovesAmongSiblingsAsOneUndoStep)
{
    SceneDocument doc = test::emptyDocument();
    const NodeId room = addNode(doc, "room");
    const NodeId a = addNode(doc, "a", room), b = addNode(doc, "b", room), c = addNode(doc, "c", room);
    CommandStack stack(doc);
    int reparented = 0;
    doc.subscribe([&](const Change& change) { reparented += change.kind == ChangeKind::Reparented; });
    // c to the front (before a), then a to the end (after c … after b).
    EXPECT_TRUE(reparentByDrop(stack, doc, c, a, DropPlace::Before, true));
    EXPECT_EQ(namesOf(doc, doc.node(room)->children), (std::vector<std::string>{"c", "a", "b"}));
    EXPECT_TRUE(reparentByDrop(stack, doc, a, b, DropPlace::After, true));
    EXPECT_EQ(namesOf(doc, doc.node(room)->children), (std::vector<std::string>{"c", "b", "a"}));
    EXPECT_EQ(reparented, 2);
    EXPECT_EQ(stack.size(), 2u);
    EXPECT_EQ(doc.node(a)->parent, room);
    stack.undo();
    EXPECT_EQ(namesOf(doc, doc.node(room)->children), (std::vector<std::string>{"c", "a", "b"}));
    stack.undo();
    EXPECT_EQ(namesOf(doc, doc.node(room)->children), (std::vector<std::string>{"a", "b", "c"}));
    stack.redo();
    EXPECT_EQ(namesOf(doc, doc.node(room)->children), (std::vector<std::string>{"c", "a", "b"}));
}

TEST(TreeReorder, DroppingOnItsOwnGapRecordsNothing)
{
    SceneDocument doc = test::emptyDocument();
    const NodeId a = addNode(doc, "a"), b = addNode(doc, "b"), c = addNode(doc, "c");
    CommandStack stack(doc);
    EXPECT_FALSE(reparentByDrop(stack, doc, b, a, DropPlace::After, true));  // the gap between a and b
    EXPECT_FALSE(reparentByDrop(stack, doc, b, c, DropPlace::Before, true)); // the gap between b and c
    EXPECT_FALSE(reparentByDrop(stack, doc, c, b, DropPlace::After, false));  // right after b: where it is
    EXPECT_EQ(stack.size(), 0u);
    EXPECT_FALSE(stack.canUndo());
    EXPECT_EQ(namesOf(doc, doc.roots()), (std::vector<std::string>{"a", "b", "c"}));
    // Into its own parent when it is the last child already: nothing; when it is not: to the end.
    const NodeId x = addNode(doc, "x", a), y = addNode(doc, "y", a);
    EXPECT_FALSE(reparentByDrop(stack, doc, y, a, DropPlace::Into, true));
    EXPECT_TRUE(reparentByDrop(stack, doc, x, a, DropPlace::Into, true));
    EXPECT_EQ(namesOf(doc, doc.node(a)->children), (std::vector<std::string>{"y", "x"}));
    EXPECT_EQ(stack.size(), 1u);
}

TEST(TreeReorder, BeforeAnotherParentsChildMovesItThereKeepingItsWorldPlace)
{
    SceneDocument doc = test::emptyDocument();
    Transform lifted;
    lifted.position = {0, 0, 1};
    const NodeId shelf = addNode(doc, "shelf", kNoNode, lifted);
    const NodeId cup = addNode(doc, "cup", shelf), plate = addNode(doc, "plate", shelf);
    Transform here;
    here.position = {0.5, 0, 0};
    const NodeId ball = addNode(doc, "ball", kNoNode, here);
    CommandStack stack(doc);
    EXPECT_TRUE(reparentByDrop(stack, doc, ball, plate, DropPlace::Before, true));
    EXPECT_EQ(namesOf(doc, doc.node(shelf)->children), (std::vector<std::string>{"cup", "ball", "plate"}));
    test::expectNear(doc.node(ball)->transform.position, {0.5, 0, -1}); // the same place in the world
    (void)cup;
    stack.undo();
    EXPECT_EQ(namesOf(doc, doc.roots()), (std::vector<std::string>{"shelf", "ball"}));
    test::expectNear(doc.node(ball)->transform.position, {0.5, 0, 0});
}
