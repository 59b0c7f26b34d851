#include "editor_test_support.hpp"

#include <editor/core/selection.hpp>

using namespace lumis;
using namespace lumis::editor;
using lumis::test::addNode;

TEST(Selection, SingleAndCtrlMultiSelect)
{
    SceneDocument doc = test::emptyDocument();
    const NodeId a = addNode(doc, "a"), b = addNode(doc, "b"), c = addNode(doc, "c");
    Selection sel(doc);
    EXPECT_TRUE(sel.empty());
    EXPECT_EQ(sel.primary(), kNoNode);
    sel.select(a);
    EXPECT_EQ(sel.nodes(), std::vector<NodeId>{a});
    sel.toggle(b);
    sel.toggle(c);
    EXPECT_EQ(sel.nodes(), (std::vector<NodeId>{a, b, c}));
    EXPECT_EQ(sel.primary(), c);
    sel.toggle(c); // ctrl+click on a selected node removes it
    EXPECT_EQ(sel.primary(), b);
    sel.add(a); // already there: becomes primary
    EXPECT_EQ(sel.nodes(), (std::vector<NodeId>{b, a}));
    sel.select(c); // a plain click: only c
    EXPECT_EQ(sel.nodes(), std::vector<NodeId>{c});
    sel.select(999); // unknown ids are ignored
    EXPECT_EQ(sel.nodes(), std::vector<NodeId>{c});
    sel.clear();
    EXPECT_TRUE(sel.empty());
}

TEST(Selection, VersionChangesOnlyWithTheSelection)
{
    SceneDocument doc = test::emptyDocument();
    const NodeId a = addNode(doc, "a");
    Selection sel(doc);
    const auto v0 = sel.version();
    sel.select(a);
    const auto v1 = sel.version();
    EXPECT_NE(v1, v0);
    sel.select(a); // the same selection again
    EXPECT_EQ(sel.version(), v1);
    sel.clear();
    EXPECT_NE(sel.version(), v1);
}

TEST(Selection, RemovedNodesLeaveItAndUndoDoesNotBringThemBack)
{
    SceneDocument doc = test::emptyDocument();
    const NodeId parent = addNode(doc, "parent"), child = addNode(doc, "child", parent), other = addNode(doc, "other");
    CommandStack stack(doc);
    Selection sel(doc);
    sel.select(child);
    sel.add(other);
    stack.execute(std::make_unique<RemoveNode>(parent)); // takes the child with it
    EXPECT_EQ(sel.nodes(), std::vector<NodeId>{other});
    stack.undo();
    EXPECT_EQ(sel.nodes(), std::vector<NodeId>{other});
    EXPECT_NE(doc.node(child), nullptr);
}

TEST(Selection, TopLevelDropsNodesUnderSelectedAncestors)
{
    SceneDocument doc = test::emptyDocument();
    const NodeId a = addNode(doc, "a"), a1 = addNode(doc, "a1", a), a11 = addNode(doc, "a11", a1);
    const NodeId b = addNode(doc, "b"), b1 = addNode(doc, "b1", b);
    Selection sel(doc);
    sel.select(a11);
    sel.add(b1);
    sel.add(a);
    EXPECT_EQ(sel.topLevel(), (std::vector<NodeId>{a, b1})); // document order, a11 goes with a
}
