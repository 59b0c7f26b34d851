#pragma once
// The libraries a sandboxed script sees (docs/scripting.md, "Sandbox"): the whitelisted base
// functions, string, table, math, utf8, coroutine and os.clock/os.time, with every function that
// could escape the budget replaced or charged, and each script's own _ENV built from them.
#include <lua.hpp>

namespace lumis::lua_detail {

// Opens Lua's libraries and builds the sandbox's master copies in the registry. Once, in host
// mode, right after the state is made.
void openSandboxLibraries(lua_State* L);

// Pops a table (or a function, for a global) and offers it to every environment made from now on
// under `name` (bindings registered by the host).
void addHostLibrary(lua_State* L, const char* name);
void addHostGlobal(lua_State* L, const char* name);

// Pushes a fresh _ENV for one script: its own copies of the libraries (one script changing
// string.format changes nobody else's), _G naming itself, a locked metatable that reports a
// removed name (io, require, load, …) with a clear error.
void pushScriptEnvironment(lua_State* L);

} // namespace lumis::lua_detail
