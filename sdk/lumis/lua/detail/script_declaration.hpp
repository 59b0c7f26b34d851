#pragma once
// The table a script returns: its callbacks and its property declarations
// (lumis/lua/script_properties.hpp), read with raw access only (no metamethod of the script's
// runs), in host mode.
#include <lumis/lua/lua_runtime.hpp>
#include <lumis/lua/script_properties.hpp>

#include <lua.hpp>

#include <array>
#include <vector>

namespace lumis::lua_detail {

inline constexpr std::size_t kMaxPropertyNameBytes = 64;

struct ScriptDeclaration {
    std::array<bool, kScriptCallbackCount> callbacks{}; // by ScriptCallback
    std::vector<PropertyDeclaration> properties;        // sorted by name
};

// Reads the table at `index`. On success pushes the callbacks table ([1 + ScriptCallback] = the
// function) and returns the declaration; otherwise throws lumis::Error naming what is wrong (and
// leaves the stack as it found it).
ScriptDeclaration readScriptDeclaration(lua_State* L, int index);

// Pushes a property's value as the script sees it: a number, a boolean, a colour as {r=, g=, b=},
// a node as its id (nil for none).
void pushPropertyValue(lua_State* L, const PropertyValue& value);

} // namespace lumis::lua_detail
