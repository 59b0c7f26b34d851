#pragma once
// string.find, string.match, string.gmatch and string.gsub with a metered matcher: Lua 5.4.4's
// own matcher (lstrlib.c, MIT licence) with every step charged to the callback's budget — each
// call of the recursive matcher, each character a repetition item scans, each character of a
// plain find per 64 — so a backtracking pattern (".-.-.-.-b" over 100 000 characters) ends
// with the budget error instead of running for hours. The pattern language is unchanged.
#include <lua.hpp>

namespace lumis::lua_detail {

int boundedFind(lua_State* L);
int boundedMatch(lua_State* L);
int boundedGmatch(lua_State* L);
int boundedGsub(lua_State* L);

} // namespace lumis::lua_detail
