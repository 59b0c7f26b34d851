#include <lumis/lua/detail/sandbox_state.hpp>

#include <cstdlib>
#include <cstring>
#include <string>

namespace lumis::lua_detail {
namespace {

// Registry keys (their addresses) of the preallocated trip messages: raising one allocates
// nothing, so a tripped callback that keeps failing never runs an emergency collection.
char instructions_message_key, time_message_key, memory_message_key;

void* messageKey(TripReason reason)
{
    switch (reason) {
    case TripReason::Time: return &time_message_key;
    case TripReason::Memory: return &memory_message_key;
    default: return &instructions_message_key;
    }
}

void recordPosition(SandboxState& state, lua_State* L, lua_Debug* ar)
{
    if (lua_getinfo(L, "Sl", ar) == 0)
        return;
    state.trip_line = ar->currentline;
    std::strncpy(state.trip_source, ar->short_src, sizeof state.trip_source - 1);
    state.trip_source[sizeof state.trip_source - 1] = '\0';
}

// Records where the innermost Lua function is (for a trip from a C function or the hook).
void recordCallerPosition(SandboxState& state, lua_State* L)
{
    lua_Debug ar;
    for (int level = 0; lua_getstack(L, level, &ar) != 0; ++level) {
        if (lua_getinfo(L, "Sl", &ar) != 0 && ar.currentline > 0) {
            recordPosition(state, L, &ar);
            return;
        }
    }
}

void budgetHook(lua_State* L, lua_Debug* ar)
{
    SandboxState& state = sandboxOf(L);
    if (state.tripped == TripReason::None) {
        state.instructions_used += static_cast<std::uint64_t>(lua_gethookcount(L));
        TripReason reason = TripReason::None;
        if (state.instructions_used > state.instruction_limit)
            reason = TripReason::Instructions;
        else if (std::chrono::steady_clock::now() > state.deadline)
            reason = TripReason::Time;
        if (reason == TripReason::None) {
            // A thread left at one-instruction hooks by an earlier trip goes back to the interval.
            if (lua_gethookcount(L) != state.limits.hook_interval)
                installBudgetHook(L, state.limits.hook_interval);
            return;
        }
        recordPosition(state, L, ar);
        trip(state, reason, L);
    }
    raiseTripped(L);
}

} // namespace

namespace {

// Whether a script may grow the heap by `growth` bytes into one block of `new_size`; charges it.
bool mayGrow(SandboxState& state, std::size_t growth, std::size_t new_size)
{
    if (state.tripped != TripReason::None) {
        // The callback errors at its next instruction; until then (the error handler's stack, a
        // C function finishing) the heap may pass the cap by an eighth, never more.
        return state.memory_used + growth <= state.limits.memory_bytes + state.limits.memory_bytes / 8;
    }
    if (new_size > state.limits.max_allocation_bytes || state.memory_used + growth > state.limits.memory_bytes) {
        trip(state, TripReason::Memory, nullptr);
        return false;
    }
    // Allocation is work the hook does not count: a C loop that builds strings pays here.
    state.instructions_used += 1 + growth / 64;
    if (state.instructions_used > state.instruction_limit) {
        trip(state, TripReason::Instructions, nullptr);
        return false;
    }
    return true;
}

} // namespace

void* sandboxAllocate(void* ud, void* block, std::size_t old_size, std::size_t new_size) noexcept
{
    auto& state = *static_cast<SandboxState*>(ud);
    const std::size_t held = block != nullptr ? old_size : 0; // for a new block old_size is a type tag
    if (new_size == 0) {
        std::free(block);
        state.memory_used -= held;
        return nullptr;
    }
    if (new_size > held && state.enforcing && !mayGrow(state, new_size - held, new_size))
        return nullptr;
    void* resized = std::realloc(block, new_size);
    if (resized != nullptr)
        state.memory_used = state.memory_used - held + new_size;
    return resized;
}

void prepareTripMessages(lua_State* L, const SandboxLimits& limits)
{
    const std::string instructions = "instruction budget exceeded (a callback may run " +
                                     std::to_string(limits.instructions_per_callback) + " instructions)";
    const std::string time = "time limit exceeded (a callback may run " +
                             std::to_string(limits.time_per_callback.count()) + " ms)";
    const std::string memory = "memory limit exceeded (the scripts may use " + std::to_string(limits.memory_bytes >> 10) +
                               " KiB together, one block " + std::to_string(limits.max_allocation_bytes >> 10) + " KiB)";
    lua_pushlstring(L, instructions.data(), instructions.size());
    lua_rawsetp(L, LUA_REGISTRYINDEX, &instructions_message_key);
    lua_pushlstring(L, time.data(), time.size());
    lua_rawsetp(L, LUA_REGISTRYINDEX, &time_message_key);
    lua_pushlstring(L, memory.data(), memory.size());
    lua_rawsetp(L, LUA_REGISTRYINDEX, &memory_message_key);
}

void installBudgetHook(lua_State* thread, int interval) { lua_sethook(thread, budgetHook, LUA_MASKCOUNT, interval); }

void beginMetered(SandboxState& state)
{
    state.instructions_used = 0;
    state.instruction_limit = state.limits.instructions_per_callback;
    state.deadline = std::chrono::steady_clock::now() + state.limits.time_per_callback;
    state.tripped = TripReason::None;
    state.trip_line = 0;
    state.trip_source[0] = '\0';
    state.resume_depth = 0;
    state.enforcing = true;
    installBudgetHook(state.main, state.limits.hook_interval);
}

void endMetered(SandboxState& state)
{
    state.enforcing = false;
    state.instruction_limit = 0;
    state.resume_depth = 0;
}

void trip(SandboxState& state, TripReason reason, lua_State* current)
{
    if (state.tripped == TripReason::None)
        state.tripped = reason;
    // lua_sethook may be called at any time (even from the allocator): one-instruction hooks on
    // every running thread make the next instruction raise the trip again.
    if (current != nullptr)
        installBudgetHook(current, 1);
    installBudgetHook(state.main, 1);
    for (int i = 0; i < state.resume_depth; ++i)
        installBudgetHook(state.resuming[static_cast<std::size_t>(i)], 1);
}

int raiseTripped(lua_State* L)
{
    pushTripMessage(L, sandboxOf(L).tripped);
    return lua_error(L);
}

void pushTripMessage(lua_State* L, TripReason reason) { lua_rawgetp(L, LUA_REGISTRYINDEX, messageKey(reason)); }

void charge(lua_State* L, std::uint64_t units)
{
    SandboxState& state = sandboxOf(L);
    if (state.tripped == TripReason::None) {
        state.instructions_used += units;
        if (state.instructions_used <= state.instruction_limit)
            return;
        recordCallerPosition(state, L);
        trip(state, TripReason::Instructions, L);
    }
    raiseTripped(L);
}

} // namespace lumis::lua_detail
