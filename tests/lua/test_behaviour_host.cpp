// BehaviourHost: every callback (when it runs and with what), the events it derives from
// estimates and plane lists, following the document (scripts attached, changed, detached,
// properties edited, nodes removed), a failing script paused while the frame goes on, stats.
#include "test_bind_support.hpp"

#include <lumis/core/error.hpp>

#include <gtest/gtest.h>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include <cmath>

namespace {

using namespace lumis;
using lumis::test::errorsOf;
using lumis::test::printed;
using lumis::test::ScriptScene;

// Prints each callback's name (and its arguments' gist) as it runs.
constexpr const char* kTracer = R"(return {
    on_start = function(self) print("start", nodes.self():name()) end,
    on_update = function(self, dt) print("update", dt) end,
    on_lights_changed = function(self, e) print("lights", #e.lights, e.main_light and e.main_light.id or 0) end,
    on_event = function(self, e)
        if e.type == "pointer" then print("pointer", e.kind, e.x, e.y, e.button)
        elseif e.type == "key" then print("key", e.kind, e.key)
        elseif e.plane then print(e.type, e.plane.id, e.plane.role)
        else print(e.type, e.light.id) end
    end,
    on_destroy = function(self) print("destroy") end,
}
)";

Light lightAt(int id, double azimuth_deg, double elevation_deg)
{
    Light l;
    l.id = id;
    const double az = glm::radians(azimuth_deg), el = glm::radians(elevation_deg);
    l.direction = {std::sin(az) * std::cos(el), std::cos(az) * std::cos(el), std::sin(el)};
    l.azimuth_deg = azimuth_deg;
    l.elevation_deg = elevation_deg;
    l.irradiance = 1.0;
    return l;
}

LightEstimate estimateOf(std::vector<Light> lights, double total)
{
    LightEstimate e;
    e.lights = std::move(lights);
    e.total_irradiance = total;
    return e;
}

// The lines printed since `from`.
std::vector<std::string> since(const BehaviourHost& host, std::size_t from)
{
    const std::vector<std::string> all = printed(host);
    return {all.begin() + static_cast<std::ptrdiff_t>(std::min(from, all.size())), all.end()};
}

TEST(BehaviourHost, StartOnceThenUpdateEveryFrameInDocumentOrder)
{
    ScriptScene s;
    const std::string tracer = s.write("tracer.lua", kTracer);
    const NodeId a = s.add("a", tracer);
    s.add("b", tracer, {}, a); // a child runs after its parent
    BehaviourHost host(s.doc);
    const BehaviourFrameStats first = host.update(0.5);
    const BehaviourFrameStats second = host.update(0.25);
    ASSERT_EQ(host.errors().size(), 0u) << errorsOf(host);
    EXPECT_EQ(printed(host), (std::vector<std::string>{"start\ta", "start\tb", "update\t0.5", "update\t0.5",
                                                       "update\t0.25", "update\t0.25"}));
    EXPECT_EQ(first.callbacks, 4);
    EXPECT_EQ(second.callbacks, 2);
    EXPECT_EQ(second.instances, 2);
    EXPECT_EQ(second.frame, 2);
    EXPECT_GT(first.lua_ms, 0.0);
    EXPECT_GE(first.total_ms, first.lua_ms);
}

