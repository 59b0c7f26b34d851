// Callbacks, self, arguments and the errors a script reports (file, line, message, traceback).
#include "lua_test_support.hpp"

namespace lumis::test {
namespace {

constexpr const char* kEveryCallback = R"(
return {
  on_start = function(self) self.started = true test.report("start") end,
  on_update = function(self, dt) self.time = (self.time or 0) + dt test.report("update", self.time) end,
  on_lights_changed = function(self, estimate) test.report("lights", type(estimate)) end,
  on_event = function(self, event, detail) test.report("event", event, detail) end,
  on_reload = function(self, old) test.report("reload") end,
  on_destroy = function(self) test.report("destroy", self.started, self.time) end,
}
)";

TEST_F(LuaTest, EveryCallbackRunsWithItsArgumentsAndSelfPersists)
{
    const ScriptId script = load("all.lua", kEveryCallback);
    for (int i = 0; i < kScriptCallbackCount; ++i)
        EXPECT_TRUE(runtime().hasCallback(script, static_cast<ScriptCallback>(i)));
    const InstanceId id = runtime().createInstance(script);
    EXPECT_EQ(runtime().call(id, "on_start").status, CallStatus::Ran);
    EXPECT_EQ(runtime().call(id, "on_update", 0.25).status, CallStatus::Ran);
    EXPECT_EQ(runtime().call(id, "on_update", 0.5).status, CallStatus::Ran);
    const ScriptValue estimate([](LuaCall& call) {
        call.pushTable();
        call.pushNumber(3);
        call.setField("count");
    });
    EXPECT_EQ(runtime().call(id, ScriptCallback::LightsChanged, std::span<const ScriptValue>(&estimate, 1)).status,
              CallStatus::Ran);
    EXPECT_EQ(runtime().call(id, "on_event", "pointer", 2).status, CallStatus::Ran);
    EXPECT_EQ(runtime().call(id, "on_event", "key", true).status, CallStatus::Ran);
    EXPECT_EQ(runtime().call(id, "on_event", nullptr, std::string("x")).status, CallStatus::Ran);
    EXPECT_EQ(runtime().destroyInstance(id).status, CallStatus::Ran);
    EXPECT_EQ(reported, (std::vector<std::string>{"start", "update", "0.250000", "update", "0.750000", "lights",
                                                  "table", "event", "pointer", "2", "event", "key", "true", "event",
                                                  "nil", "x", "destroy", "true", "0.750000"}));
    EXPECT_THROW(runtime().call(id, "on_update", 0.1), Error); // destroyed
}

TEST_F(LuaTest, EachInstanceHasItsOwnSelf)
{
    const ScriptId script = load("count.lua", updateScript("self.n = (self.n or 0) + 1 test.report(self.n)"));
    const InstanceId a = runtime().createInstance(script);
    const InstanceId b = runtime().createInstance(script);
    update(a);
    update(a);
    update(b);
    update(a);
    EXPECT_EQ(reported, (std::vector<std::string>{"1", "2", "1", "3"}));
    EXPECT_EQ(runtime().scriptOf(b), script);
}

TEST_F(LuaTest, AMissingCallbackIsNotAnError)
{
    const InstanceId id = instance("empty.lua", "return {}");
    EXPECT_EQ(update(id).status, CallStatus::NoCallback);
    EXPECT_EQ(runtime().destroyInstance(id).status, CallStatus::NoCallback);
}

TEST_F(LuaTest, AnUnknownCallbackNameIsTheHostsError)
{
    const InstanceId id = instance("empty.lua", "return {}");
    try {
        runtime().call(id, "on_updat", 1);
        FAIL() << "no exception";
    } catch (const Error& error) {
        EXPECT_TRUE(contains(error.what(), "unknown script callback 'on_updat'")) << error.what();
    }
}

TEST_F(LuaTest, ARuntimeErrorNamesFileLineAndTraceback)
{
    const InstanceId id = instance("fails.lua",
                                   "local function inner(x)\n  return x.field\nend\n" + updateScript("inner(nil)"));
    const CallOutcome outcome = update(id);
    ASSERT_EQ(outcome.status, CallStatus::Failed);
    const ScriptError& error = *outcome.error;
    EXPECT_EQ(error.kind, ScriptErrorKind::Runtime);
    EXPECT_TRUE(contains(error.file, "fails.lua"));
    EXPECT_EQ(error.line, 2);
    EXPECT_EQ(error.message, "attempt to index a nil value (local 'x')");
    EXPECT_TRUE(contains(error.traceback, "stack traceback:")) << error.traceback;
    EXPECT_TRUE(contains(error.traceback, "fails.lua:2: in ")) << error.traceback;
    EXPECT_TRUE(contains(error.traceback, "fails.lua:5: in ")) << error.traceback; // the callback's line
    EXPECT_TRUE(contains(error.describe(), "fails.lua:2: attempt to index a nil value (local 'x') (in on_update)"))
        << error.describe();
    EXPECT_EQ(runtime().instanceError(id)->message, error.message);
}

TEST_F(LuaTest, ErrorWithLevelAndNonStringObjects)
{
    const InstanceId plain = instance("plain.lua", updateScript("error('no position', 0)"));
    const InstanceId table = instance("table.lua", updateScript("error({code = 7})"));
    const CallOutcome a = update(plain);
    const CallOutcome b = update(table);
    EXPECT_EQ(a.error->message, "no position");
    EXPECT_EQ(a.error->line, 2); // the innermost Lua line
    EXPECT_EQ(b.error->message, "(error object is a table value)");
}

TEST_F(LuaTest, ASyntaxErrorIsReportedWithItsLine)
{
    const ScriptId script = load("syntax.lua", "return {\n  on_update = function(self)\n    local = 1\n  end\n}\n");
    EXPECT_FALSE(runtime().scriptLoaded(script));
    const auto& error = runtime().scriptError(script);
    ASSERT_TRUE(error.has_value());
    EXPECT_EQ(error->kind, ScriptErrorKind::Syntax);
    EXPECT_EQ(error->line, 3);
    EXPECT_TRUE(contains(error->message, "<name> expected near '='")) << error->message;
    EXPECT_EQ(error->callback, "load");
    // An instance of a script that never loaded has no callbacks (until a reload succeeds).
    const InstanceId id = runtime().createInstance(script);
    EXPECT_EQ(update(id).status, CallStatus::NoCallback);
}

TEST_F(LuaTest, AMissingFileIsReportedAsAFileError)
{
    const ScriptId script = runtime().loadScript("/nonexistent/folder/script.lua");
    ASSERT_TRUE(runtime().scriptError(script).has_value());
    EXPECT_EQ(runtime().scriptError(script)->kind, ScriptErrorKind::File);
    EXPECT_TRUE(contains(runtime().scriptError(script)->message, "/nonexistent/folder/script.lua"));
}

TEST_F(LuaTest, ATooLargeFileIsRefused)
{
    const ScriptId script = load("large.lua", "return {}\n" + std::string(2u << 20, '-'));
    ASSERT_TRUE(runtime().scriptError(script).has_value());
    EXPECT_EQ(runtime().scriptError(script)->kind, ScriptErrorKind::File);
}

struct BadTable {
    const char* name;
    const char* script;
    const char* message;
};

void PrintTo(const BadTable& bad, std::ostream* out) { *out << bad.name; }

class BadScriptTable : public LuaTest, public ::testing::WithParamInterface<BadTable> {};

TEST_P(BadScriptTable, IsADeclarationError)
{
    const ScriptId script = load("bad.lua", GetParam().script);
    const auto& error = runtime().scriptError(script);
    ASSERT_TRUE(error.has_value());
    EXPECT_EQ(error->kind, ScriptErrorKind::Declaration);
    EXPECT_TRUE(contains(error->message, GetParam().message)) << error->message;
    EXPECT_FALSE(runtime().scriptLoaded(script));
}

const BadTable kBadTables[] = {
    {"NoTable", "return 42", "the script must return a table of callbacks"},
    {"Nothing", "local x = 1", "not a nil"},
    {"Typo", "return {on_updte = function() end}", "unknown key 'on_updte' in the script's table"},
    {"NotAFunction", "return {on_update = 5}", "on_update must be a function, not a number"},
    {"NumberKey", "return {function() end}", "a key that is (a number)"},
    {"PropertiesNotATable", "return {properties = 'speed'}", "properties must be a table of declarations"},
};

INSTANTIATE_TEST_SUITE_P(Lua, BadScriptTable, ::testing::ValuesIn(kBadTables),
                         [](const auto& test_case) { return std::string(test_case.param.name); });

TEST_F(LuaTest, APausedInstanceSkipsItsCallbacksUntilReloaded)
{
    const InstanceId id = instance("once.lua", R"(
return {
  on_update = function(self) test.report("update") error("stop") end,
  on_event = function(self) test.report("event") end,
})");
    EXPECT_EQ(update(id).status, CallStatus::Failed);
    EXPECT_EQ(runtime().call(id, "on_event").status, CallStatus::Paused);
    EXPECT_EQ(runtime().destroyInstance(id).status, CallStatus::Paused);
    EXPECT_EQ(reported, (std::vector<std::string>{"update"}));
}

TEST_F(LuaTest, ABindingCannotStartAnotherCallback)
{
    LuaRuntime* rt = &runtime();
    InstanceId other = 0;
    makeRuntime(testLimits());
    rt = &runtime();
    rt->registerLibrary("host", {{"again", [&](LuaCall&) { rt->call(other, "on_update"); }}});
    other = instance("other.lua", updateScript("test.report('other')"));
    const InstanceId id = instance("caller.lua", updateScript("host.again()"));
    const CallOutcome outcome = update(id);
    ASSERT_EQ(outcome.status, CallStatus::Failed);
    EXPECT_TRUE(contains(outcome.error->message, "a callback is running (the runtime is not re-entrant)"))
        << outcome.error->message;
    EXPECT_TRUE(reported.empty());
}

} // namespace
} // namespace lumis::test
