// AddNode ignores the id of the node it is given: a copy of an existing node gets a fresh id,
// keeps it through undo and redo, and the original is untouched.
#include <lumis/scene/document/commands.hpp>

#include <gtest/gtest.h>

#include <memory>

namespace {

using namespace lumis;

const std::string kMaterials = std::string(LUMIS_SOURCE_DIR) + "/materials";

TEST(DocumentAddNode, ACopyOfAnExistingNodeGetsItsOwnId)
{
    SceneDocument doc{loadMaterialLibrary(kMaterials), kMaterials};
    CommandStack stack{doc};
    Node ball;
    ball.name = "ball";
    auto first = std::make_unique<AddNode>(ball);
    const AddNode* added = first.get();
    stack.execute(std::move(first));
    const NodeId original = added->id();

    Node copy = *doc.node(original); // carries the original's id
    copy.name = "ball 2";
    auto second = std::make_unique<AddNode>(copy);
    const AddNode* copied = second.get();
    ASSERT_NO_THROW(stack.execute(std::move(second)));
    const NodeId fresh = copied->id();
    EXPECT_NE(fresh, original);
    EXPECT_EQ(doc.node(original)->name, "ball");
    EXPECT_EQ(doc.node(fresh)->name, "ball 2");
    stack.undo();
    EXPECT_EQ(doc.node(fresh), nullptr);
    stack.redo();
    ASSERT_NE(doc.node(fresh), nullptr); // redo brings back the same id
    EXPECT_EQ(doc.node(fresh)->name, "ball 2");
}

} // namespace