// on_lights_changed (with the new estimate) runs before the frame's events.
TEST(BehaviourHost, LightsChangedWhenLightsComeGoOrMove)
{
    ScriptScene s;
    s.add("a", s.write("lights.lua", R"(return {
        on_lights_changed = function(self, e) print("lights", #e.lights, e.total_irradiance) end,
        on_event = function(self, e) print(e.type, e.light.id) end })"));
    BehaviourHost host(s.doc);
    const auto step = [&](const std::optional<LightEstimate>& e) {
        const std::size_t before = printed(host).size();
        if (e)
            host.setEstimate(*e);
        host.update(0.1);
        return since(host, before);
    };
    using Lines = std::vector<std::string>;
    EXPECT_EQ(step(std::nullopt), Lines{}); // no estimate yet
    EXPECT_EQ(step(estimateOf({lightAt(1, 30, 40)}, 10)), (Lines{"lights\t1\t10.0", "light_on\t1"}));
    EXPECT_EQ(step(estimateOf({lightAt(1, 30, 40)}, 10)), Lines{});     // the same
    EXPECT_EQ(step(estimateOf({lightAt(1, 31.5, 40)}, 10.5)), Lines{}); // moved 1.1°, 5 % brighter: below the thresholds
    EXPECT_EQ(step(estimateOf({lightAt(1, 33, 40)}, 10.5)), (Lines{"lights\t1\t10.5"})); // 2.3° from what scripts saw
    EXPECT_EQ(step(estimateOf({lightAt(1, 33, 40)}, 12)), (Lines{"lights\t1\t12.0"}));   // 14 % brighter
    EXPECT_EQ(step(estimateOf({lightAt(1, 33, 40), lightAt(2, -90, 10)}, 12)), (Lines{"lights\t2\t12.0", "light_on\t2"}));
    EXPECT_EQ(step(estimateOf({lightAt(2, -90, 10)}, 12)), (Lines{"lights\t1\t12.0", "light_off\t1"}));
    EXPECT_EQ(step(std::nullopt), Lines{}); // no new estimate: nothing
    ASSERT_EQ(host.errors().size(), 0u) << errorsOf(host);
}

TEST(BehaviourHost, ThresholdsAreOptions)
{
    ScriptScene s;
    s.add("a", s.write("lights.lua", "return { on_lights_changed = function(self, e) print('lights') end }"));
    BehaviourHostOptions options;
    options.light_moved_deg = 0.5;
    options.irradiance_change = 0.01;
    BehaviourHost host(s.doc, options);
    host.setEstimate(estimateOf({lightAt(1, 30, 40)}, 10));
    host.update(0.1);
    host.setEstimate(estimateOf({lightAt(1, 31, 40)}, 10));
    host.update(0.1);
    host.setEstimate(estimateOf({lightAt(1, 31, 40)}, 10.2));
    host.update(0.1);
    EXPECT_EQ(printed(host).size(), 3u);
}

TEST(BehaviourHost, PointerKeyAndPlaneEvents)
{
    ScriptScene s;
    s.add("a", s.write("tracer.lua", kTracer));
    BehaviourHost host(s.doc);
    host.update(0.1);
    std::size_t before = printed(host).size();
    host.postEvent(BehaviourEvent::pointerEvent(PointerKind::Down, 10, 20, 1));
    host.postEvent(BehaviourEvent::pointerEvent(PointerKind::Move, 11.5, 21));
    host.postEvent(BehaviourEvent::keyEvent("space", false));
    TrackedPlane floor, table;
    floor.id = 3;
    floor.plane.role = PlaneRole::Floor;
    table.id = 5;
    table.plane.role = PlaneRole::Table;
    host.setPlanes({floor, table});
    const BehaviourFrameStats stats = host.update(0.1);
    EXPECT_EQ(since(host, before),
              (std::vector<std::string>{"plane_found\t3\tfloor", "plane_found\t5\ttable", "pointer\tdown\t10.0\t20.0\t1",
                                        "pointer\tmove\t11.5\t21.0\t0", "key\tup\tspace", "update\t0.1"}));
    EXPECT_EQ(stats.events, 5);
    before = printed(host).size();
    host.setPlanes({table});
    host.update(0.1);
    host.update(0.1); // events are delivered once
    EXPECT_EQ(since(host, before), (std::vector<std::string>{"plane_lost\t3\tfloor", "update\t0.1", "update\t0.1"}));
    ASSERT_EQ(host.errors().size(), 0u) << errorsOf(host);
}

TEST(BehaviourHost, DestroyWhenTheNodeOrTheScriptGoes)
{
    ScriptScene s;
    const std::string script = s.write("bye.lua", R"(return {
        on_start = function(self) self.name = nodes.self():name() print("start", self.name) end,
        on_destroy = function(self) print("destroy", self.name, nodes.get(nodes.self():id()) ~= nil) end })");
    const NodeId parent = s.add("parent", script);
    s.add("child", script, {}, parent);
    const NodeId detached = s.add("detached", script);
    const NodeId kept = s.add("kept", script);
    auto host = std::make_unique<BehaviourHost>(s.doc);
    host->update(0.1);
    std::size_t before = printed(*host).size();
    RemoveNode remove(parent);
    s.doc.apply(remove);
    DetachScript detach(detached);
    s.doc.apply(detach);
    host->update(0.1);
    // The subtree goes children first (the nodes are already gone); a detached node stays.
    EXPECT_EQ(since(*host, before),
              (std::vector<std::string>{"destroy\tchild\tfalse", "destroy\tparent\tfalse", "destroy\tdetached\ttrue"}));
    EXPECT_FALSE(host->instanceOf(detached));
    EXPECT_TRUE(host->instanceOf(kept));
    // Undo of the removal brings the nodes back: their behaviours start again.
    s.doc.revert(remove);
    before = printed(*host).size();
    host->update(0.1);
    EXPECT_EQ(since(*host, before), (std::vector<std::string>{"start\tparent", "start\tchild"}));
    // The host going ends every behaviour still alive.
    std::vector<std::string> last;
    host->setLogSink([&](const BehaviourLogEntry& e) { last.push_back(e.text); });
    host.reset();
    EXPECT_EQ(last.size(), 3u);
    EXPECT_EQ(s.node(kept).name, "kept");
}

