#pragma once
// The meter of a sandboxed lua_State: the allocator with its cap, the instruction budget and its
// count hook, and the charges C library functions pay. One SandboxState per lua_State, reached
// from every thread of it through lua_getextraspace (new threads copy the main thread's).
//
// Rules for every function here that Lua calls (allocator, hook, C functions): no C++ object with
// a destructor lives in a frame a Lua error can longjmp out of.
#include <lumis/lua/sandbox_limits.hpp>

#include <lua.hpp>

#include <array>
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace lumis {
class LuaRuntime;
}

namespace lumis::lua_detail {

enum class TripReason : std::uint8_t { None, Instructions, Time, Memory };

// Deepest nesting of coroutine.resume the sandbox tracks (Lua's C stack allows ~200).
inline constexpr int kMaxResumeDepth = 256;

struct SandboxState {
    SandboxLimits limits;
    lua_State* main = nullptr;

    std::size_t memory_used = 0;
    // Script code is running: the cap and the allocation charge apply. Off in host code, in the
    // error handler and while a binding runs (a binding never sees a memory error).
    bool enforcing = false;

    std::uint64_t instructions_used = 0;
    std::uint64_t instruction_limit = 0; // 0 outside a metered call: any script work trips
    std::chrono::steady_clock::time_point deadline;
    TripReason tripped = TripReason::None;
    int trip_line = 0;           // where it tripped, when known
    char trip_source[128] = {0}; // short_src of that function
    int error_line = 0;          // the innermost Lua line when the error handler ran

    // The threads now inside coroutine.resume, so a trip can reach every running one.
    std::array<lua_State*, kMaxResumeDepth> resuming{};
    int resume_depth = 0;

    // The host side, for bindings (native_binding.cpp).
    LuaRuntime* runtime = nullptr;
    std::vector<std::string> handle_types; // registered handle type names, by HandleType::index
};

inline SandboxState& sandboxOf(lua_State* L) { return **static_cast<SandboxState**>(lua_getextraspace(L)); }

// The lua_Alloc of a sandboxed state (ud is its SandboxState).
void* sandboxAllocate(void* ud, void* block, std::size_t old_size, std::size_t new_size) noexcept;

// Creates the registry's preallocated trip messages; call once, in host mode.
void prepareTripMessages(lua_State* L, const SandboxLimits& limits);
// The count hook on `thread` (every `interval` instructions).
void installBudgetHook(lua_State* thread, int interval);

// Starts and ends one metered call (a callback, a chunk).
void beginMetered(SandboxState& state);
void endMetered(SandboxState& state);

// Marks the state tripped and makes every running thread's next instruction error.
void trip(SandboxState& state, TripReason reason, lua_State* current);
// Pushes the trip's preallocated message (no allocation) and raises it.
int raiseTripped(lua_State* L);
// Pushes the message of `reason` (for the host's report).
void pushTripMessage(lua_State* L, TripReason reason);
// Adds `units` to the budget; trips and raises when it is spent (or already tripped). For C
// functions whose work the hook does not see.
void charge(lua_State* L, std::uint64_t units);

} // namespace lumis::lua_detail
