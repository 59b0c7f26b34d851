#pragma once
// C++ functions as Lua functions, and handle types (lumis/lua/lua_call.hpp). For lumis' own
// bindings, which may also use LuaCall::state() with the Lua C API under the rule below.
//
// The rule: a C function Lua calls keeps its C++ objects in an inner scope, catches every C++
// exception there, and raises the Lua error (a longjmp) only after that scope has closed. Inside
// a binding only API calls that cannot raise are made (no metamethods, no calls into Lua, stack
// space checked with lua_checkstack); the memory cap is lifted while it runs, so an allocation
// cannot raise either (the next script allocation past the cap fails instead).
#include <lumis/lua/lua_call.hpp>

#include <lua.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace lumis::lua_detail {

// Once per state, in host mode: the metatables the bindings' closures and the handles use.
void prepareBindings(lua_State* L);

// Pushes a Lua function that runs `body`; `name` is how errors name it ("nodes.find").
void pushNativeFunction(lua_State* L, std::string name, NativeFunction body);

// Registers a handle type: a locked metatable whose __index holds `methods` (called as
// handle:method(), named "<type>:<method>" in errors), with __tostring and __eq by id.
HandleType registerHandleType(lua_State* L, const std::string& name, std::vector<LuaFunction> methods);

// For LuaCall: the id slot of the handle of `type` at `index` (nullptr when it is not one), and a
// new handle pushed. Neither raises.
std::uint64_t* handleBlock(lua_State* L, int index, HandleType type);
void pushHandle(lua_State* L, HandleType type, std::uint64_t id);

} // namespace lumis::lua_detail
