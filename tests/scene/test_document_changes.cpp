// The scene document's change signal: exactly which Change (kind, node, key) each command and
// its undo announce, delivered after the command with the document already changed, nothing for
// a refused command. A view updates from these alone, so each must be exact.
#include <lumis/core/error.hpp>
#include <lumis/scene/document/commands.hpp>

#include <gtest/gtest.h>

#include <memory>

namespace lumis {
// How GoogleTest prints a Change that differs (found by argument-dependent lookup; this file only).
static void PrintTo(const Change& c, std::ostream* out)
{
    *out << "{kind " << static_cast<int>(c.kind) << ", node " << c.node << ", key '" << c.key << "'}";
}
} // namespace lumis

namespace {

using namespace lumis;

const std::string kMaterials = std::string(LUMIS_SOURCE_DIR) + "/materials";

class Changes : public ::testing::Test {
protected:
    void SetUp() override
    {
        handle = doc.subscribe([this](const Change& c) { seen.push_back(c); });
    }

    // What one command announces.
    std::vector<Change> changesOf(std::unique_ptr<Command> command)
    {
        seen.clear();
        stack.execute(std::move(command));
        return seen;
    }
    std::vector<Change> changesOfUndo()
    {
        seen.clear();
        stack.undo();
        return seen;
    }

    NodeId add(const std::string& name, NodeId parent = kNoNode)
    {
        Node n;
        n.name = name;
        n.material = MaterialComponent{};
        auto command = std::make_unique<AddNode>(n, parent);
        const AddNode* added = command.get();
        stack.execute(std::move(command));
        return added->id();
    }

