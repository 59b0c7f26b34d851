#pragma once
// What a LuaRuntime lets its scripts use (docs/scripting.md, "Sandbox"). A script that goes past
// a limit gets a Lua error it cannot swallow; its instance is paused and every other goes on.
#include <chrono>
#include <cstddef>
#include <cstdint>

namespace lumis {

struct SandboxLimits {
    // Heap of the whole runtime (every script, its self tables and the libraries): an allocation
    // that would pass it fails and the callback ends with a memory error.
    std::size_t memory_bytes = std::size_t{64} << 20;
    // One block (a string, a table's array part): bounds what one VM instruction can copy.
    std::size_t max_allocation_bytes = std::size_t{16} << 20;
    // Work of one callback (or of a script's top-level chunk) in budget units: one unit is one VM
    // instruction, one step of the pattern matcher, one element a table function moves, 64 bytes
    // allocated. Once spent, every later instruction of the callback errors again (pcall cannot
    // swallow it).
    std::uint64_t instructions_per_callback = 10'000'000;
    // A backstop for work the units do not see (comparing two long strings is one instruction):
    // checked at every budget hook.
    std::chrono::milliseconds time_per_callback{1000};
    // The longest string string.rep may build.
    std::size_t max_string_bytes = std::size_t{4} << 20;
    // The count hook runs every this many instructions (a coroutine's creation costs as much).
    int hook_interval = 1000;
    // The largest script file read.
    std::size_t max_script_bytes = std::size_t{1} << 20;
};

} // namespace lumis
