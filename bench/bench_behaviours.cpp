// The cost of Lua behaviours (docs/scripting.md, "Costs"): an empty on_update through the runtime
// and through the host, one binding call (node:position()), and a frame of 100 objects spun by
// scripts/spin.lua against the same motion done in C++ (100 SetTransform commands) and against a
// host with nothing to run. Rendering is left out: it is the same with or without scripts.
// Run: build/bench/bench_behaviours
#include <lumis/lua/behaviour_host.hpp>
#include <lumis/scene/document/commands.hpp>

#include "support/temp_dir.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <span>
#include <string>
#include <vector>

namespace {

using namespace lumis;

// A document of `count` nodes, each running `script` (written into a temporary scene folder).
struct Scene {
    explicit Scene(const std::string& script_text, int count = 1)
    {
        doc.setFile(dir.file("scene.json"));
        if (!script_text.empty()) {
            std::ofstream(dir.file("behaviour.lua")) << script_text;
        }
        for (int k = 0; k < count; ++k) {
            Node n;
            n.name = "object " + std::to_string(k);
            if (!script_text.empty())
                n.script = ScriptComponent{"behaviour.lua", {}};
            AddNode add(std::move(n));
            doc.apply(add);
            ids.push_back(add.id());
        }
    }
    test::TempDir dir{"lumis_bench_behaviours_"};
    SceneDocument doc;
    std::vector<NodeId> ids;
};

std::string shippedSpin()
{
    const std::filesystem::path spin = std::filesystem::path(__FILE__).parent_path().parent_path() / "scripts" / "spin.lua";
    std::ifstream in(spin);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

BehaviourHostOptions noReload()
{
    BehaviourHostOptions options;
    options.hot_reload = false;
    return options;
}

// LuaRuntime::call of an empty on_update(self, dt): the bare cost of one callback.
void BM_EmptyCallbackRuntime(benchmark::State& state)
{
    Scene scene("return { on_update = function(self, dt) end }");
    BehaviourHost host(scene.doc, noReload());
    host.update(0.0); // creates the instance
    const InstanceId instance = *host.instanceOf(scene.ids[0]);
    const ScriptValue dt(1.0 / 30.0);
    for (auto _ : state)
        benchmark::DoNotOptimize(host.runtime().call(instance, ScriptCallback::Update, std::span<const ScriptValue>(&dt, 1)));
}
BENCHMARK(BM_EmptyCallbackRuntime);

// BehaviourHost::update of one node with an empty on_update: the callback and the host's frame.
void BM_EmptyCallbackHost(benchmark::State& state)
{
    Scene scene("return { on_update = function(self, dt) end }");
    BehaviourHost host(scene.doc, noReload());
    for (auto _ : state)
        benchmark::DoNotOptimize(host.update(1.0 / 30.0));
}
BENCHMARK(BM_EmptyCallbackHost);

// 1000 node:position() calls in one on_update, per call (the loop's own cost: BM_LuaLoop).
void BM_BindingCall(benchmark::State& state)
{
    Scene scene(R"(return {
        on_start = function(self) self.node = nodes.self() end,
        on_update = function(self) local n = self.node for i = 1, 1000 do local p = n:position() end end })");
    BehaviourHost host(scene.doc, noReload());
    host.update(0.0);
    for (auto _ : state)
        host.update(1.0 / 30.0);
    state.SetItemsProcessed(state.iterations() * 1000);
}
BENCHMARK(BM_BindingCall);

void BM_LuaLoop(benchmark::State& state)
{
    Scene scene(R"(return {
        on_start = function(self) self.node = nodes.self() end,
        on_update = function(self) local n = self.node for i = 1, 1000 do local p = n end end })");
    BehaviourHost host(scene.doc, noReload());
    host.update(0.0);
    for (auto _ : state)
        host.update(1.0 / 30.0);
    state.SetItemsProcessed(state.iterations() * 1000);
}
BENCHMARK(BM_LuaLoop);

// One frame of 100 objects spun by spin.lua (each reads its rotation and applies SetTransform).
void BM_Frame100Scripted(benchmark::State& state)
{
    Scene scene(shippedSpin(), 100);
    BehaviourHostOptions options;
    options.hot_reload = state.range(0) != 0; // the file's mtime polled every frame
    BehaviourHost host(scene.doc, options);
    host.update(0.0);
    for (auto _ : state)
        benchmark::DoNotOptimize(host.update(1.0 / 30.0));
    state.SetLabel(options.hot_reload ? "hot reload on" : "hot reload off");
}
BENCHMARK(BM_Frame100Scripted)->Arg(0)->Arg(1);

// The same frame without scripts: the same 100 rotations applied as SetTransform commands in C++.
void BM_Frame100Native(benchmark::State& state)
{
    Scene scene("", 100);
    const double speed = 45.0, dt = 1.0 / 30.0;
    for (auto _ : state) {
        for (const NodeId id : scene.ids) {
            Transform t = scene.doc.node(id)->transform;
            t.rotation_deg.z = std::fmod(t.rotation_deg.z + speed * dt, 360.0);
            SetTransform command(id, t);
            scene.doc.apply(command);
        }
    }
}
BENCHMARK(BM_Frame100Native);

// A host over 100 nodes none of which has a script: what an idle frame costs.
void BM_Frame100NoScripts(benchmark::State& state)
{
    Scene scene("", 100);
    BehaviourHost host(scene.doc);
    for (auto _ : state)
        benchmark::DoNotOptimize(host.update(1.0 / 30.0));
}
BENCHMARK(BM_Frame100NoScripts);

} // namespace

BENCHMARK_MAIN();
