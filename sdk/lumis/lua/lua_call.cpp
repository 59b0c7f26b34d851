// LuaCall: only Lua API calls that cannot raise a Lua error (it runs inside a binding, in C++).
#include <lumis/core/error.hpp>
#include <lumis/lua/detail/native_binding.hpp>
#include <lumis/lua/detail/sandbox_state.hpp>
#include <lumis/lua/lua_call.hpp>

#include <lua.hpp>

#include <cmath>
#include <string>

namespace lumis {

LuaCall::LuaCall(lua_State* state, const std::string& function_name)
    : state_(state), name_(function_name), arguments_(lua_gettop(state))
{
}

LuaRuntime& LuaCall::runtime() const { return *lua_detail::sandboxOf(state_).runtime; }

void LuaCall::argumentError(int index, std::string_view what) const
{
    throw Error("bad argument #" + std::to_string(index) + " to '" + name_ + "' (" + std::string(what) + ")");
}

void LuaCall::checkArgument(int index, int expected_type, const char* expected) const
{
    const int actual = index <= arguments_ ? lua_type(state_, index) : LUA_TNONE;
    if (actual != expected_type)
        argumentError(index, std::string(expected) + " expected, got " +
                                 (actual == LUA_TNONE ? "no value" : lua_typename(state_, actual)));
}

bool LuaCall::isNil(int index) const { return index > arguments_ || lua_isnil(state_, index); }
bool LuaCall::isNumber(int index) const { return index <= arguments_ && lua_type(state_, index) == LUA_TNUMBER; }
bool LuaCall::isString(int index) const { return index <= arguments_ && lua_type(state_, index) == LUA_TSTRING; }
bool LuaCall::isTable(int index) const { return index <= arguments_ && lua_istable(state_, index); }

double LuaCall::number(int index) const
{
    checkArgument(index, LUA_TNUMBER, "number");
    return lua_tonumber(state_, index);
}

std::int64_t LuaCall::integer(int index) const
{
    checkArgument(index, LUA_TNUMBER, "integer");
    int exact = 0;
    const lua_Integer value = lua_tointegerx(state_, index, &exact);
    if (exact == 0)
        argumentError(index, "number has no integer representation");
    return value;
}

bool LuaCall::boolean(int index) const
{
    checkArgument(index, LUA_TBOOLEAN, "boolean");
    return lua_toboolean(state_, index) != 0;
}

std::string_view LuaCall::string(int index) const
{
    checkArgument(index, LUA_TSTRING, "string");
    std::size_t length = 0;
    const char* text = lua_tolstring(state_, index, &length);
    return {text, length};
}

std::optional<double> LuaCall::optionalNumber(int index) const
{
    if (isNil(index))
        return std::nullopt;
    return number(index);
}

bool LuaCall::isHandle(int index, HandleType type) const
{
    return index <= arguments_ && lua_detail::handleBlock(state_, index, type) != nullptr;
}

std::uint64_t LuaCall::handle(int index, HandleType type) const
{
    const std::uint64_t* id = index <= arguments_ ? lua_detail::handleBlock(state_, index, type) : nullptr;
    if (id == nullptr) {
        const auto& types = lua_detail::sandboxOf(state_).handle_types;
        const std::string expected = type.index >= 0 && type.index < static_cast<int>(types.size())
                                         ? types[static_cast<std::size_t>(type.index)]
                                         : std::string("handle");
        const int actual = index <= arguments_ ? lua_type(state_, index) : LUA_TNONE;
        std::string got = actual == LUA_TNONE ? "no value" : luaL_typename(state_, index);
        if (actual == LUA_TUSERDATA) // another handle type: its name, not "userdata"
            for (std::size_t k = 0; k < types.size(); ++k)
                if (lua_detail::handleBlock(state_, index, HandleType{static_cast<int>(k)}) != nullptr)
                    got = "a " + types[k];
        argumentError(index, expected + " expected, got " + got);
    }
    return *id;
}

std::optional<double> LuaCall::numberField(int index, std::string_view key) const
{
    checkArgument(index, LUA_TTABLE, "table");
    reserve(1);
    lua_pushlstring(state_, key.data(), key.size());
    std::optional<double> value;
    if (lua_rawget(state_, index) == LUA_TNUMBER)
        value = lua_tonumber(state_, -1);
    lua_pop(state_, 1);
    return value;
}

std::optional<double> LuaCall::numberAt(int index, std::int64_t position) const
{
    checkArgument(index, LUA_TTABLE, "table");
    reserve(1);
    std::optional<double> value;
    if (lua_rawgeti(state_, index, position) == LUA_TNUMBER)
        value = lua_tonumber(state_, -1);
    lua_pop(state_, 1);
    return value;
}

std::size_t LuaCall::length(int index) const
{
    checkArgument(index, LUA_TTABLE, "table");
    return static_cast<std::size_t>(lua_rawlen(state_, index));
}

void LuaCall::reserve(int slots) const
{
    if (lua_checkstack(state_, slots) == 0)
        throw Error("'" + name_ + "': too many values for the Lua stack");
}

void LuaCall::pushNil()
{
    reserve(1);
    lua_pushnil(state_);
}

void LuaCall::pushBoolean(bool value)
{
    reserve(1);
    lua_pushboolean(state_, value ? 1 : 0);
}

void LuaCall::pushNumber(double value)
{
    reserve(1);
    lua_pushnumber(state_, value);
}

void LuaCall::pushInteger(std::int64_t value)
{
    reserve(1);
    lua_pushinteger(state_, value);
}

void LuaCall::pushString(std::string_view value)
{
    reserve(1);
    lua_pushlstring(state_, value.data(), value.size());
}

void LuaCall::pushHandle(HandleType type, std::uint64_t id)
{
    if (type.index < 0 || type.index >= static_cast<int>(lua_detail::sandboxOf(state_).handle_types.size()))
        throw Error("'" + name_ + "': pushHandle with a handle type this runtime did not register");
    reserve(2);
    lua_detail::pushHandle(state_, type, id);
}

void LuaCall::pushTable(int array_size, int field_count)
{
    reserve(1);
    lua_createtable(state_, array_size, field_count);
}

void LuaCall::setField(std::string_view key)
{
    if (lua_gettop(state_) < arguments_ + 2 || !lua_istable(state_, -2))
        throw Error("'" + name_ + "': setField needs a table and a value pushed");
    reserve(1);
    lua_pushlstring(state_, key.data(), key.size());
    lua_insert(state_, -2);
    lua_rawset(state_, -3);
}

void LuaCall::setIndex(std::int64_t position)
{
    if (lua_gettop(state_) < arguments_ + 2 || !lua_istable(state_, -2))
        throw Error("'" + name_ + "': setIndex needs a table and a value pushed");
    lua_rawseti(state_, -2, position);
}

int LuaCall::resultCount() const { return lua_gettop(state_) - arguments_; }

} // namespace lumis
