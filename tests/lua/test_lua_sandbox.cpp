// What a sandboxed script sees: the whitelist, its own copies of the libraries, the metered
// pattern matcher behaving as Lua's own, the charged functions giving Lua's results.
#include "lua_test_support.hpp"

namespace lumis::test {
namespace {

// Runs an instance's on_update, which must succeed.
void expectRuns(LuaRuntime& runtime, InstanceId id)
{
    const CallOutcome outcome = runtime.call(id, ScriptCallback::Update);
    EXPECT_EQ(outcome.status, CallStatus::Ran) << (outcome.error ? outcome.error->describe() : "");
}

class Sandbox : public LuaTest {
protected:
    void run(const std::string& body)
    {
        const InstanceId id = instance("script" + std::to_string(++count_) + ".lua", updateScript(body));
        expectRuns(runtime(), id);
    }

private:
    int count_ = 0;
};

TEST_F(Sandbox, TheEnvironmentHoldsTheWhitelistOnly)
{
    run(R"(
      local names = {}
      for name in pairs(_G) do names[#names + 1] = name end
      table.sort(names)
      test.report(table.concat(names, " "))
      local os_names = {}
      for name in pairs(os) do os_names[#os_names + 1] = name end
      table.sort(os_names)
      test.report(table.concat(os_names, " "))
      test.report(_G == _ENV, rawget(string, "dump"), rawget(_G, "io"))
    )");
    ASSERT_EQ(reported.size(), 5u);
    EXPECT_EQ(reported[0], "_G _VERSION assert collectgarbage coroutine error getmetatable ipairs math next os pairs "
                           "pcall print rawequal rawget rawlen rawset select setmetatable string table test tonumber "
                           "tostring type utf8 xpcall");
    EXPECT_EQ(reported[1], "clock time");
    EXPECT_EQ(reported[2], "true");
    EXPECT_EQ(reported[3], "nil"); // string.dump is absent (reading it names why, see the hostile tests)
    EXPECT_EQ(reported[4], "nil");
}

TEST_F(Sandbox, OneScriptChangingALibraryChangesNobodyElses)
{
    const InstanceId vandal = instance("vandal.lua", updateScript(R"(
      string.rep = function() return "hacked" end
      table.insert = nil
      math.pi = 3
      rawset(_G, "print", nil)
      test.report = nil
      local ok = pcall(function() os.clock = nil end)
    )"));
    const InstanceId victim = instance("victim.lua", updateScript(R"(
      test.report(string.rep("a", 3), ("b"):rep(2), type(table.insert), math.pi > 3.14, type(print), type(os.clock))
    )"));
    expectRuns(runtime(), vandal);
    expectRuns(runtime(), victim);
    EXPECT_EQ(reported, (std::vector<std::string>{"aaa", "bb", "function", "true", "function", "function"}));
}

TEST_F(Sandbox, GlobalsOfOneScriptAreNotAnothers)
{
    const InstanceId a = instance("a.lua", updateScript("shared = 'from a'"));
    const InstanceId b = instance("b.lua", updateScript("test.report(shared)"));
    expectRuns(runtime(), a);
    expectRuns(runtime(), b);
    EXPECT_EQ(reported, (std::vector<std::string>{"nil"}));
}

TEST_F(Sandbox, SharedMetatablesAreLocked)
{
    run(R"(test.report(getmetatable(""), getmetatable(_G), getmetatable(string), getmetatable(os)))");
    EXPECT_EQ(reported, (std::vector<std::string>{"false", "false", "false", "false"}));
}

// Expressions and what stock Lua 5.4.4 gives for them (lua5.4 -e), values joined by '|'.
struct Agreement {
    const char* expression;
    const char* stock_lua;
};

void PrintTo(const Agreement& agreement, std::ostream* out) { *out << agreement.expression; }

class AgreesWithLua : public LuaTest, public ::testing::WithParamInterface<Agreement> {};

TEST_P(AgreesWithLua, InTheSandbox)
{
    const std::string body = "local function show(...) local t = {} for i = 1, select('#', ...) do "
                             "t[#t + 1] = tostring((select(i, ...))) end return table.concat(t, '|') end\n"
                             "test.report(show(" +
                             std::string(GetParam().expression) + "))";
    const InstanceId id = instance("agree.lua", updateScript(body));
    const CallOutcome outcome = update(id);
    ASSERT_EQ(outcome.status, CallStatus::Ran) << (outcome.error ? outcome.error->describe() : "");
    EXPECT_EQ(reported, (std::vector<std::string>{GetParam().stock_lua}));
}

// The metered matcher (string.find/match/gmatch/gsub).
const Agreement kPatterns[] = {
    {R"lua(("hello world from Lua"):find("wor"))lua", "7|9"},
    {R"lua(("hello world from Lua"):find("o", 6))lua", "8|8"},
    {R"lua(("hello world from Lua"):find("%s(%a+)"))lua", "6|11|world"},
    {R"lua(("hello world from Lua"):find(".", 1, true))lua", "nil"},
    {R"lua(("hello world from Lua"):find("o", -5))lua", "nil"},
    {R"lua(("hello world from Lua"):match("^(%w+)"))lua", "hello"},
    {R"lua(("hello world from Lua"):match("(%a+)$"))lua", "Lua"},
    {R"lua(("hello world from Lua"):match("()ll()"))lua", "3|5"},
    {R"lua(("key = value"):match("^(%w+)%s*=%s*(%w+)$"))lua", "key|value"},
    {R"lua(("THE (quick) fox"):find("%((%a+)%)"))lua", "5|11|quick"},
    {R"lua(("f(a(b)c)d"):match("%b()"))lua", "(a(b)c)"},
    {R"lua(("THE (quick) fox"):gsub("%f[%a]%a+", function(w) return w:lower() end))lua", "the (quick) fox|3"},
    {R"lua(("abc"):gsub("", "-"))lua", "-a-b-c-|4"},
    {R"lua(("hello world"):gsub("o", {o = "0"}))lua", "hell0 w0rld|2"},
    {R"lua(("abc"):gsub("%w", "%0%0"))lua", "aabbcc|3"},
    {R"lua(("abc"):gsub("%w", "%1", 2))lua", "abc|2"},
    {R"lua(("aaa"):match("(a-)a"))lua", ""},
    {R"lua(("xyzzy"):match("(z)%1"))lua", "z"},
    {R"lua(("  trim me  "):match("^%s*(.-)%s*$"))lua", "trim me"},
    {R"lua(("[[x]]"):find("[%[]"))lua", "1|1"},
    {R"lua(("a.b"):find(".", 1, true))lua", "2|2"},
    {R"lua(("a+b"):gsub("%+", " plus "))lua", "a plus b|1"},
    {R"lua(("x = 1, y = 22"):gsub("(%w+) = (%w+)", "%2 = %1"))lua", "1 = x, 22 = y|2"},
    {R"lua(("one two  three"):find("%s+", 5))lua", "8|9"},
    {R"lua(("2024-01-15"):match("(%d+)-(%d+)-(%d+)"))lua", "2024|01|15"},
    {R"lua(("ab12cd"):match("%a*(%d?)%d"))lua", "1"},
    {R"lua(("caps LOCK"):gsub("%u", "_"))lua", "caps ____|4"},
    {R"lua(("path/to/file.lua"):match("([^/]+)%.lua$"))lua", "file"},
    {R"lua(("aXb"):find("%x"))lua", "1|1"},
    {R"lua(("\0a\0"):find("a"))lua", "2|2"},
    {R"lua(("abc"):find("b", 10))lua", "nil"},
    {R"lua(("abc"):match("^$"))lua", "nil"},
    {R"lua((""):match("^$"))lua", ""},
    {R"lua((function() local w = {} for k, v in ("a=1, b=2, c=3"):gmatch("(%w+)=(%w+)") do w[#w + 1] = k .. v end return table.concat(w, ",") end)())lua",
     "a1,b2,c3"},
    {R"lua((function() local w = {} for p in ("abc"):gmatch("()") do w[#w + 1] = p end return table.concat(w, ",") end)())lua",
     "1,2,3,4"},
};
INSTANTIATE_TEST_SUITE_P(Patterns, AgreesWithLua, ::testing::ValuesIn(kPatterns));

// The charged functions run Lua's own after paying.
const Agreement kCharged[] = {
    {R"lua((function() local t = {1, 2, 3} table.insert(t, 4) table.insert(t, 1, 0) return table.concat(t, ",") end)())lua",
     "0,1,2,3,4"},
    {R"lua((function() local t = {1, 2, 3} return table.remove(t), table.remove(t, 1), table.concat(t, ",") end)())lua",
     "3|1|2"},
    {R"lua(table.concat(table.move({1, 2, 3}, 1, 3, 2), ","))lua", "1,1,2,3"},
    {R"lua(table.unpack({1, 2, 3}))lua", "1|2|3"},
    {R"lua(table.unpack({1, 2, 3}, 2))lua", "2|3"},
    {R"lua(table.unpack({1, 2, 3}, -1, 1))lua", "nil|nil|1"},
    {R"lua((function() local s = {5, 2, 8, 1} table.sort(s) return table.concat(s, ",") end)())lua", "1,2,5,8"},
    {R"lua((function() local s = {5, 2, 8, 1} table.sort(s, function(a, b) return a > b end) return table.concat(s, ",") end)())lua",
     "8,5,2,1"},
    {R"lua(table.concat({1, 2, 3}, "-", 2, 3))lua", "2-3"},
    {R"lua(table.concat({}, "x"))lua", ""},
    {R"lua(("abc"):rep(2, "-"))lua", "abc-abc"},
    {R"lua(("abc"):rep(0))lua", ""},
    {R"lua(("abc"):byte(1, -1))lua", "97|98|99"},
    {R"lua(("abc"):byte(-1))lua", "99"},
    {R"lua(("abc"):byte(10))lua", ""},
    {R"lua(utf8.len("häh"))lua", "3"},
    {R"lua(utf8.codepoint("häh", 1, -1))lua", "104|228|104"},
    {R"lua(utf8.offset("häh", 3))lua", "4"},
    {R"lua(string.packsize("i4i8"))lua", "12"},
    {R"lua(string.unpack("i4", string.pack("i4", 7)))lua", "7|5"},
    {R"lua(tonumber("0x10"), tonumber("  12  "), tonumber("z", 36), tonumber({}))lua", "16|12|35|nil"},
};
INSTANTIATE_TEST_SUITE_P(Charged, AgreesWithLua, ::testing::ValuesIn(kCharged));

TEST_F(Sandbox, ChargedAndBoundedFunctionsStillCheckTheirArguments)
{
    run(R"(
      test.report(pcall(string.find, "x", "[a"))
      test.report(pcall(table.insert, {}, 5, 1))
      test.report(pcall(table.move, {}, 1))
      test.report(pcall(string.rep))
    )");
    ASSERT_EQ(reported.size(), 8u);
    EXPECT_EQ(reported[1], "malformed pattern (missing ']')");
    EXPECT_TRUE(contains(reported[3], "(position out of bounds)")) << reported[3];
    EXPECT_TRUE(contains(reported[5], "bad argument #3")) << reported[5];
    EXPECT_TRUE(contains(reported[7], "bad argument #1")) << reported[7];
}

TEST_F(Sandbox, CoroutinesWorkUnderTheBudget)
{
    run(R"(
      local gen = coroutine.wrap(function() for i = 1, 3 do coroutine.yield(i) end return "done" end)
      test.report(gen(), gen(), gen(), gen())
      local co = coroutine.create(function(a, b) local c = coroutine.yield(a + b) return c * 2 end)
      test.report(coroutine.resume(co, 1, 2)) test.report(coroutine.resume(co, 10)) test.report(coroutine.status(co))
      test.report(coroutine.resume(co))
      local bad = coroutine.wrap(function() error("inside") end)
      local ok, message = pcall(bad) test.report(ok, message)
      test.report(coroutine.isyieldable(), coroutine.running() ~= nil)
      local closing = coroutine.create(function() local x <close> = setmetatable({}, {__close = function() test.report("closed") end}) coroutine.yield() end)
      coroutine.resume(closing) test.report(coroutine.close(closing))
    )");
    // As stock Lua 5.4.4 gives them.
    ASSERT_EQ(reported.size(), 17u) << ::testing::PrintToString(reported);
    EXPECT_TRUE(contains(reported[12], "script1.lua:8: inside")) << reported[12];
    reported[12] = "";
    EXPECT_EQ(reported,
              (std::vector<std::string>{"1", "2", "3", "done", "true", "3", "true", "20", "dead", "false",
                                        "cannot resume dead coroutine", "false", "", "false", "true", "closed", "true"}));
}

TEST_F(Sandbox, XpcallCallsItsHandlerWithTheError)
{
    run(R"(
      test.report(xpcall(function(a) return a + 1, "two" end, function(m) return "handled" end, 1))
      test.report(xpcall(function() error("oops", 0) end, function(m) return "handled: " .. m end))
      test.report(pcall(xpcall, function() end, 5))
    )");
    EXPECT_EQ(reported, (std::vector<std::string>{"true", "2", "two", "false", "handled: oops", "false",
                                                  "bad argument #2 to 'xpcall' (function expected)"}));
}

TEST_F(Sandbox, SetmetatableKeepsOrdinaryUses)
{
    run(R"(
      local Vec = {} Vec.__index = Vec
      Vec.__add = function(a, b) return setmetatable({x = a.x + b.x}, Vec) end
      function Vec:len() return math.abs(self.x) end
      local v = setmetatable({x = 2}, Vec) + setmetatable({x = -5}, Vec)
      test.report(v.x, v:len(), getmetatable(v) == Vec)
      local weak = setmetatable({}, {__mode = "k"}) test.report(type(weak))
      test.report(collectgarbage("count") > 0, os.time() > 0, os.clock() >= 0)
    )");
    EXPECT_EQ(reported, (std::vector<std::string>{"-3", "3", "true", "table", "true", "true", "true"}));
}

TEST_F(Sandbox, PrintGoesToTheLogWithItsLine)
{
    run("print('hello', 1, true, nil)");
    ASSERT_EQ(log.size(), 1u);
    EXPECT_EQ(log[0], "2: hello\t1\ttrue\tnil");
}

TEST_F(Sandbox, PrintFloodsNothing)
{
    run("for i = 1, 10000 do print(i) end");
    EXPECT_EQ(log.size(), 200u);
    EXPECT_TRUE(contains(log.back(), "later lines are dropped"));
}

} // namespace
} // namespace lumis::test
