// The binding façade: libraries of C++ functions, argument checks with clear messages, C++
// exceptions turned into Lua errors, handles holding ids (a deleted object is a clear error).
#include "lua_test_support.hpp"

#include <map>

namespace lumis::test {
namespace {

// A toy object store standing in for the scene's nodes.
struct Lamps {
    std::map<std::uint64_t, double> brightness;
    double& at(std::uint64_t id, const LuaCall& call)
    {
        const auto found = brightness.find(id);
        if (found == brightness.end())
            throw Error("'" + call.functionName() + "': lamp #" + std::to_string(id) + " was deleted");
        return found->second;
    }
};

class Bindings : public LuaTest {
protected:
    Bindings()
    {
        lamp_ = runtime().registerHandleType(
            "lamp", {{"brightness", [this](LuaCall& call) { call.pushNumber(lamps_.at(call.handle(1, lamp_), call)); }},
                     {"set", [this](LuaCall& call) { lamps_.at(call.handle(1, lamp_), call) = call.number(2); }}});
        runtime().registerLibrary(
            "lamps",
            {{"get", [this](LuaCall& call) { call.pushHandle(lamp_, static_cast<std::uint64_t>(call.integer(1))); }},
             {"add", [](LuaCall& call) { call.pushNumber(call.number(1) + call.optionalNumber(2).value_or(1)); }},
             {"named", [](LuaCall& call) { call.pushString("lamp " + std::string(call.string(1))); }},
             {"split",
              [](LuaCall& call) {
            call.pushTable(2, 1);
            call.pushNumber(call.numberField(1, "x").value_or(-1));
            call.setIndex(1);
            call.pushNumber(call.numberAt(1, 2).value_or(-1));
            call.setIndex(2);
            call.pushInteger(static_cast<std::int64_t>(call.length(1)));
            call.setField("n");
              }},
             {"many",
              [](LuaCall& call) {
            call.pushBoolean(true);
            call.pushNil();
            call.pushString("three");
              }},
            {"throws", [](LuaCall&) { throw std::runtime_error("a C++ failure"); }},
            {"throws_other", [](LuaCall&) { throw 42; }}});
        lamps_.brightness = {{1, 0.5}, {2, 1.0}};
    }

    CallOutcome run(const std::string& body)
    {
        return update(instance("s" + std::to_string(++count_) + ".lua", updateScript(body)));
    }