TEST(BehaviourHost, AttachingAndChangingScriptsAtRunTime)
{
    ScriptScene s;
    const std::string one = s.write(
        "one.lua", "return { on_start = function(self) print('one') end, on_destroy = function(self) print('one gone') end }");
    const std::string two = s.write("two.lua", "return { on_start = function(self) print('two') end }");
    const NodeId node = s.add("n");
    BehaviourHost host(s.doc);
    host.update(0.1);
    EXPECT_EQ(printed(host).size(), 0u);
    AttachScript attach(node, ScriptComponent{one, {}});
    s.doc.apply(attach);
    host.update(0.1);
    AttachScript change(node, ScriptComponent{two, {}});
    s.doc.apply(change);
    host.update(0.1);
    const NodeId added = s.add("added", one);
    host.update(0.1);
    EXPECT_EQ(printed(host), (std::vector<std::string>{"one", "one gone", "two", "one"}));
    EXPECT_TRUE(host.instanceOf(added));
    ASSERT_EQ(host.errors().size(), 0u) << errorsOf(host);
}

constexpr const char* kProperties = R"(return {
    properties = {
        speed = { type = "number", default = 2, min = 0, max = 10 },
        lit = { type = "boolean", default = true },
        tint = { type = "colour", default = {1, 0.5, 0.25} },
        target = { type = "node" },
    },
    on_update = function(self) print(self.speed, self.lit, self.tint.g, self.target) end,
})";

TEST(BehaviourHost, PropertiesFollowTheDocument)
{
    ScriptScene s;
    const std::string script = s.write("props.lua", kProperties);
    const NodeId other = s.add("other");
    const NodeId node = s.add("n", script, {{"speed", 4.0}});
    BehaviourHost host(s.doc);
    host.update(0.1);
    SetProperty speed(node, "speed", 7.5);
    s.doc.apply(speed);
    SetProperty lit(node, "lit", false);
    s.doc.apply(lit);
    SetProperty tint(node, "tint", Colour{{0, 0.75, 0}});
    s.doc.apply(tint);
    SetProperty target(node, "target", NodeRef{other});
    s.doc.apply(target);
    host.update(0.1);
    SetProperty reset(node, "speed", std::nullopt); // back to the script's default
    s.doc.apply(reset);
    host.update(0.1);
    ASSERT_EQ(host.errors().size(), 0u) << errorsOf(host);
    EXPECT_EQ(printed(host), (std::vector<std::string>{"4.0\ttrue\t0.5\tnil", "7.5\tfalse\t0.75\t" + std::to_string(other),
                                                       "2.0\tfalse\t0.75\t" + std::to_string(other)}));
}

TEST(BehaviourHost, PropertiesTheScriptRefusesAreErrorsAndKeepTheOldValue)
{
    ScriptScene s;
    const std::string script = s.write("props.lua", kProperties);
    const NodeId node = s.add("n", script);
    BehaviourHost host(s.doc);
    host.update(0.1);
    SetProperty high(node, "speed", 11.0);
    s.doc.apply(high); // the document does not know the script's range; the host does
    SetProperty unknown(node, "spede", 1.0);
    s.doc.apply(unknown);
    SetProperty type(node, "lit", 1.0);
    s.doc.apply(type);
    host.update(0.1);
    const std::string errors = errorsOf(host);
    ASSERT_EQ(host.errors().size(), 3u) << errors;
    EXPECT_NE(errors.find("speed"), std::string::npos) << errors;
    EXPECT_NE(errors.find("10"), std::string::npos) << errors;
    EXPECT_NE(errors.find("declares no property 'spede'"), std::string::npos) << errors;
    EXPECT_NE(errors.find("lit"), std::string::npos) << errors;
    EXPECT_EQ(host.errors()[0].node, node);
    EXPECT_EQ(printed(host).back(), "2.0\ttrue\t0.5\tnil"); // every refused value left the old one
    EXPECT_FALSE(host.paused(node));
}

