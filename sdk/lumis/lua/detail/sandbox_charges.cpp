// Library functions whose work grows with their arguments, charged to the budget before they run
// (the count hook sees only VM instructions: `table.move({}, 1, 1e12, 1)` is one call). Each
// wrapper computes the work the way Lua's function will, charges it, then calls Lua's own
// function (upvalue 1) on the same stack, so its results and error messages are unchanged.
#include <lumis/lua/detail/sandbox_functions.hpp>
#include <lumis/lua/detail/sandbox_state.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace lumis::lua_detail {
namespace {

using Cost = std::uint64_t (*)(lua_State*);

template <Cost cost> int charged(lua_State* L)
{
    charge(L, cost(L));
    return lua_tocfunction(L, lua_upvalueindex(1))(L);
}

// Elements from `first` to `last` inclusive (0 when empty), without overflow.
std::uint64_t span(lua_Integer first, lua_Integer last)
{
    if (last < first)
        return 0;
    const std::uint64_t count = static_cast<std::uint64_t>(last) - static_cast<std::uint64_t>(first) + 1;
    return count == 0 ? std::numeric_limits<std::uint64_t>::max() : count;
}

bool isTable(lua_State* L, int index) { return lua_type(L, index) == LUA_TTABLE; }

std::uint64_t insertCost(lua_State* L)
{
    if (!isTable(L, 1) || lua_gettop(L) != 3)
        return 1;
    const lua_Integer end = luaL_len(L, 1) + 1; // the length Lua's insert uses (a __len runs metered)
    return 1 + span(luaL_checkinteger(L, 2), end);
}

std::uint64_t removeCost(lua_State* L)
{
    if (!isTable(L, 1))
        return 1;
    const lua_Integer size = luaL_len(L, 1);
    return 1 + span(luaL_optinteger(L, 2, size), size);
}

std::uint64_t moveCost(lua_State* L) { return 1 + span(luaL_checkinteger(L, 2), luaL_checkinteger(L, 3)); }

// i and j of concat(t, sep, i, j) and unpack(t, i, j): `first` is i's argument.
std::uint64_t rangeCost(lua_State* L, int first)
{
    if (!isTable(L, 1))
        return 1;
    const lua_Integer i = luaL_optinteger(L, first, 1);
    const lua_Integer j = lua_isnoneornil(L, first + 1) ? luaL_len(L, 1) : luaL_checkinteger(L, first + 1);
    return 1 + span(i, j);
}

std::uint64_t concatCost(lua_State* L) { return rangeCost(L, 3); }
std::uint64_t unpackCost(lua_State* L) { return rangeCost(L, 2); }

std::uint64_t sortCost(lua_State* L)
{
    if (!isTable(L, 1))
        return 1;
    const lua_Integer n = luaL_len(L, 1);
    if (n <= 1)
        return 1;
    const double comparisons = static_cast<double>(n) * std::ceil(std::log2(static_cast<double>(n)));
    return comparisons >= 1.8e19 ? std::numeric_limits<std::uint64_t>::max() : static_cast<std::uint64_t>(comparisons);
}

std::uint64_t byteCost(lua_State* L)
{
    std::size_t length = 0;
    luaL_checklstring(L, 1, &length);
    const lua_Integer first = luaL_optinteger(L, 2, 1);
    const lua_Integer last = luaL_optinteger(L, 3, first);
    const auto n = static_cast<lua_Integer>(length);
    // Lua clips both ends to the string: the values pushed are at most its length.
    const lua_Integer from = first < 0 ? std::max<lua_Integer>(n + first + 1, 1) : std::max<lua_Integer>(first, 1);
    const lua_Integer to = last < 0 ? n + last + 1 : std::min(last, n);
    return 1 + span(from, to);
}

std::uint64_t repCost(lua_State* L)
{
    std::size_t length = 0, separator = 0;
    luaL_checklstring(L, 1, &length);
    const lua_Integer n = luaL_checkinteger(L, 2);
    luaL_optlstring(L, 3, "", &separator);
    if (n <= 0)
        return 1;
    const double bytes = static_cast<double>(n) * static_cast<double>(length) +
                         static_cast<double>(n - 1) * static_cast<double>(separator);
    const auto limit = static_cast<double>(sandboxOf(L).limits.max_string_bytes);
    if (bytes > limit)
        luaL_error(L, "string.rep: the result would be %f bytes, over the sandbox's limit of %f bytes", bytes, limit);
    return 1 + static_cast<std::uint64_t>(bytes) / 64;
}

std::uint64_t scanCost(lua_State* L)
{
    std::size_t length = 0;
    luaL_checklstring(L, 1, &length);
    return 1 + length / 16;
}

// tonumber scans a string argument (no allocation pays for it).
std::uint64_t toNumberCost(lua_State* L)
{
    std::size_t length = 0;
    if (lua_type(L, 1) == LUA_TSTRING)
        lua_tolstring(L, 1, &length);
    return 1 + length / 64;
}

void replace(lua_State* L, int table, const char* name, lua_CFunction wrapper)
{
    lua_getfield(L, table, name);
    lua_pushcclosure(L, wrapper, 1); // Lua's function becomes the wrapper's upvalue
    lua_setfield(L, table, name);
}

} // namespace

void installChargedFunctions(lua_State* L, int base_table, int string_table, int table_table, int utf8_table)
{
    base_table = lua_absindex(L, base_table);
    string_table = lua_absindex(L, string_table);
    table_table = lua_absindex(L, table_table);
    utf8_table = lua_absindex(L, utf8_table);
    replace(L, string_table, "rep", charged<repCost>);
    replace(L, string_table, "byte", charged<byteCost>);
    replace(L, string_table, "pack", charged<scanCost>); // the format is scanned, arguments or not
    replace(L, string_table, "packsize", charged<scanCost>);
    replace(L, string_table, "unpack", charged<scanCost>);
    replace(L, base_table, "tonumber", charged<toNumberCost>);
    replace(L, table_table, "insert", charged<insertCost>);
    replace(L, table_table, "remove", charged<removeCost>);
    replace(L, table_table, "move", charged<moveCost>);
    replace(L, table_table, "concat", charged<concatCost>);
    replace(L, table_table, "unpack", charged<unpackCost>);
    replace(L, table_table, "sort", charged<sortCost>);
    replace(L, utf8_table, "len", charged<scanCost>);
    replace(L, utf8_table, "codepoint", charged<scanCost>);
    replace(L, utf8_table, "offset", charged<scanCost>);
}

} // namespace lumis::lua_detail