    SceneDocument doc{loadMaterialLibrary(kMaterials), kMaterials};
    CommandStack stack{doc};
    std::vector<Change> seen;
    int handle = 0;
};

using C = std::vector<Change>;

TEST_F(Changes, EachCommandAnnouncesWhatItTouched)
{
    Node lamp;
    lamp.name = "lamp";
    lamp.material = MaterialComponent{};
    auto add_lamp = std::make_unique<AddNode>(lamp);
    const AddNode* added = add_lamp.get();
    EXPECT_EQ(changesOf(std::move(add_lamp)), (C{{ChangeKind::NodeAdded, 1, {}}}));
    const NodeId id = added->id();
    ASSERT_EQ(id, 1u);

    Transform t;
    t.position = {0, 0, 1};
    EXPECT_EQ(changesOf(std::make_unique<SetTransform>(id, t)), (C{{ChangeKind::Transform, id, {}}}));
    EXPECT_EQ(changesOf(std::make_unique<SetParameter>(id, "albedo", std::vector<double>{1, 0, 0})),
              (C{{ChangeKind::Parameter, id, "albedo"}}));
    EXPECT_EQ(changesOf(std::make_unique<SetParameter>(id, "albedo", std::nullopt)), (C{{ChangeKind::Parameter, id, "albedo"}}));
    MaterialComponent glossy;
    glossy.name = "blinn_phong";
    EXPECT_EQ(changesOf(std::make_unique<SetMaterial>(id, glossy)), (C{{ChangeKind::Material, id, {}}}));
    EXPECT_EQ(changesOf(std::make_unique<SetVariant>(id, std::vector<std::string>{"SHADOWS"})), (C{{ChangeKind::Material, id, {}}}));
    EXPECT_EQ(changesOf(std::make_unique<SetModel>(id, ModelComponent{"lamp.glb"})), (C{{ChangeKind::Model, id, {}}}));
    EXPECT_EQ(changesOf(std::make_unique<SetVisible>(id, false)), (C{{ChangeKind::Visibility, id, {}}}));
    EXPECT_EQ(changesOf(std::make_unique<Rename>(id, "desk lamp")), (C{{ChangeKind::Renamed, id, {}}}));
    EXPECT_EQ(changesOf(std::make_unique<AttachScript>(id, ScriptComponent{"scripts/spin.lua", {}})), (C{{ChangeKind::Script, id, {}}}));
    EXPECT_EQ(changesOf(std::make_unique<SetProperty>(id, "speed", PropertyValue{2.0})), (C{{ChangeKind::Property, id, "speed"}}));
    EXPECT_EQ(changesOf(std::make_unique<DetachScript>(id)), (C{{ChangeKind::Script, id, {}}}));
    VirtualLightComponent light;
    EXPECT_EQ(changesOf(std::make_unique<SetLight>(id, light)), (C{{ChangeKind::Light, id, {}}}));
    EXPECT_EQ(changesOf(std::make_unique<SetSettings>(doc.settings())), (C{{ChangeKind::Settings, kNoNode, {}}}));
    const NodeId table = add("table");
    EXPECT_EQ(changesOf(std::make_unique<Reparent>(id, table)), (C{{ChangeKind::Reparented, id, {}}}));

    // Undo announces the same part again.
    EXPECT_EQ(changesOfUndo(), (C{{ChangeKind::Reparented, id, {}}}));
    stack.undo(); // the table
    stack.undo(); // the settings
    EXPECT_EQ(changesOfUndo(), (C{{ChangeKind::Light, id, {}}}));
}

TEST_F(Changes, ASubtreeIsAnnouncedNodeByNode)
{
    const NodeId a = add("a");
    const NodeId b = add("b", a);
    const NodeId c = add("c", b);
    const NodeId d = add("d", a);
    // Removed: children before parents. Back: parents before children, in the tree's order.
    EXPECT_EQ(changesOf(std::make_unique<RemoveNode>(a)),
              (C{{ChangeKind::NodeRemoved, d, {}}, {ChangeKind::NodeRemoved, c, {}}, {ChangeKind::NodeRemoved, b, {}},
                 {ChangeKind::NodeRemoved, a, {}}}));
    EXPECT_EQ(changesOfUndo(), (C{{ChangeKind::NodeAdded, a, {}}, {ChangeKind::NodeAdded, b, {}}, {ChangeKind::NodeAdded, c, {}},
                                  {ChangeKind::NodeAdded, d, {}}}));
}

TEST_F(Changes, ADragAnnouncesEachStepAndItsUndoOnce)
{
    const NodeId a = add("a");
    seen.clear();
    stack.beginGesture();
    for (int k = 0; k < 100; ++k)
        stack.execute(std::make_unique<SetParameter>(a, "exposure", std::vector<double>{k * 0.5}));
    stack.endGesture();
    EXPECT_EQ(seen.size(), 100u);
    EXPECT_EQ(seen.back(), (Change{ChangeKind::Parameter, a, "exposure"}));
    EXPECT_EQ(changesOfUndo(), (C{{ChangeKind::Parameter, a, "exposure"}})); // the merged command: one uniform, once
}

TEST_F(Changes, ListenersSeeTheChangedDocumentAndNothingForARefusedCommand)
{
    const NodeId a = add("a");
    glm::dvec3 seen_position{-1.0};
    const int peek = doc.subscribe([&](const Change& c) {
        if (c.kind == ChangeKind::Transform)
            seen_position = doc.node(c.node)->transform.position;
    });
    Transform t;
    t.position = {4, 5, 6};
    stack.execute(std::make_unique<SetTransform>(a, t));
    EXPECT_EQ(seen_position, glm::dvec3(4, 5, 6));

    seen.clear();
    EXPECT_THROW(stack.execute(std::make_unique<SetParameter>(a, "exposure", std::vector<double>{-1})), Error);
    EXPECT_THROW(stack.execute(std::make_unique<Reparent>(a, a)), Error);
    EXPECT_TRUE(seen.empty());

    doc.unsubscribe(peek);
    doc.unsubscribe(handle);
    stack.execute(std::make_unique<SetVisible>(a, false));
    EXPECT_TRUE(seen.empty());
}

TEST_F(Changes, AListenerMayApplyACommandOfItsOwn)
{
    // A script reacting to a change (a light follower) changes the document from inside a listener.
    const NodeId a = add("a"), b = add("b");
    const int follow = doc.subscribe([&](const Change& c) {
        if (c.kind == ChangeKind::Transform && c.node == a) {
            SetTransform copy(b, doc.node(a)->transform);
            doc.apply(copy);
        }
    });
    seen.clear();
    Transform t;
    t.position = {1, 1, 1};
    stack.execute(std::make_unique<SetTransform>(a, t));
    EXPECT_EQ(doc.node(b)->transform.position, glm::dvec3(1, 1, 1));
    EXPECT_EQ(seen, (C{{ChangeKind::Transform, a, {}}, {ChangeKind::Transform, b, {}}})); // the recorder subscribed first
    doc.unsubscribe(follow);
}

TEST_F(Changes, AListenerThatThrowsStopsNeitherTheOthersNorTheCommand)
{
    const NodeId a = add("a");
    std::vector<std::string> failures;
    doc.setListenerErrorHandler([&](const std::string& m) { failures.push_back(m); });
    doc.unsubscribe(handle);
    const int thrower = doc.subscribe([](const Change&) { throw Error("view broke"); });
    handle = doc.subscribe([this](const Change& c) { seen.push_back(c); }); // after the thrower
    const int odd = doc.subscribe([](const Change&) { throw 42; });
    seen.clear();
    Transform t;
    t.position = {2, 0, 0};
    EXPECT_NO_THROW(stack.execute(std::make_unique<SetTransform>(a, t)));
    EXPECT_EQ(seen, (C{{ChangeKind::Transform, a, {}}}));
    EXPECT_EQ(failures, (std::vector<std::string>{"a scene document listener failed: view broke",
                                                  "a scene document listener failed: an exception that is not a "
                                                  "std::exception"}));
    // The command was recorded: it undoes.
    ASSERT_TRUE(stack.canUndo());
    stack.undo();
    EXPECT_EQ(doc.node(a)->transform.position, glm::dvec3(0, 0, 0));
    doc.unsubscribe(thrower);
    doc.unsubscribe(odd);
}

} // namespace
