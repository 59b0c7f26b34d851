#pragma once
// The sandbox's replacements of Lua library functions (used by sandbox_library.cpp).
#include <lua.hpp>

namespace lumis::lua_detail {

// coroutine.create / wrap charge a hook interval (a fresh thread's count is unmetered until its
// first hook) and install the budget hook in the new thread; resume / wrap's function record the
// running thread so a trip reaches it; every one refuses to run once the callback has tripped.
int sandboxCoroutineCreate(lua_State* L);
int sandboxCoroutineResume(lua_State* L);
int sandboxCoroutineWrap(lua_State* L);
int sandboxCoroutineClose(lua_State* L); // upvalue 1: Lua's coroutine.close

// Replaces, in the library tables at the given indices, each function whose work grows with its
// arguments by one that charges that work to the budget first and then runs Lua's own:
// string.rep (also capped), string.byte/pack/packsize/unpack, table.concat/insert/remove/move/
// unpack/sort, utf8.len/codepoint/offset, and tonumber in the base functions.
void installChargedFunctions(lua_State* L, int base_table, int string_table, int table_table, int utf8_table);

} // namespace lumis::lua_detail
