// What the Lua sandbox costs (docs/scripting.md, "Sandbox"): one empty callback from C++, one
// call of a C++ binding and of a handle's method from Lua, a plain Lua call for comparison, the
// metered pattern matcher, and the Lua part of a frame of 100 scripted objects. Single thread.
// Run: build/bench/bench_lua
#include <lumis/lua.hpp>
#include "support/temp_dir.hpp"

#include <benchmark/benchmark.h>

#include <fstream>
#include <memory>

namespace {

using namespace lumis;

// A runtime with a `bench` library and a `thing` handle type, and scripts in a scratch folder.
struct Bench {
    Bench()
    {
        type = runtime.registerHandleType("thing", {{"value", [](LuaCall& call) {
                                                         call.pushNumber(static_cast<double>(call.handle(1, Bench::type)));
                                                     }}});
        runtime.registerLibrary("bench", {{"identity", [](LuaCall& call) { call.pushNumber(call.number(1)); }},
                                          {"thing", [](LuaCall& call) { call.pushHandle(Bench::type, 7); }}});
    }

    InstanceId instance(const std::string& name, const std::string& text)
    {
        std::ofstream(folder / name) << text;
        const ScriptId script = runtime.loadScript(folder / name);
        if (const auto& error = runtime.scriptError(script))
            throw Error(error->describe());
        return runtime.createInstance(script);
    }

    void run(benchmark::State& state, InstanceId id, int calls_per_iteration)
    {
        const ScriptValue dt(1.0 / 60.0);
        for (auto _ : state) {
            const CallOutcome outcome = runtime.call(id, ScriptCallback::Update, std::span<const ScriptValue>(&dt, 1));
            if (outcome.status != CallStatus::Ran)
                state.SkipWithError(outcome.error ? outcome.error->describe().c_str() : "did not run");
        }
        state.SetItemsProcessed(state.iterations() * calls_per_iteration);
    }

    static inline HandleType type;
    test::TempDir folder{"lumis_bench_lua_"};
    LuaRuntime runtime;
};

// C++ → Lua: call(instance, on_update, dt) of a callback that does nothing.
void BM_EmptyCallback(benchmark::State& state)
{
    Bench bench;
    bench.run(state, bench.instance("empty.lua", "return { on_update = function(self, dt) end }"), 1);
}
BENCHMARK(BM_EmptyCallback);

// A callback that reads and writes self, as a rotate script does.
void BM_SmallCallback(benchmark::State& state)
{
    Bench bench;
    bench.run(state,
              bench.instance("spin.lua", "return { on_update = function(self, dt) "
                                         "self.angle = ((self.angle or 0) + dt * 90) % 360 end }"),
              1);
}
BENCHMARK(BM_SmallCallback);

constexpr int kCallsPerLoop = 1000;

// Lua → Lua, the baseline of the two below (1000 calls per callback).
void BM_LuaFunctionCall(benchmark::State& state)
{
    Bench bench;
    bench.run(state,
              bench.instance("lua.lua", "local function identity(x) return x end\n"
                                        "return { on_update = function(self) local s = 0 "
                                        "for i = 1, 1000 do s = s + identity(i) end end }"),
              kCallsPerLoop);
}
BENCHMARK(BM_LuaFunctionCall);

// Lua → C++: a registered binding reading a number and returning it.
void BM_BindingCall(benchmark::State& state)
{
    Bench bench;
    bench.run(state,
              bench.instance("binding.lua", "local identity = bench.identity\n"
                                            "return { on_update = function(self) local s = 0 "
                                            "for i = 1, 1000 do s = s + identity(i) end end }"),
              kCallsPerLoop);
}
BENCHMARK(BM_BindingCall);

// Lua → C++: a handle's method (metatable lookup, handle check, id read).
void BM_HandleMethodCall(benchmark::State& state)
{
    Bench bench;
    bench.run(state,
              bench.instance("handle.lua", "local thing = bench.thing()\n"
                                           "return { on_update = function(self) local s = 0 "
                                           "for i = 1, 1000 do s = s + thing:value() end end }"),
              kCallsPerLoop);
}
BENCHMARK(BM_HandleMethodCall);

// The metered matcher on an ordinary pattern (a key = value line, 1000 times per callback).
void BM_PatternMatch(benchmark::State& state)
{
    Bench bench;
    bench.run(state,
              bench.instance("match.lua", "local line = 'intensity = 12.5'\n"
                                          "return { on_update = function(self) for i = 1, 1000 do "
                                          "local k, v = line:match('^(%w+)%s*=%s*([%d%.]+)$') end end }"),
              kCallsPerLoop);
}
BENCHMARK(BM_PatternMatch);

// The Lua part of a frame: on_update of 100 instances of a small behaviour.
void BM_HundredScriptedObjects(benchmark::State& state)
{
    Bench bench;
    std::ofstream(bench.folder / "spin.lua")
        << "return { properties = { speed = { type = 'number', default = 90 } },\n"
           "  on_update = function(self, dt) self.angle = ((self.angle or 0) + dt * self.speed) % 360 end }";
    const ScriptId script = bench.runtime.loadScript(bench.folder / "spin.lua");
    std::vector<InstanceId> instances;
    for (int i = 0; i < 100; ++i)
        instances.push_back(bench.runtime.createInstance(script, {{"speed", 30.0 + i}}));
    const ScriptValue dt(1.0 / 60.0);
    for (auto _ : state)
        for (InstanceId id : instances)
            bench.runtime.call(id, ScriptCallback::Update, std::span<const ScriptValue>(&dt, 1));
    state.SetItemsProcessed(state.iterations() * 100);
}
BENCHMARK(BM_HundredScriptedObjects)->Unit(benchmark::kMicrosecond);

} // namespace

BENCHMARK_MAIN();
