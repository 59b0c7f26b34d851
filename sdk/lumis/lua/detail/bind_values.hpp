#pragma once
// How the bindings hand vectors and colours to scripts and read them back (docs/scripting.md):
// a vector is a table {x=, y=, z=}, a colour {r=, g=, b=}; an argument may be such a table, an
// array {a, b, c} or three numbers.
#include <lumis/lua/lua_call.hpp>

#include <glm/vec3.hpp>

#include <cstdint>
#include <string>
#include <string_view>

namespace lumis::lua_detail {

// t[key] = value for the table on top of the stack.
void field(LuaCall& call, std::string_view key, double value);
void field(LuaCall& call, std::string_view key, bool value);
void field(LuaCall& call, std::string_view key, const char* value);
void field(LuaCall& call, std::string_view key, const std::string& value);
void integerField(LuaCall& call, std::string_view key, std::int64_t value);

void pushVector(LuaCall& call, const glm::dvec3& v);
void pushColour(LuaCall& call, const glm::dvec3& rgb);

// The vector at `index`: a table (x/y/z or r/g/b fields, or an array of three) or three numbers
// from `index` on. Throws lumis::Error naming the argument ("bad argument #2 to 'node:set_position'
// (a vector {x, y, z} or three numbers expected)"), and for a non-finite component.
glm::dvec3 readVector(const LuaCall& call, int index);

// "node 5 'lamp'", for messages.
std::string describeNode(std::uint64_t id, const std::string& name);

} // namespace lumis::lua_detail
