// Hot reload through BehaviourHost: an edited script reloads on the next frame and keeps its
// state (on_reload), a reload with a syntax error keeps the old version running and reports it,
// a script that never loaded starts once it does.
#include "test_bind_support.hpp"

#include <gtest/gtest.h>

namespace {

using namespace lumis;
using lumis::test::errorsOf;
using lumis::test::printed;
using lumis::test::ScriptScene;

constexpr const char* kCounterV1 = R"(return {
    on_start = function(self) self.count = 0 end,
    on_update = function(self) self.count = self.count + 1; print("v1", self.count) end,
})";

constexpr const char* kCounterV2 = R"(return {
    on_start = function(self) self.count = 0 end,
    on_update = function(self) self.count = self.count + 10; print("v2", self.count) end,
    on_reload = function(self, old) print("reloaded from", old.count); self.reloads = (old.reloads or 0) + 1 end,
})";

TEST(BehaviourReload, AnEditedScriptReloadsAndKeepsItsState)
{
    ScriptScene s;
    const std::string script = s.write("counter.lua", kCounterV1);
    s.add("a", script);
    s.add("b", script); // both instances of the file reload
    BehaviourHost host(s.doc);
    host.update(0.1);
    host.update(0.1);
    s.write("counter.lua", kCounterV2);
    const BehaviourFrameStats stats = host.update(0.1);
    host.update(0.1);
    ASSERT_EQ(host.errors().size(), 0u) << errorsOf(host);
    EXPECT_EQ(stats.reloaded, 1);
    EXPECT_EQ(printed(host), (std::vector<std::string>{"v1\t1", "v1\t1", "v1\t2", "v1\t2", "reloaded from\t2",
                                                       "reloaded from\t2", "v2\t12", "v2\t12", "v2\t22", "v2\t22"}));
}

TEST(BehaviourReload, OnReloadKnowsItsNode)
{
    // The runtime calls on_reload itself; nodes.self() and the log still name the instance's node.
    ScriptScene s;
    const std::string script = s.write("named.lua", "return { on_update = function(self) end }");
    s.add("a", script);
    const NodeId b = s.add("b", script);
    BehaviourHost host(s.doc);
    host.update(0.1);
    s.write("named.lua", R"(return {
    on_reload = function(self) print("reloaded", nodes.self():name()) end,
})");
    host.update(0.1);
    ASSERT_EQ(host.errors().size(), 0u) << errorsOf(host);
    EXPECT_EQ(printed(host), (std::vector<std::string>{"reloaded\ta", "reloaded\tb"}));
    EXPECT_EQ(host.log().back().node, b);
    // At a script's top level there is still no node.
    s.write("named.lua", "local n = nodes.self()\nreturn {}");
    host.update(0.1);
    ASSERT_EQ(host.errors().size(), 1u);
    EXPECT_NE(host.errors()[0].text.find("no node's callback is running"), std::string::npos) << host.errors()[0].text;
}

TEST(BehaviourReload, ASyntaxErrorKeepsTheOldVersionRunning)
{
    ScriptScene s;
    const std::string script = s.write("counter.lua", kCounterV1);
    const NodeId node = s.add("a", script);
    BehaviourHost host(s.doc);
    host.update(0.1);
    s.write("counter.lua", "return { on_update = function(self) print('broken' end }");
    host.update(0.1);
    host.update(0.1);
    ASSERT_EQ(host.errors().size(), 1u) << errorsOf(host); // reported once: the file has not changed since
    const BehaviourLogEntry& e = host.errors()[0];
    EXPECT_EQ(e.file, s.dir.file("counter.lua"));
    EXPECT_EQ(e.line, 1);
    EXPECT_NE(e.text.find("')' expected"), std::string::npos) << e.text;
    EXPECT_FALSE(host.paused(node));
    // The fixed file is the next version: on_reload sees the state v1 built.
    s.write("counter.lua", kCounterV2);
    host.update(0.1);
    EXPECT_EQ(printed(host), (std::vector<std::string>{"v1\t1", "v1\t2", "v1\t3", "reloaded from\t3", "v2\t13"}));
}

TEST(BehaviourReload, AReloadUnpausesAFailedBehaviour)
{
    ScriptScene s;
    const std::string script =
        s.write("fails.lua", "return { on_update = function(self) self.tries = (self.tries or 0) + 1; error('no') end }");
    const NodeId node = s.add("a", script);
    BehaviourHost host(s.doc);
    host.update(0.1);
    host.update(0.1);
    EXPECT_TRUE(host.paused(node));
    EXPECT_EQ(host.errors().size(), 1u);
    s.write("fails.lua", "return { on_update = function(self) print('fixed after', self.tries) end }");
    host.update(0.1);
    EXPECT_FALSE(host.paused(node));
    EXPECT_EQ(printed(host), std::vector<std::string>{"fixed after\t1"});
}

TEST(BehaviourReload, AScriptThatNeverLoadedStartsOnceItDoes)
{
    ScriptScene s;
    const std::string script = s.write("late.lua", "return { on_start = function(self) print('start' end }");
    const NodeId node = s.add("a", script);
    BehaviourHost host(s.doc);
    host.update(0.1);
    EXPECT_FALSE(host.instanceOf(node));
    ASSERT_EQ(host.errors().size(), 1u);
    EXPECT_NE(host.errors()[0].describe().find("late.lua:1: error: "), std::string::npos) << errorsOf(host);
    s.write("late.lua", "return { on_start = function(self) print('start') end, on_reload = function() print('reload') end }");
    host.update(0.1);
    host.update(0.1);
    EXPECT_TRUE(host.instanceOf(node));
    EXPECT_EQ(printed(host), std::vector<std::string>{"start"}); // a first start, not a reload
}

TEST(BehaviourReload, OffWhenTheOptionSaysSo)
{
    ScriptScene s;
    const std::string script = s.write("counter.lua", kCounterV1);
    s.add("a", script);
    BehaviourHostOptions options;
    options.hot_reload = false;
    BehaviourHost host(s.doc, options);
    host.update(0.1);
    s.write("counter.lua", kCounterV2);
    host.update(0.1);
    EXPECT_EQ(printed(host), (std::vector<std::string>{"v1\t1", "v1\t2"}));
}

} // namespace
