// The node bindings: nodes.self/find/get/roots, a node's tree, transform, visibility and virtual
// light, its material's parameters (through SetParameter: the schema's names and ranges), and a
// handle to a removed node.
#include "test_bind_support.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using namespace lumis;
using lumis::test::errorsOf;
using lumis::test::printed;
using lumis::test::ScriptScene;

// A script whose on_start is `body` (self.node is its node).
std::string onStart(const std::string& body)
{
    return "return { on_start = function(self)\n local node = nodes.self()\n" + body + "\n end }\n";
}

TEST(BindNodes, FindByNameAndIdTheTreeAndSelf)
{
    ScriptScene s;
    const NodeId room = s.add("room");
    const NodeId lamp = s.add("lamp", std::nullopt, {}, room);
    const NodeId table = s.add("table", std::nullopt, {}, room);
    const NodeId probe = s.add("probe", s.write("probe.lua", onStart(R"(
        print(node:name(), node:id())
        local lamp = nodes.find("lamp")
        print(lamp:name(), lamp:parent():name(), #lamp:parent():children())
        print(nodes.find("nothing") == nil, nodes.get(9999) == nil, nodes.get(nil) == nil)
        print(nodes.get(lamp:id()) == lamp, nodes.get(lamp) == lamp, tostring(lamp))
        local names = {}
        for _, child in ipairs(nodes.find("room"):children()) do names[#names + 1] = child:name() end
        print(table.concat(names, ","), #nodes.roots(), nodes.roots()[1]:name())
        print(node:parent() == nil, node:exists()))")));
    BehaviourHost host(s.doc);
    host.update(0.1);
    ASSERT_EQ(host.errors().size(), 0u) << errorsOf(host);
    const std::vector<std::string> lines = printed(host);
    ASSERT_EQ(lines.size(), 6u);
    EXPECT_EQ(lines[0], "probe\t" + std::to_string(probe));
    EXPECT_EQ(lines[1], "lamp\troom\t2");
    EXPECT_EQ(lines[2], "true\ttrue\ttrue");
    EXPECT_EQ(lines[3], "true\ttrue\tnode #" + std::to_string(lamp));
    EXPECT_EQ(lines[4], "lamp,table\t2\troom");
    EXPECT_EQ(lines[5], "true\ttrue");
    (void)table;
}

TEST(BindNodes, TransformAndVisibilityGoThroughTheDocument)
{
    ScriptScene s;
    Transform t;
    t.position = {1, 2, 3};
    t.rotation_deg = {0, 0, 90};
    t.scale = {2, 2, 2};
    const NodeId parent = s.add("parent", std::nullopt, {}, kNoNode, t);
    const NodeId child = s.add("mover", s.write("mover.lua", onStart(R"(
        local p = node:position()
        print(p.x, p.y, p.z)
        node:set_position({x = 0.5, y = -1, z = 2})
        node:set_rotation(10, 20, 30)
        node:set_scale({3, 3, 3})
        node:set_visible(false)
        local w = node:world_position()
        print(string.format("%.6f %.6f %.6f", w.x, w.y, w.z))
        print(node:visible(), node:rotation().y))")),
                               {}, parent);
    std::vector<Change> seen;
    s.doc.subscribe([&](const Change& c) { seen.push_back(c); });
    BehaviourHost host(s.doc);
    host.update(0.1);
    ASSERT_EQ(host.errors().size(), 0u) << errorsOf(host);
    const Node& n = s.node(child);
    EXPECT_EQ(n.transform.position, glm::dvec3(0.5, -1, 2));
    EXPECT_EQ(n.transform.rotation_deg, glm::dvec3(10, 20, 30));
    EXPECT_EQ(n.transform.scale, glm::dvec3(3, 3, 3));
    EXPECT_FALSE(n.visible);
    const std::vector<std::string> lines = printed(host);
    ASSERT_EQ(lines.size(), 3u);
    EXPECT_EQ(lines[0], "0.0\t0.0\t0.0");
    // The parent turns (0.5, −1, 2) by 90° about Z, scales it by 2 and moves it by (1, 2, 3).
    EXPECT_EQ(lines[1], "3.000000 3.000000 7.000000");
    EXPECT_EQ(lines[2], "false\t20.0");
    // Every change was a command the document announced: three transforms and a visibility.
    int transforms = 0, visibility = 0;
    for (const Change& c : seen) {
        transforms += c.kind == ChangeKind::Transform && c.node == child;
        visibility += c.kind == ChangeKind::Visibility && c.node == child;
    }
    EXPECT_EQ(transforms, 3);
    EXPECT_EQ(visibility, 1);
}

TEST(BindNodes, BadTransformsAreTheScriptsErrors)
{
    ScriptScene s;
    const NodeId bad_scale = s.add("flat", s.write("flat.lua", onStart("node:set_scale(1, 0, 1)")));
    const NodeId bad_vector = s.add("nan", s.write("nan.lua", onStart("node:set_position({x = 1, y = 2})")));
    const NodeId fine = s.add("fine", s.write("fine.lua", onStart("node:set_position(1, 1, 1)")));
    BehaviourHost host(s.doc);
    host.update(0.1);
    const std::string errors = errorsOf(host);
    ASSERT_EQ(host.errors().size(), 2u) << errors;
    EXPECT_NE(errors.find("flat.lua:3: error: node:set_scale:"), std::string::npos) << errors;
    EXPECT_NE(errors.find("scale"), std::string::npos) << errors;
    EXPECT_NE(errors.find("nan.lua:3: error: bad argument #2 to 'node:set_position' (a vector {x, y, z}"), std::string::npos)
        << errors;
    EXPECT_TRUE(host.paused(bad_scale));
    EXPECT_TRUE(host.paused(bad_vector));
    EXPECT_FALSE(host.paused(fine));
    EXPECT_EQ(s.node(bad_scale).transform.scale, glm::dvec3(1.0)); // refused: unchanged
    EXPECT_EQ(s.node(fine).transform.position, glm::dvec3(1.0));
}

TEST(BindNodes, MaterialParametersFollowTheSchema)
{
    ScriptScene s;
    const NodeId plain = s.add("plain");
    const NodeId ball = s.add("ball", s.write("ball.lua", onStart(R"(
        local m = node:material()
        print(m:name(), table.concat(m:parameters(), ","), m:node() == node)
        local a = m:get("albedo")
        print(a.r, a.g, a.b, m:get("roughness"), m:get("glow"))
        m:set("albedo", {r = 0.9, g = 0.1, b = 0.2})
        m:set("roughness", 0.25)
        m:set("glow", true)
        m:set("offset", 1, 2, 3)
        print(m:get("roughness"), m:get("glow"), m:get("offset").z)
        print(nodes.find("plain"):material() == nil))")));
    s.setMaterial(ball);
    BehaviourHost host(s.doc);
    host.update(0.1);
    ASSERT_EQ(host.errors().size(), 0u) << errorsOf(host);
    const std::vector<std::string> lines = printed(host);
    ASSERT_EQ(lines.size(), 4u);
    EXPECT_EQ(lines[0], "paint\talbedo,roughness,glow,offset\ttrue");
    EXPECT_EQ(lines[1], "0.5\t0.5\t0.5\t0.5\tfalse");
    EXPECT_EQ(lines[2], "0.25\ttrue\t3.0");
    EXPECT_EQ(lines[3], "true");
    const auto& p = s.node(ball).material->parameters;
    EXPECT_EQ(p.at("albedo"), (std::vector<double>{0.9, 0.1, 0.2}));
    EXPECT_EQ(p.at("roughness"), std::vector<double>{0.25});
    EXPECT_EQ(p.at("glow"), std::vector<double>{1.0});
    EXPECT_EQ(p.at("offset"), (std::vector<double>{1, 2, 3}));
    (void)plain;
}

TEST(BindNodes, MaterialErrorsNameTheParameterAndTheRange)
{
    ScriptScene s;
    const auto script = [&](const std::string& name, const std::string& body) {
        const NodeId id = s.add(name, s.write(name + ".lua", onStart(body)));
        s.setMaterial(id);
        return id;
    };
    const NodeId unknown = script("unknown", "node:material():set('albdo', 0.5)");
    const NodeId range = script("range", "node:material():set('roughness', 2)");
    const NodeId type = script("type", "node:material():set('glow', 1)");
    const NodeId none = s.add("none",
                              s.write("none.lua",
                                      onStart("print(node:material()); nodes.find('range'):material():get('nope')")));
    BehaviourHost host(s.doc);
    host.update(0.1);
    const std::string errors = errorsOf(host);
    ASSERT_EQ(host.errors().size(), 4u) << errors;
    EXPECT_NE(errors.find("unknown.lua:3: error: material:set: material 'paint' of node " + std::to_string(unknown) +
                          " 'unknown' has no parameter 'albdo' (its parameters: albedo, roughness, glow, offset)"),
              std::string::npos)
        << errors;
    EXPECT_NE(errors.find("range.lua:3: error: material:set: "), std::string::npos) << errors;
    EXPECT_NE(errors.find("outside [0.05, 1]"), std::string::npos) << errors;
    EXPECT_NE(errors.find("type.lua:3: error: bad argument #3 to 'material:set' (boolean expected, got number)"), std::string::npos)
        << errors;
    EXPECT_NE(errors.find("none.lua:3: error: material:get: material 'paint' of node " + std::to_string(range) +
                          " 'range' has no parameter 'nope'"),
              std::string::npos)
        << errors;
    EXPECT_TRUE(s.node(range).material->parameters.empty()); // the refused value was not set
    (void)type;
    (void)none;
}

TEST(BindNodes, VirtualLightsAreReadAndSet)
{
    ScriptScene s;
    const NodeId lamp = s.add("lamp", s.write("lamp.lua", onStart(R"(
        local l = node:light()
        print(l.kind, l.enabled, l.intensity, l.colour.g)
        node:set_light({enabled = false, intensity = 3, colour = {1, 0.5, 0.25}, kind = "spot", spot_angle = 20})
        l = node:light()
        print(l.kind, l.enabled, l.intensity, l.colour.b, l.spot_angle, l.range)
        print(nodes.find("dark"):light() == nil))")));
    s.add("dark");
    VirtualLightComponent light;
    light.colour.rgb = {1, 0.8, 0.6};
    light.intensity = 2;
    s.setLight(lamp, light);
    BehaviourHost host(s.doc);
    host.update(0.1);
    ASSERT_EQ(host.errors().size(), 0u) << errorsOf(host);
    const std::vector<std::string> lines = printed(host);
    ASSERT_EQ(lines.size(), 3u);
    EXPECT_EQ(lines[0], "point\ttrue\t2.0\t0.8");
    EXPECT_EQ(lines[1], "spot\tfalse\t3.0\t0.25\t20.0\t10.0");
    EXPECT_EQ(lines[2], "true");
    const VirtualLightComponent& now = *s.node(lamp).light;
    EXPECT_FALSE(now.enabled);
    EXPECT_EQ(now.kind, VirtualLightKind::Spot);
    EXPECT_EQ(now.colour.rgb, glm::dvec3(1, 0.5, 0.25));
}

TEST(BindNodes, BadLightFieldsAreRefused)
{
    ScriptScene s;
    s.add("kind", s.write("kind.lua", onStart("node:set_light({kind = 'laser'})")));
    s.add("negative", s.write("negative.lua", onStart("node:set_light({intensity = -1})")));
    s.add("enabled", s.write("enabled.lua", onStart("node:set_light({enabled = 1})")));
    BehaviourHost host(s.doc);
    host.update(0.1);
    const std::string errors = errorsOf(host);
    ASSERT_EQ(host.errors().size(), 3u) << errors;
    EXPECT_NE(errors.find("field 'kind' must be \"point\", \"spot\" or \"directional\", got \"laser\""), std::string::npos)
        << errors;
    EXPECT_NE(errors.find("negative.lua:3: error: node:set_light: "), std::string::npos) << errors;
    EXPECT_NE(errors.find("intensity"), std::string::npos) << errors;
    EXPECT_NE(errors.find("field 'enabled' must be a boolean"), std::string::npos) << errors;
}

TEST(BindNodes, AHandleToARemovedNodeIsAClearErrorAndOtherScriptsGoOn)
{
    ScriptScene s;
    const NodeId target = s.add("target");
    const NodeId keeper = s.add("keeper", s.write("keeper.lua", R"(
        return {
          on_start = function(self) self.target = nodes.find("target") end,
          on_update = function(self)
            print("exists", self.target:exists())
            self.target:set_position(1, 2, 3)
          end,
        })"));
    const NodeId other = s.add("other", s.write("other.lua", R"(
        return { on_update = function(self, dt) local n = nodes.self(); local p = n:position(); n:set_position(p.x + 1, 0, 0) end })"));
    BehaviourHost host(s.doc);
    host.update(0.1);
    ASSERT_EQ(host.errors().size(), 0u) << errorsOf(host);
    EXPECT_EQ(s.node(target).transform.position, glm::dvec3(1, 2, 3));

    RemoveNode remove(target);
    s.doc.apply(remove);
    host.update(0.1);
    host.update(0.1);
    const std::string errors = errorsOf(host);
    ASSERT_EQ(host.errors().size(), 1u) << errors;
    EXPECT_NE(errors.find("keeper.lua:6: error: node:set_position: node " + std::to_string(target) +
                          " no longer exists (it was removed from the scene)"),
              std::string::npos)
        << errors;
    EXPECT_NE(host.errors()[0].traceback.find("keeper.lua:6"), std::string::npos) << host.errors()[0].traceback;
    EXPECT_TRUE(host.paused(keeper));
    EXPECT_FALSE(host.paused(other));
    EXPECT_EQ(s.node(other).transform.position.x, 3.0); // three frames, one step each
    const std::vector<std::string> lines = printed(host);
    ASSERT_EQ(lines.size(), 2u);
    EXPECT_EQ(lines[1], "exists\tfalse");
}

TEST(BindNodes, SelfOutsideACallbackAndWrongHandleTypes)
{
    ScriptScene s;
    s.add("wrong", s.write("wrong.lua", onStart("local m = nodes.self(); m.name(42)")));
    const NodeId ball = s.add("ball");
    s.setMaterial(ball);
    s.add("swap", s.write("swap.lua", onStart("local m = nodes.find('ball'):material(); m.get(nodes.self(), 'albedo')")));
    BehaviourHost host(s.doc);
    host.update(0.1);
    const std::string errors = errorsOf(host);
    ASSERT_EQ(host.errors().size(), 2u) << errors;
    EXPECT_NE(errors.find("bad argument #1 to 'node:name' (node expected, got number)"), std::string::npos) << errors;
    EXPECT_NE(errors.find("swap.lua:3: error: bad argument #1 to 'material:get' (material expected, got a node)"),
              std::string::npos)
        << errors;
}

} // namespace
