// Hot reload: a changed file replaces its script's old version, self survives and on_reload sees
// the state from before; a file that fails keeps the old version running.
#include "lua_test_support.hpp"

#include <chrono>

namespace lumis::test {
namespace {

class Reload : public LuaTest {
protected:
    // Rewrites a script file and moves its modification time on (the file system's clock is
    // coarser than a test's two writes).
    void rewrite(const std::string& name, const std::string& text)
    {
        const std::filesystem::path path = write(name, text);
        std::filesystem::last_write_time(path, std::filesystem::last_write_time(path) + std::chrono::seconds(++bumps_));
    }

private:
    int bumps_ = 0;
};

constexpr const char* kCounterV1 = R"(
return {
  on_update = function(self) self.count = (self.count or 0) + 1 test.report("v1", self.count) end,
})";

constexpr const char* kCounterV2 = R"(
return {
  on_update = function(self) self.count = self.count + 10 test.report("v2", self.count) end,
  on_reload = function(self, old) test.report("reloaded from", old.count, rawequal(self, old)) end,
})";

TEST_F(Reload, NothingChangedReloadsNothing)
{
    const ScriptId script = load("counter.lua", kCounterV1);
    const ReloadReport report = runtime().reloadIfChanged();
    EXPECT_TRUE(report.reloaded.empty());
    EXPECT_TRUE(report.errors.empty());
    EXPECT_TRUE(runtime().scriptLoaded(script));
}

TEST_F(Reload, AChangedFileReplacesTheOldVersionAndStateSurvives)
{
    const ScriptId script = load("counter.lua", kCounterV1);
    const InstanceId id = runtime().createInstance(script);
    update(id);
    update(id);
    rewrite("counter.lua", kCounterV2);
    const ReloadReport report = runtime().reloadIfChanged();
    EXPECT_EQ(report.reloaded, (std::vector<ScriptId>{script}));
    EXPECT_TRUE(report.errors.empty());
    update(id);
    EXPECT_EQ(reported, (std::vector<std::string>{"v1", "1", "v1", "2", "reloaded from", "2", "false", "v2", "12"}));
    EXPECT_TRUE(runtime().hasCallback(script, ScriptCallback::Reload));
    EXPECT_TRUE(runtime().reloadIfChanged().reloaded.empty()); // once
}

TEST_F(Reload, ASyntaxErrorKeepsTheOldVersionRunning)
{
    const ScriptId script = load("counter.lua", kCounterV1);
    const InstanceId id = runtime().createInstance(script);
    update(id);
    rewrite("counter.lua", "return { on_update = function(self) self.count = end }");
    const ReloadReport report = runtime().reloadIfChanged();
    EXPECT_TRUE(report.reloaded.empty());
    ASSERT_EQ(report.errors.size(), 1u);
    EXPECT_EQ(report.errors[0].kind, ScriptErrorKind::Syntax);
    EXPECT_EQ(report.errors[0].line, 1);
    EXPECT_TRUE(contains(report.errors[0].message, "unexpected symbol near 'end'")) << report.errors[0].message;
    EXPECT_TRUE(runtime().scriptLoaded(script)); // the old version
    EXPECT_TRUE(runtime().scriptError(script).has_value());
    EXPECT_EQ(update(id).status, CallStatus::Ran);
    EXPECT_TRUE(runtime().reloadIfChanged().errors.empty()); // reported once, not at every poll

    rewrite("counter.lua", kCounterV2); // fixed
    EXPECT_EQ(runtime().reloadIfChanged().reloaded, (std::vector<ScriptId>{script}));
    EXPECT_FALSE(runtime().scriptError(script).has_value());
    update(id);
    EXPECT_EQ(reported, (std::vector<std::string>{"v1", "1", "v1", "2", "reloaded from", "2", "false", "v2", "12"}));
}

TEST_F(Reload, AFailingChunkOrDeclarationKeepsTheOldVersionToo)
{
    const ScriptId script = load("counter.lua", kCounterV1);
    const InstanceId id = runtime().createInstance(script);
    rewrite("counter.lua", "error('broken at load')");
    EXPECT_EQ(runtime().reloadIfChanged().errors.at(0).kind, ScriptErrorKind::Runtime);
    rewrite("counter.lua", "return { on_updat = function() end }");
    EXPECT_EQ(runtime().reloadIfChanged().errors.at(0).kind, ScriptErrorKind::Declaration);
    rewrite("counter.lua", "while true do end");
    EXPECT_EQ(runtime().reloadIfChanged().errors.at(0).kind, ScriptErrorKind::Budget);
    std::filesystem::remove(std::filesystem::path(runtime().scriptFile(script)));
    EXPECT_EQ(runtime().reloadIfChanged().errors.at(0).kind, ScriptErrorKind::File);
    EXPECT_EQ(update(id).status, CallStatus::Ran);
    EXPECT_EQ(reported, (std::vector<std::string>{"v1", "1"}));
}

