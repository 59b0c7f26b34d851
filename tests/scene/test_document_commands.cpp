// Scene document commands: undo/redo sequences (a removed subtree comes back with its ids), a
// drag inside a gesture is one undo step, cycles and bad values are refused naming the node and
// what was wrong, and a refused command changes and records nothing. No GL: the document is data.
#include <lumis/core/error.hpp>
#include <lumis/scene/document/commands.hpp>
#include "support/error_text.hpp"
#include "support/temp_dir.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <memory>

namespace {

using namespace lumis;
using lumis::test::contains;
using lumis::test::errorOf;

const std::string kMaterials = std::string(LUMIS_SOURCE_DIR) + "/materials";

class Commands : public ::testing::Test {
protected:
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

    template <typename C, typename... Args>
    void run(Args&&... args)
    {
        stack.execute(std::make_unique<C>(std::forward<Args>(args)...));
    }

    // The tree as text, e.g. "r(a(b c) d)", to compare shapes and order.
    std::string tree() const
    {
        std::string out;
        const std::function<void(NodeId)> write = [&](NodeId id) {
            const Node& n = *doc.node(id);
            out += n.name;
            if (!n.children.empty()) {
                out += "(";
                for (std::size_t k = 0; k < n.children.size(); ++k) {
                    if (k)
                        out += " ";
                    write(n.children[k]);
                }
                out += ")";
            }
        };
        for (std::size_t k = 0; k < doc.roots().size(); ++k) {
            if (k)
                out += " ";
            write(doc.roots()[k]);
        }
        return out;
    }

    std::vector<double> albedo(NodeId id) const
    {
        const auto& p = doc.node(id)->material->parameters;
        const auto it = p.find("albedo");
        return it == p.end() ? std::vector<double>{} : it->second;
    }

