// Coroutines under the budget. Follows lcorolib.c (Lua 5.4.4, MIT licence); no C++ object lives
// in these frames (Lua errors longjmp through them).
#include <lumis/lua/detail/sandbox_functions.hpp>
#include <lumis/lua/detail/sandbox_state.hpp>

namespace lumis::lua_detail {
namespace {

// Resumes `co` with `narg` values from L; the number of results, or -1 with the error on L.
int resumeMetered(lua_State* L, lua_State* co, int narg)
{
    SandboxState& state = sandboxOf(L);
    if (state.tripped != TripReason::None)
        raiseTripped(L);
    if (state.resume_depth >= kMaxResumeDepth) {
        lua_pushliteral(L, "coroutines nested too deeply");
        return -1;
    }
    if (lua_checkstack(co, narg) == 0) {
        lua_pushliteral(L, "too many arguments to resume");
        return -1;
    }
    lua_xmove(L, co, narg);
    // lua_resume is protected: nothing longjmps between the push and the pop of the record.
    state.resuming[static_cast<std::size_t>(state.resume_depth++)] = co;
    int nres = 0;
    const int status = lua_resume(co, L, narg, &nres);
    --state.resume_depth;
    if (status == LUA_OK || status == LUA_YIELD) {
        if (lua_checkstack(L, nres + 1) == 0) {
            lua_pop(co, nres);
            lua_pushliteral(L, "too many results to resume");
            return -1;
        }
        lua_xmove(co, L, nres);
        return nres;
    }
    lua_xmove(co, L, 1); // the error
    return -1;
}

int wrappedResume(lua_State* L)
{
    lua_State* co = lua_tothread(L, lua_upvalueindex(1));
    const int r = resumeMetered(L, co, lua_gettop(L));
    if (r >= 0)
        return r;
    int status = lua_status(co);
    if (status != LUA_OK && status != LUA_YIELD) { // an error in the coroutine: close its tbc variables
        status = lua_resetthread(co);
        lua_xmove(co, L, 1);
    }
    if (status != LUA_ERRMEM && lua_type(L, -1) == LUA_TSTRING) { // add where the wrap was called
        luaL_where(L, 1);
        lua_insert(L, -2);
        lua_concat(L, 2);
    }
    return lua_error(L);
}

} // namespace

int sandboxCoroutineCreate(lua_State* L)
{
    luaL_checktype(L, 1, LUA_TFUNCTION);
    SandboxState& state = sandboxOf(L);
    // A new thread runs up to one hook interval before its first hook: paid now.
    charge(L, static_cast<std::uint64_t>(state.limits.hook_interval));
    lua_State* co = lua_newthread(L);
    installBudgetHook(co, state.limits.hook_interval);
    lua_pushvalue(L, 1);
    lua_xmove(L, co, 1);
    return 1;
}

int sandboxCoroutineResume(lua_State* L)
{
    lua_State* co = lua_tothread(L, 1);
    luaL_argexpected(L, co != nullptr, 1, "thread");
    const int r = resumeMetered(L, co, lua_gettop(L) - 1);
    if (r < 0) {
        lua_pushboolean(L, 0);
        lua_insert(L, -2);
        return 2; // false + the error
    }
    lua_pushboolean(L, 1);
    lua_insert(L, -(r + 1));
    return r + 1;
}

int sandboxCoroutineWrap(lua_State* L)
{
    sandboxCoroutineCreate(L);
    lua_pushcclosure(L, wrappedResume, 1);
    return 1;
}

int sandboxCoroutineClose(lua_State* L)
{
    if (sandboxOf(L).tripped != TripReason::None)
        raiseTripped(L);
    return lua_tocfunction(L, lua_upvalueindex(1))(L);
}

} // namespace lumis::lua_detail