TEST(BehaviourHost, AnInstanceWhosePropertiesDoNotFitWaitsForThem)
{
    ScriptScene s;
    const std::string script = s.write("props.lua", kProperties);
    const NodeId node = s.add("n", script, {{"speed", -1.0}});
    BehaviourHost host(s.doc);
    host.update(0.1);
    host.update(0.1);
    ASSERT_EQ(host.errors().size(), 1u) << errorsOf(host); // reported once, not every frame
    EXPECT_NE(host.errors()[0].text.find("node " + std::to_string(node) + " script 'props.lua': "), std::string::npos)
        << errorsOf(host);
    EXPECT_FALSE(host.instanceOf(node));
    SetProperty fix(node, "speed", 3.0);
    s.doc.apply(fix);
    host.update(0.1);
    EXPECT_TRUE(host.instanceOf(node));
    EXPECT_EQ(printed(host), (std::vector<std::string>{"3.0\ttrue\t0.5\tnil"}));
}

TEST(BehaviourHost, AFailingScriptIsPausedAndTheFrameGoesOn)
{
    ScriptScene s;
    const NodeId bad = s.add("bad", s.write("bad.lua", R"(return {
        on_update = function(self, dt)
            self.n = (self.n or 0) + 1
            if self.n == 2 then
                local t = nil
                return t.field
            end
        end })"));
    const NodeId good = s.add("good", s.write("good.lua", "return { on_update = function(self) print('good') end }"));
    BehaviourHost host(s.doc);
    host.update(0.1);
    const BehaviourFrameStats failed = host.update(0.1);
    const BehaviourFrameStats after = host.update(0.1);
    ASSERT_EQ(host.errors().size(), 1u);
    const BehaviourLogEntry& e = host.errors()[0];
    EXPECT_EQ(e.file, s.dir.file("bad.lua"));
    EXPECT_EQ(e.line, 6);
    EXPECT_EQ(e.node, bad);
    EXPECT_EQ(e.frame, 2);
    EXPECT_NE(e.text.find("attempt to index a nil value (local 't') (in on_update)"), std::string::npos) << e.text;
    EXPECT_NE(e.traceback.find("bad.lua:6"), std::string::npos) << e.traceback;
    EXPECT_TRUE(host.paused(bad));
    EXPECT_FALSE(host.paused(good));
    EXPECT_EQ(printed(host).size(), 3u); // good ran every frame
    EXPECT_EQ(failed.errors, 1);
    EXPECT_EQ(failed.paused, 1);
    EXPECT_EQ(after.callbacks, 1); // the paused behaviour's callbacks are skipped
    EXPECT_EQ(after.errors, 0);
}

TEST(BehaviourHost, ScriptPathsResolveAgainstTheSceneFolder)
{
    ScriptScene s;
    std::filesystem::create_directories(s.dir.path() / "behaviours");
    s.write("behaviours/hello.lua", "return { on_start = function(self) print('hello') end }");
    s.add("n", std::string("behaviours/hello.lua"));
    BehaviourHostOptions options;
    options.scene_folder = s.dir.path();
    SceneDocument moved(lumis::test::paintLibrary());
    // The same node in a document without a file: the option gives the folder.
    Node n;
    n.name = "n";
    n.script = ScriptComponent{"behaviours/hello.lua", {}};
    AddNode add(n);
    moved.apply(add);
    BehaviourHost host(moved, options);
    host.update(0.1);
    ASSERT_EQ(host.errors().size(), 0u) << errorsOf(host);
    EXPECT_EQ(printed(host), std::vector<std::string>{"hello"});
}

TEST(BehaviourHost, AMissingScriptFileIsReported)
{
    ScriptScene s;
    const NodeId node = s.add("n", std::string("nowhere.lua"));
    BehaviourHost host(s.doc);
    host.update(0.1);
    ASSERT_EQ(host.errors().size(), 1u);
    EXPECT_NE(host.errors()[0].describe().find("nowhere.lua"), std::string::npos) << errorsOf(host);
    EXPECT_FALSE(host.instanceOf(node));
}

TEST(BehaviourHost, ANegativeOrNonFiniteStepIsRefused)
{
    ScriptScene s;
    BehaviourHost host(s.doc);
    EXPECT_THROW(host.update(-0.1), Error);
    EXPECT_THROW(host.update(std::nan("")), Error);
    EXPECT_NO_THROW(host.update(0.0));
}

} // namespace