    SceneDocument doc{loadMaterialLibrary(kMaterials), kMaterials};
    CommandStack stack{doc};
};

TEST_F(Commands, UndoAndRedoWalkBackAndForth)
{
    const NodeId a = add("a");
    Transform moved;
    moved.position = {1, 2, 3};
    run<SetTransform>(a, moved);
    run<Rename>(a, "lamp");
    run<SetVisible>(a, false);
    EXPECT_EQ(stack.undoLabel(), "Hide node 1");

    stack.undo();
    EXPECT_TRUE(doc.node(a)->visible);
    stack.undo();
    EXPECT_EQ(doc.node(a)->name, "a");
    EXPECT_EQ(doc.node(a)->transform.position, glm::dvec3(1, 2, 3));
    stack.undo();
    EXPECT_EQ(doc.node(a)->transform, Transform{});
    stack.redo();
    stack.redo();
    EXPECT_EQ(doc.node(a)->name, "lamp");
    EXPECT_EQ(doc.node(a)->transform.position, glm::dvec3(1, 2, 3));
    EXPECT_TRUE(stack.canRedo());

    // A new command drops what could be redone.
    run<SetVisible>(a, false);
    EXPECT_FALSE(stack.canRedo());
    stack.undo();
    stack.undo();
    stack.undo();
    stack.undo();
    EXPECT_EQ(doc.nodeCount(), 0u);
    EXPECT_FALSE(stack.canUndo());
    stack.undo(); // nothing left: a no-op
    stack.redo();
    ASSERT_NE(doc.node(a), nullptr); // redo of AddNode brings back the same id
    EXPECT_EQ(doc.node(a)->name, "a");
}

TEST_F(Commands, RemovingASubtreeAndUndoingRestoresItsIdsPlaceAndContents)
{
    const NodeId r = add("r");
    const NodeId a = add("a", r);
    const NodeId b = add("b", a);
    const NodeId c = add("c", a);
    add("d", r);
    run<SetParameter>(c, "albedo", std::vector<double>{0.2, 0.3, 0.4});
    ASSERT_EQ(tree(), "r(a(b c) d)");

    run<RemoveNode>(a);
    EXPECT_EQ(tree(), "r(d)");
    EXPECT_EQ(doc.nodeCount(), 2u);
    EXPECT_EQ(doc.node(b), nullptr);
    stack.undo();
    EXPECT_EQ(tree(), "r(a(b c) d)"); // first child again, not appended
    EXPECT_EQ(doc.node(a)->children, (std::vector<NodeId>{b, c}));
    EXPECT_EQ(doc.node(c)->parent, a);
    EXPECT_EQ(albedo(c), (std::vector<double>{0.2, 0.3, 0.4}));
    stack.redo();
    EXPECT_EQ(tree(), "r(d)");
    stack.undo();
    EXPECT_EQ(tree(), "r(a(b c) d)");

    // Ids are never reused: a node added after a removal gets a fresh one.
    run<RemoveNode>(b);
    const NodeId e = add("e");
    EXPECT_GT(e, c);
    EXPECT_NE(e, b);
    EXPECT_TRUE(contains(errorOf([&] { run<SetVisible>(b, false); }), "no node 3 in the document (it was removed)"));
}

TEST_F(Commands, ADragInsideAGestureIsOneUndoStep)
{
    const NodeId a = add("a");
    const std::size_t before = stack.size();
    stack.beginGesture();
    for (int k = 1; k <= 100; ++k)
        run<SetParameter>(a, "albedo", std::vector<double>{k / 100.0, 0.5, 0.5});
    stack.endGesture();
    EXPECT_EQ(stack.size(), before + 1);
    EXPECT_EQ(albedo(a), (std::vector<double>{1.0, 0.5, 0.5}));
    stack.undo();
    EXPECT_EQ(albedo(a), std::vector<double>{}); // back to the schema's default, as before the drag
    stack.redo();
    EXPECT_EQ(albedo(a), (std::vector<double>{1.0, 0.5, 0.5}));

    // Without a gesture each command is its own step; two gestures are two steps.
    for (int k = 0; k < 3; ++k)
        run<SetParameter>(a, "exposure", std::vector<double>{1.0 + k});
    EXPECT_EQ(stack.size(), before + 4);
    for (int g = 0; g < 2; ++g) {
        stack.beginGesture();
        run<SetParameter>(a, "exposure", std::vector<double>{5.0 + g});
        run<SetParameter>(a, "exposure", std::vector<double>{6.0 + g});
        stack.endGesture();
    }
    EXPECT_EQ(stack.size(), before + 6);
}

TEST_F(Commands, AGestureOverSeveralNodesUndoesThemTogether)
{
    const NodeId a = add("a"), b = add("b");
    Transform t;
    stack.beginGesture();
    for (int k = 1; k <= 10; ++k) {
        t.position = {k, 0, 0};
        run<SetTransform>(a, t);
        run<SetTransform>(b, t); // alternating keys: kept as separate commands inside one step
    }
    stack.beginGesture(); // nested: joins the outer one
    run<Rename>(a, "moved");
    stack.endGesture();
    stack.endGesture();
    EXPECT_EQ(stack.size(), 3u);
    stack.undo();
    EXPECT_EQ(doc.node(a)->transform.position, glm::dvec3(0.0));
    EXPECT_EQ(doc.node(b)->transform.position, glm::dvec3(0.0));
    EXPECT_EQ(doc.node(a)->name, "a");
    stack.redo();
    EXPECT_EQ(doc.node(b)->transform.position, glm::dvec3(10, 0, 0));
    EXPECT_EQ(doc.node(a)->name, "moved");
}

TEST_F(Commands, ReparentRefusesCyclesAndKeepsOrder)
{
    const NodeId a = add("a");
    const NodeId b = add("b", a);
    const NodeId c = add("c", b);
    const NodeId d = add("d");
    const std::size_t steps = stack.size();
    const std::string cycle = errorOf([&] { run<Reparent>(a, c); });
    EXPECT_TRUE(contains(cycle, "cannot move node 1 ('a') under node 3 ('c'): that node is inside it (a cycle)")) << cycle;
    EXPECT_TRUE(contains(errorOf([&] { run<Reparent>(b, b); }), "a node cannot be its own parent"));
    EXPECT_TRUE(contains(errorOf([&] { run<Reparent>(b, 77); }), "no node 77 in the document"));
    EXPECT_EQ(tree(), "a(b(c)) d");
    EXPECT_EQ(stack.size(), steps); // refused: nothing recorded

    run<Reparent>(c, kNoNode, 0);
    EXPECT_EQ(tree(), "c a(b) d");
    run<Reparent>(d, a, 0);
    EXPECT_EQ(tree(), "c a(d b)");
    stack.undo();
    EXPECT_EQ(tree(), "c a(b) d");
    stack.undo();
    EXPECT_EQ(tree(), "a(b(c)) d");
}

TEST_F(Commands, BadValuesAreRefusedNamingTheNodeAndWhatWasWrong)
{
    const NodeId a = add("ball");
    const auto error = [&](auto make) { return errorOf([&] { stack.execute(make()); }); };
    using V = std::vector<double>;

    const std::string unknown = error([&] { return std::make_unique<SetParameter>(a, "albdo", V{0.5, 0.5, 0.5}); });
    EXPECT_TRUE(contains(unknown, "node 1 ('ball') material.parameters.albdo")) << unknown;
    EXPECT_TRUE(contains(unknown, "has no parameter 'albdo'")) << unknown;
    const std::string arity = error([&] { return std::make_unique<SetParameter>(a, "albedo", V{0.5}); });
    EXPECT_TRUE(contains(arity, "node 1 ('ball') material.parameters.albedo: parameter 'albedo' of material 'lambert' takes 3 number(s), got 1"))
        << arity;
    const std::string range = error([&] { return std::make_unique<SetParameter>(a, "exposure", V{100}); });
    EXPECT_TRUE(contains(range, "node 1 ('ball') material.parameters.exposure: 100 is outside [0, 64]")) << range;
    const std::string reset = error([&] { return std::make_unique<SetParameter>(a, "shininess", std::nullopt); });
    EXPECT_TRUE(contains(reset, "has no parameter 'shininess'")) << reset;

    const std::string variant = error([&] { return std::make_unique<SetVariant>(a, std::vector<std::string>{"GLOSSY"}); });
    EXPECT_TRUE(contains(variant, "node 1 ('ball') material.variant[0]: material 'lambert'")) << variant;
    EXPECT_TRUE(contains(variant, "has no variant switch 'GLOSSY'")) << variant;
    const std::string exclusive =
        error([&] { return std::make_unique<SetVariant>(a, std::vector<std::string>{"IBL_FRESNEL", "IBL_REFLECTION"}); });
    EXPECT_TRUE(contains(exclusive, "at most one of its exclusive switches")) << exclusive;
    MaterialComponent unknown_material;
    unknown_material.name = "velvet";
    const std::string material = error([&] { return std::make_unique<SetMaterial>(a, unknown_material); });
    EXPECT_TRUE(contains(material, "node 1 ('ball') material.name: no material 'velvet' in " + kMaterials)) << material;

    Transform flat;
    flat.scale.z = 0.0;
    EXPECT_TRUE(contains(error([&] { return std::make_unique<SetTransform>(a, flat); }),
                         "node 1 ('ball') transform.scale[2]: must be positive, not 0"));
    Transform nan;
    nan.position.x = std::nan("");
    EXPECT_TRUE(contains(error([&] { return std::make_unique<SetTransform>(a, nan); }), "transform.position[0]: expected a finite number"));

    VirtualLightComponent spot;
    spot.kind = VirtualLightKind::Spot;
    spot.spot_angle_deg = 120;
    EXPECT_TRUE(contains(error([&] { return std::make_unique<SetLight>(a, spot); }),
                         "node 1 ('ball') light.spot_angle_deg: expected a half-angle in (0, 90] degrees, not 120"));

    EXPECT_TRUE(contains(error([&] { return std::make_unique<SetProperty>(a, "speed", PropertyValue{1.0}); }),
                         "node 1 ('ball') has no script, so no property 'speed'"));
    EXPECT_TRUE(contains(error([&] { return std::make_unique<AttachScript>(a, ScriptComponent{"../../etc/spin.lua", {}}); }),
                         "node 1 ('ball') script.path: '../../etc/spin.lua' is outside the scene's folder"));
    run<AttachScript>(a, ScriptComponent{"scripts/spin.lua", {}});
    EXPECT_TRUE(contains(error([&] { return std::make_unique<SetProperty>(a, "2fast", PropertyValue{1.0}); }),
                         "'2fast' is not a property name"));
    EXPECT_TRUE(contains(error([&] { return std::make_unique<SetProperty>(a, "target", PropertyValue{NodeRef{42}}); }),
                         "node 1 ('ball') script.properties.target: refers to node 42, an id the document never had"));
    EXPECT_TRUE(contains(error([&] { return std::make_unique<SetProperty>(a, "tint", PropertyValue{Colour{{1, -1, 0}}}); }),
                         "script.properties.tint[1]: a colour is not negative"));
    EXPECT_TRUE(contains(error([&] { return std::make_unique<Rename>(a, std::string("\xff\xfe")); }), "is not valid UTF-8"));
    EXPECT_TRUE(contains(error([&] { return std::make_unique<AddNode>(Node{}, 99); }), "no node 99 in the document"));

    // Nothing of that reached the document.
    EXPECT_EQ(doc.node(a)->material->parameters.size(), 0u);
    EXPECT_EQ(doc.node(a)->script->properties.size(), 0u);
    EXPECT_FALSE(doc.node(a)->light.has_value());
    EXPECT_EQ(doc.nodeCount(), 1u);
}

TEST_F(Commands, TheCleanMarkerFollowsTheSavedStep)
{
    const NodeId a = add("a");
    stack.markClean();
    EXPECT_TRUE(stack.isClean());
    run<Rename>(a, "b");
    EXPECT_FALSE(stack.isClean());
    stack.undo();
    EXPECT_TRUE(stack.isClean());
    stack.undo();
    EXPECT_FALSE(stack.isClean());
    stack.redo();
    EXPECT_TRUE(stack.isClean());
    // The saved step is dropped by a new branch: the document can no longer be back at it.
    run<Rename>(a, "b");
    stack.markClean();
    stack.undo();
    run<Rename>(a, "c");
    stack.undo();
    EXPECT_FALSE(stack.isClean());
    stack.redo();
    EXPECT_FALSE(stack.isClean());
    // A merge into the step saved at changes the document: no longer clean.
    stack.beginGesture();
    run<SetParameter>(a, "exposure", std::vector<double>{2});
    stack.markClean();
    run<SetParameter>(a, "exposure", std::vector<double>{3});
    stack.endGesture();
    EXPECT_FALSE(stack.isClean());
}

TEST_F(Commands, ApplyWithoutTheStackChangesButRecordsNothing)
{
    const NodeId a = add("a");
    stack.clear();
    Transform t;
    t.rotation_deg = {0, 0, 90};
    SetTransform spin(a, t);
    doc.apply(spin); // what a script does at play time
    EXPECT_EQ(doc.node(a)->transform.rotation_deg, glm::dvec3(0, 0, 90));
    EXPECT_FALSE(stack.canUndo());
}

TEST_F(Commands, TheStackKeepsAtMostItsLimitOfSteps)
{
    CommandStack small(doc, 3);
    for (int k = 0; k < 5; ++k)
        small.execute(std::make_unique<AddNode>(Node{}));
    EXPECT_EQ(small.size(), 3u);
    while (small.canUndo())
        small.undo();
    EXPECT_EQ(doc.nodeCount(), 2u); // the two oldest stay
}

TEST_F(Commands, AnotherMaterialsFolderMustHoldEveryMaterialInUse)
{
    add("a");
    lumis::test::TempDir dir("lumis_document_");
    std::filesystem::copy(kMaterials, dir.path(), std::filesystem::copy_options::recursive);
    std::filesystem::remove(dir / "lambert.json");
    doc.setAssetsOutsideFolderAllowed(true);
    SceneSettings settings = doc.settings();
    settings.camera = {50, 50, 32, 18, 64, 36};
    settings.materials = dir.path().string();
    const std::string e = errorOf([&] { run<SetSettings>(settings); });
    EXPECT_TRUE(contains(e, "node 1 ('a') material.name: no material 'lambert' in " + dir.path().string())) << e;
    EXPECT_EQ(doc.materialsFolder(), kMaterials);

    std::filesystem::copy(kMaterials + "/lambert.json", dir / "lambert.json");
    run<SetSettings>(settings);
    EXPECT_EQ(doc.materialsFolder(), dir.path().string());
    stack.undo();
    EXPECT_EQ(doc.materialsFolder(), kMaterials);
}

} // namespace
