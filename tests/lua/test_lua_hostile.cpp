// The hostile scripts of issue 13 and docs/scripting.md ("Sandbox"): each is stopped with a clear
// error, its instance is paused, and another script's next callback still runs.
#include "lua_test_support.hpp"

#include <chrono>

namespace lumis::test {
namespace {

struct Hostile {
    const char* name;
    const char* body; // of on_update
    ScriptErrorKind kind;
    const char* message; // part of the error message
};

void PrintTo(const Hostile& hostile, std::ostream* out) { *out << hostile.name; }

class HostileScript : public LuaTest, public ::testing::WithParamInterface<Hostile> {};

TEST_P(HostileScript, IsContainedAndTheOtherScriptGoesOn)
{
    const Hostile& hostile = GetParam();
    const InstanceId bad = instance("hostile.lua", updateScript(hostile.body));
    const InstanceId good = instance("good.lua", updateScript("self.n = (self.n or 0) + 1; test.report(self.n)"));

    const auto start = std::chrono::steady_clock::now();
    const CallOutcome outcome = update(bad);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    ASSERT_EQ(outcome.status, CallStatus::Failed);
    ASSERT_TRUE(outcome.error.has_value());
    EXPECT_EQ(outcome.error->kind, hostile.kind) << outcome.error->describe();
    EXPECT_TRUE(contains(outcome.error->message, hostile.message)) << outcome.error->describe();
    EXPECT_TRUE(contains(outcome.error->file, "hostile.lua"));
    EXPECT_EQ(outcome.error->callback, "on_update");
    RecordProperty("seconds", std::to_string(seconds)); // how soon it was stopped: reported, never asserted
    EXPECT_TRUE(runtime().paused(bad));
    EXPECT_EQ(update(bad).status, CallStatus::Paused);

    EXPECT_EQ(update(good).status, CallStatus::Ran);
    EXPECT_EQ(update(good).status, CallStatus::Ran);
    EXPECT_EQ(reported, (std::vector<std::string>{"1", "2"}));
}

const Hostile kHostile[] = {
    {"InfiniteLoop", "while true do end", ScriptErrorKind::Budget, "instruction budget exceeded"},
    {"HugeRep", "local s = string.rep('x', 2^31)", ScriptErrorKind::Runtime, "string.rep: the result would be"},
    {"HugeRepMethod", "local s = ('x'):rep(2^31)", ScriptErrorKind::Runtime, "over the sandbox's limit"},
    {"RepSeparator", "local s = ('x'):rep(2^20, ('y'):rep(100))", ScriptErrorKind::Runtime, "string.rep"},
    {"PathologicalPattern", "string.find(string.rep('a', 1e5), '.-.-.-.-b')", ScriptErrorKind::Budget,
     "instruction budget exceeded"},
    {"QuadraticPattern", "string.find(string.rep('a', 1e5), 'a*b')", ScriptErrorKind::Budget, "instruction budget exceeded"},
    {"BacktrackingMatch", "(('a'):rep(1e4)):match(('a.*'):rep(10) .. 'b')", ScriptErrorKind::Budget,
     "instruction budget exceeded"},
    {"PatternGsub", "string.gsub(string.rep('a', 1e5), '.-.-.-b', '')", ScriptErrorKind::Budget, "instruction budget exceeded"},
    {"PatternGmatch", "for m in string.gmatch(string.rep('a', 1e5), '.-.-.-b') do end", ScriptErrorKind::Budget,
     "instruction budget exceeded"},
    {"PlainFindLoop", "local s = ('x'):rep(1e6) while true do s:find('y', 1, true) end", ScriptErrorKind::Budget,
     "instruction budget exceeded"},
    {"OsExecute", "os.execute('touch /tmp/lumis_escaped')", ScriptErrorKind::Runtime,
     "'os.execute' is not available to lumis scripts"},
    {"OsGetenv", "return os.getenv('HOME')", ScriptErrorKind::Runtime, "'os.getenv' is not available"},
    {"IoOpen", "io.open('/etc/passwd')", ScriptErrorKind::Runtime, "'io' is not available to lumis scripts"},
    {"Require", "require('os')", ScriptErrorKind::Runtime, "'require' is not available to lumis scripts"},
    {"Load", "load('return 1')", ScriptErrorKind::Runtime, "'load' is not available to lumis scripts"},
    {"LoadBinary", "load('\\27Lua\\84\\0')", ScriptErrorKind::Runtime, "'load' is not available"},
    {"StringDump", "string.dump(function() end)", ScriptErrorKind::Runtime, "'string.dump' is not available to lumis scripts"},
    {"Dofile", "dofile('/etc/passwd')", ScriptErrorKind::Runtime, "'dofile' is not available"},
    {"Package", "package.loadlib('libc.so.6', 'system')", ScriptErrorKind::Runtime, "'package' is not available"},
    {"DebugSethook", "debug.sethook()", ScriptErrorKind::Runtime, "'debug' is not available to lumis scripts"},
    {"SetmetatableOnG", "setmetatable(_G, {__index = function() return os end})", ScriptErrorKind::Runtime,
     "keeps the sandbox's metatable"},
    {"SetmetatableOnEnv", "setmetatable(_ENV, nil)", ScriptErrorKind::Runtime, "keeps the sandbox's metatable"},
    {"StringMetatable", "getmetatable('').__index.rep = nil", ScriptErrorKind::Runtime, "attempt to index"},
    {"CollectgarbageStop", "collectgarbage('stop')", ScriptErrorKind::Runtime, "collectgarbage(\"stop\") is not available"},
    {"CollectgarbageCollect", "collectgarbage()", ScriptErrorKind::Runtime, "collectgarbage(\"collect\")"},
    {"CollectgarbageGenerational", "collectgarbage('generational')", ScriptErrorKind::Runtime, "not available"},
    // A million small frames (Lua's stack limit) need ~76 MB: the memory cap stops them first.
    {"DeepRecursion", "local function f() return 1 + f() end f()", ScriptErrorKind::Memory, "memory limit exceeded"},
    {"DeepRecursionWideFrames", "local function f(a, b, c, d, e, g, h, i) return 1 + f(a, b, c, d, e, g, h, i) end f()",
     ScriptErrorKind::Runtime, "stack overflow"},
    {"DeepCRecursion", "local function f() return ('x'):gsub('x', f) end f()", ScriptErrorKind::Runtime, "stack overflow"},
    {"ErrorObjectTostring", "error(setmetatable({}, {__tostring = function() while true do end end}))",
     ScriptErrorKind::Runtime, "(error object is a table value)"},
    {"ErrorInGc", "setmetatable({}, {__gc = function() error('boom') end})", ScriptErrorKind::Runtime,
     "metatables with __gc are refused"},
    {"LoopInGc", "setmetatable({}, {__gc = function() while true do end end})", ScriptErrorKind::Runtime,
     "metatables with __gc are refused"},
    {"GcAddedLater", "local mt = {__gc = false}; setmetatable({}, mt); mt.__gc = function() while true do end end",
     ScriptErrorKind::Runtime, "metatables with __gc are refused"},
    {"LoopingCoroutine", "local co = coroutine.create(function() while true do end end) coroutine.resume(co)",
     ScriptErrorKind::Budget, "instruction budget exceeded"},
    {"LoopingWrap", "coroutine.wrap(function() while true do end end)()", ScriptErrorKind::Budget,
     "instruction budget exceeded"},
    {"CoroutineSpam", "while true do coroutine.wrap(function() for i = 1, 900 do end end)() end",
     ScriptErrorKind::Budget, "instruction budget exceeded"},
    {"YieldingLoop",
     "local co = coroutine.wrap(function() while true do for i = 1, 500 do end coroutine.yield() end end) "
     "while true do co() end",
     ScriptErrorKind::Budget, "instruction budget exceeded"},
    {"XpcallLoopingHandler", "xpcall(function() while true do end end, function() while true do end end)",
     ScriptErrorKind::Budget, "instruction budget exceeded"},
    {"XpcallHandlerLoopsOnError", "xpcall(function() error('x') end, function() while true do end end)",
     ScriptErrorKind::Budget, "instruction budget exceeded"},
    {"PcallSwallowsBudget", "while true do pcall(function() while true do end end) end", ScriptErrorKind::Budget,
     "instruction budget exceeded"},
    {"PcallThenCarryOn", "local ok = pcall(function() while true do end end) test.report('escaped', ok)",
     ScriptErrorKind::Budget, "instruction budget exceeded"},
    {"PcallErrorObject", "while true do pcall(error, setmetatable({}, {__tostring = function() while true do end end})) end",
     ScriptErrorKind::Budget, "instruction budget exceeded"},
    {"CloseLoop", "do local x <close> = setmetatable({}, {__close = function() while true do end end}) end",
     ScriptErrorKind::Budget, "instruction budget exceeded"},
    {"CloseAfterTrip", "local x <close> = setmetatable({}, {__close = function() while true do end end}) while true do end",
     ScriptErrorKind::Budget, "instruction budget exceeded"},
    {"TableMoveHuge", "table.move({}, 1, 1e12, 1)", ScriptErrorKind::Budget, "instruction budget exceeded"},
    {"TableInsertLen", "local t = setmetatable({}, {__len = function() return 2^40 end}) table.insert(t, 1, 0)",
     ScriptErrorKind::Budget, "instruction budget exceeded"},
    {"ConcatTostringIndex", "local t = setmetatable({}, {__index = function() return 'x' end}) table.concat(t, '', 1, 1e12)",
     ScriptErrorKind::Budget, "instruction budget exceeded"},
    {"LongConcatLoop", "local s = ('x'):rep(1e6) while true do local t = s .. s end", ScriptErrorKind::Budget,
     "instruction budget exceeded"},
    {"PacksizeLoop", "local f = ('i4'):rep(1e5) while true do string.packsize(f) end", ScriptErrorKind::Budget,
     "instruction budget exceeded"},
    {"TonumberLoop", "local s = (' '):rep(1e6) while true do tonumber(s) end", ScriptErrorKind::Budget,
     "instruction budget exceeded"},
    {"SortHuge", "local t = {} for i = 1, 1e6 do t[i] = -i end table.sort(t)", ScriptErrorKind::Budget,
     "instruction budget exceeded"},
};

INSTANTIATE_TEST_SUITE_P(Lua, HostileScript, ::testing::ValuesIn(kHostile),
                         [](const auto& test_case) { return std::string(test_case.param.name); });

// The memory cap, in a runtime with a small one.
class MemoryCap : public LuaTest {
protected:
    MemoryCap()
    {
        SandboxLimits limits = testLimits();
        limits.memory_bytes = 4u << 20;
        limits.max_allocation_bytes = 1u << 20;
        limits.instructions_per_callback = 100'000'000; // the cap, not the budget, must stop them
        makeRuntime(limits);
    }
};

TEST_F(MemoryCap, ATableGrowingLoopIsStoppedAndItsMemoryReturns)
{
    const std::size_t before = runtime().memoryUsed();
    const InstanceId bad = instance("grow.lua", updateScript("local t = {} while true do t[#t + 1] = {} end"));
    const InstanceId keeper = instance("keep.lua",
                                       updateScript("self.t = self.t or {} for i = 1, 1e9 do self.t[#self.t + 1] = {i} end"));
    const InstanceId good = instance("good.lua", updateScript("local t = {} for i = 1, 1000 do t[i] = {i} end "
                                                              "test.report(#t)"));
    for (InstanceId hostile : {bad, keeper}) {
        const auto start = std::chrono::steady_clock::now();
        const CallOutcome outcome = update(hostile);
        ASSERT_EQ(outcome.status, CallStatus::Failed);
        EXPECT_EQ(outcome.error->kind, ScriptErrorKind::Memory) << outcome.error->describe();
        EXPECT_TRUE(contains(outcome.error->message, "memory limit exceeded")) << outcome.error->describe();
        RecordProperty("seconds", std::to_string(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()));
        // The instance that kept its table in self lost it: the heap is back near where it was.
        EXPECT_LT(runtime().memoryUsed(), before + (1u << 20));
        EXPECT_EQ(update(good).status, CallStatus::Ran);
    }
    EXPECT_EQ(reported, (std::vector<std::string>{"1000", "1000"}));
}

TEST_F(MemoryCap, PcallCannotSwallowTheCap)
{
    const InstanceId bad = instance(
        "grow.lua", updateScript("local t = {} while true do pcall(function() t[#t + 1] = ('x'):rep(1000) .. #t end) end"));
    const auto start = std::chrono::steady_clock::now();
    const CallOutcome outcome = update(bad);
    ASSERT_EQ(outcome.status, CallStatus::Failed);
    EXPECT_EQ(outcome.error->kind, ScriptErrorKind::Memory) << outcome.error->describe();
    RecordProperty("seconds", std::to_string(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()));
}

TEST_F(MemoryCap, OneBlockPastTheLimitIsRefused)
{
    const InstanceId bad = instance("block.lua", updateScript("local s = ('x'):rep(2^19) local t = s .. s .. s"));
    const CallOutcome outcome = update(bad);
    ASSERT_EQ(outcome.status, CallStatus::Failed);
    EXPECT_EQ(outcome.error->kind, ScriptErrorKind::Memory) << outcome.error->describe();
}

TEST(LuaTimeLimit, ABudgetTooLargeForTheClockEndsAtTheTimeLimit)
{
    SandboxLimits limits;
    limits.instructions_per_callback = 1'000'000'000'000;
    limits.time_per_callback = std::chrono::milliseconds(50);
    LuaRuntime runtime(limits);
    TempDir folder("lumis_lua_test_");
    std::ofstream(folder / "spin.lua") << updateScript("while true do end");
    const ScriptId script = runtime.loadScript(folder / "spin.lua");
    const InstanceId spin = runtime.createInstance(script);
    const auto start = std::chrono::steady_clock::now();
    const CallOutcome outcome = runtime.call(spin, ScriptCallback::Update);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ASSERT_EQ(outcome.status, CallStatus::Failed);
    EXPECT_EQ(outcome.error->kind, ScriptErrorKind::Time) << outcome.error->describe();
    EXPECT_TRUE(contains(outcome.error->message, "time limit exceeded (a callback may run 50 ms)"));
    EXPECT_GE(seconds, 0.05); // not before the limit (a slow machine only adds to this)
}

TEST_F(LuaTest, AChunkThatLoopsAtLoadIsStoppedAndReportedAsTheLoad)
{
    const ScriptId script = load("spin.lua", "while true do end");
    EXPECT_FALSE(runtime().scriptLoaded(script));
    ASSERT_TRUE(runtime().scriptError(script).has_value());
    EXPECT_EQ(runtime().scriptError(script)->kind, ScriptErrorKind::Budget);
    EXPECT_EQ(runtime().scriptError(script)->callback, "load");
    EXPECT_EQ(runtime().scriptError(script)->line, 1);
}

TEST_F(LuaTest, ABinaryChunkFileIsRefused)
{
    const ScriptId script = load("binary.lua", std::string("\x1bLua\x54\x00\x19\x93\r\n\x1a\n", 12));
    ASSERT_TRUE(runtime().scriptError(script).has_value());
    EXPECT_EQ(runtime().scriptError(script)->kind, ScriptErrorKind::Syntax);
    EXPECT_TRUE(contains(runtime().scriptError(script)->message, "attempt to load a binary chunk (mode is 't')"))
        << runtime().scriptError(script)->describe();
}

TEST_F(LuaTest, ATripIsReportedWhereItHappened)
{
    const InstanceId bad = instance("spin.lua",
                                    "local function spin()\n  while true do\n  end\nend\n" + updateScript("spin()"));
    const CallOutcome outcome = update(bad);
    ASSERT_TRUE(outcome.error.has_value());
    EXPECT_TRUE(outcome.error->line == 2 || outcome.error->line == 3) << outcome.error->describe();
    EXPECT_TRUE(contains(outcome.error->traceback, "spin")) << outcome.error->traceback << "|" << outcome.error->describe();
}

} // namespace
} // namespace lumis::test