    Lamps lamps_;
    HandleType lamp_;
    int count_ = 0;
};

TEST_F(Bindings, FunctionsReadArgumentsAndReturnResults)
{
    const CallOutcome outcome = run(R"(
      test.report(lamps.add(2), lamps.add(2, 0.5), lamps.named("desk"))
      local t = lamps.split({x = 3, [1] = 0, [2] = 7})
      test.report(t[1], t[2], t.n)
      test.report(lamps.many())
      test.report(select("#", lamps.many()))
    )");
    ASSERT_EQ(outcome.status, CallStatus::Ran) << outcome.error->describe();
    EXPECT_EQ(reported,
              (std::vector<std::string>{"3", "2.500000", "lamp desk", "3", "7", "2", "true", "nil", "three", "3"}));
}

struct BadCall {
    const char* name;
    const char* body;
    const char* message;
};

void PrintTo(const BadCall& bad, std::ostream* out) { *out << bad.name; }

class BadBindingCall : public Bindings, public ::testing::WithParamInterface<BadCall> {};

TEST_P(BadBindingCall, IsALuaErrorNamingTheArgument)
{
    const CallOutcome outcome = run(GetParam().body);
    ASSERT_EQ(outcome.status, CallStatus::Failed);
    EXPECT_EQ(outcome.error->kind, ScriptErrorKind::Runtime);
    EXPECT_EQ(outcome.error->message, GetParam().message);
    EXPECT_EQ(outcome.error->line, 2) << "the line of the script's call";
    // The next call of the same binding works: nothing was left half-done.
    reported.clear();
    EXPECT_EQ(run("test.report(lamps.add(1))").status, CallStatus::Ran);
    EXPECT_EQ(reported, (std::vector<std::string>{"2"}));
}

const BadCall kBadCalls[] = {
    {"MissingNumber", "lamps.add()", "bad argument #1 to 'lamps.add' (number expected, got no value)"},
    {"StringForNumber", "lamps.add('1')", "bad argument #1 to 'lamps.add' (number expected, got string)"},
    {"NilOptional", "lamps.add(1, {})", "bad argument #2 to 'lamps.add' (number expected, got table)"},
    {"NotAString", "lamps.named(5)", "bad argument #1 to 'lamps.named' (string expected, got number)"},
    {"NotAnInteger", "lamps.get(1.5)", "bad argument #1 to 'lamps.get' (number has no integer representation)"},
    {"NotATable", "lamps.split(1)", "bad argument #1 to 'lamps.split' (table expected, got number)"},
    {"CppException", "lamps.throws()", "a C++ failure"},
    {"UnknownException", "lamps.throws_other()", "an unknown C++ exception"},
    {"MethodOnTable", "lamps.get(1).set({}, 2)", "bad argument #1 to 'lamp:set' (lamp expected, got table)"},
    {"DeletedObject", "local l = lamps.get(9) l:brightness()", "'lamp:brightness': lamp #9 was deleted"},
};

INSTANTIATE_TEST_SUITE_P(Lua, BadBindingCall, ::testing::ValuesIn(kBadCalls),
                         [](const auto& test_case) { return std::string(test_case.param.name); });

TEST_F(Bindings, HandlesCarryIdsAndMethods)
{
    const InstanceId id = instance("lamp.lua", R"(
return {
  on_start = function(self) self.lamp = lamps.get(1) end,
  on_update = function(self)
    self.lamp:set(self.lamp:brightness() + 0.25)
    test.report(self.lamp:brightness(), tostring(self.lamp), self.lamp == lamps.get(1), self.lamp == lamps.get(2))
    test.report(getmetatable(self.lamp), type(self.lamp))
  end,
})");
    EXPECT_EQ(runtime().call(id, "on_start").status, CallStatus::Ran);
    EXPECT_EQ(update(id).status, CallStatus::Ran);
    EXPECT_DOUBLE_EQ(lamps_.brightness[1], 0.75);
    EXPECT_EQ(reported, (std::vector<std::string>{"0.750000", "lamp #1", "true", "false", "false", "userdata"}));

    // The lamp is deleted while the script holds its handle: the next use is a clear error.
    lamps_.brightness.erase(1);
    const CallOutcome outcome = update(id);
    ASSERT_EQ(outcome.status, CallStatus::Failed);
    EXPECT_EQ(outcome.error->message, "'lamp:brightness': lamp #1 was deleted"); // the argument is read first
    EXPECT_EQ(outcome.error->line, 5);
}

TEST_F(Bindings, EachScriptHasItsOwnCopyOfALibrary)
{
    run("lamps.add = nil");
    reported.clear();
    EXPECT_EQ(run("test.report(lamps.add(1))").status, CallStatus::Ran);
    EXPECT_EQ(reported, (std::vector<std::string>{"2"}));
}

TEST_F(Bindings, RegisteringAfterALoadOrABadNameIsRefused)
{
    EXPECT_THROW(runtime().registerLibrary("two words", {}), Error);
    EXPECT_THROW(runtime().registerLibrary("ok", {{"not ok", [](LuaCall&) {}}}), Error);
    load("first.lua", "return {}");
    try {
        runtime().registerLibrary("late", {});
        FAIL() << "no exception";
    } catch (const Error& error) {
        EXPECT_TRUE(contains(error.what(), "register bindings before the first loadScript")) << error.what();
    }
}

TEST_F(Bindings, ABindingsAllocationsDoNotRaiseUnderTheCap)
{
    // A binding pushing a big string while the heap is near the cap: its push succeeds (the cap
    // is lifted while it runs) and the script's next allocation is refused instead.
    makeRuntime([] {
        SandboxLimits limits = testLimits();
        limits.memory_bytes = 2u << 20;
        limits.max_allocation_bytes = 1u << 20;
        return limits;
    }());
    runtime().registerLibrary("big", {{"text", [](LuaCall& call) { call.pushString(std::string(1500000, 'x')); }}});
    const InstanceId id = instance("big.lua", updateScript("local keep = {} for i = 1, 3 do keep[i] = big.text() end"));
    const CallOutcome outcome = update(id);
    ASSERT_EQ(outcome.status, CallStatus::Failed);
    EXPECT_EQ(outcome.error->kind, ScriptErrorKind::Memory) << outcome.error->describe();
}

} // namespace
} // namespace lumis::test