TEST_F(Reload, AReloadUnpausesAndAScriptThatNeverLoadedStartsWorking)
{
    const ScriptId broken = load("broken.lua", "return {");
    const InstanceId waiting = runtime().createInstance(broken, {{"speed", 2.0}});
    const ScriptId failing = load("failing.lua", updateScript("error('first version fails')"));
    const InstanceId paused = runtime().createInstance(failing);
    EXPECT_EQ(update(paused).status, CallStatus::Failed);
    EXPECT_TRUE(runtime().paused(paused));

    rewrite("broken.lua", R"(return { properties = { speed = { type = "number", default = 1 } },
                                      on_update = function(self) test.report("now", self.speed) end })");
    rewrite("failing.lua", updateScript("test.report('fixed')"));
    const ReloadReport report = runtime().reloadIfChanged();
    EXPECT_EQ(report.reloaded, (std::vector<ScriptId>{broken, failing}));
    EXPECT_FALSE(runtime().paused(paused));
    EXPECT_FALSE(runtime().instanceError(paused).has_value());
    update(waiting);
    update(paused);
    EXPECT_EQ(reported, (std::vector<std::string>{"now", "2", "fixed"}));
}

TEST_F(Reload, PropertiesFollowTheNewDeclaration)
{
    const ScriptId script = load("props.lua", R"(return {
      properties = { old = { type = "number", default = 1 }, kept = { type = "number", default = 1 } },
      on_update = function(self) self.mine = "state" end })");
    const InstanceId id = runtime().createInstance(script, {{"kept", 5.0}});
    update(id);
    rewrite("props.lua", R"(return {
      properties = { new = { type = "boolean", default = true }, kept = { type = "number", default = 2, max = 4 } },
      on_update = function(self) test.report(self.old, self.new, self.kept, self.mine) end })");
    runtime().reloadIfChanged();
    update(id);
    // kept = 5 no longer fits (max 4): the default, and the log says why.
    EXPECT_EQ(reported, (std::vector<std::string>{"nil", "true", "2", "state"}));
    ASSERT_FALSE(log.empty());
    EXPECT_TRUE(contains(log.back(), "property 'kept': 5 is above its maximum 4")) << log.back();
}

TEST_F(Reload, AFailingOnReloadPausesTheInstanceAndIsReported)
{
    const ScriptId script = load("counter.lua", kCounterV1);
    const InstanceId id = runtime().createInstance(script);
    rewrite("counter.lua", "return { on_reload = function(self, old) error('cannot migrate') end }");
    const ReloadReport report = runtime().reloadIfChanged();
    EXPECT_EQ(report.reloaded.size(), 1u);
    ASSERT_EQ(report.errors.size(), 1u);
    EXPECT_EQ(report.errors[0].callback, "on_reload");
    EXPECT_TRUE(contains(report.errors[0].message, "cannot migrate"));
    EXPECT_TRUE(runtime().paused(id));
}

// Polling 50 unchanged files reloads nothing; its cost (one stat() a file) is reported.
TEST_F(Reload, PollingUnchangedFilesReloadsNothing)
{
    for (int i = 0; i < 50; ++i)
        load("script_" + std::to_string(i) + ".lua", kCounterV1);
    const auto start = std::chrono::steady_clock::now();
    std::size_t reloaded = 0, errors = 0;
    for (int i = 0; i < 100; ++i) {
        const ReloadReport report = runtime().reloadIfChanged();
        reloaded += report.reloaded.size();
        errors += report.errors.size();
    }
    EXPECT_EQ(reloaded, 0u);
    EXPECT_EQ(errors, 0u);
    const double per_poll_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() /
                               100;
    RecordProperty("per_poll_ms_50_scripts", std::to_string(per_poll_ms)); // one stat() each, ~1 µs: reported, never asserted
}

} // namespace
} // namespace lumis::test
