#include <lumis/core/error.hpp>
#include <lumis/lua/detail/script_declaration.hpp>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

namespace lumis::lua_detail {
namespace {

constexpr const char* kTableHolds = "it holds on_start, on_update, on_lights_changed, on_event, on_reload, on_destroy and properties";

// Host code that throws: the stack goes back to where it was unless the work is kept.
class StackRestore {
public:
    explicit StackRestore(lua_State* L) : L_(L), top_(lua_gettop(L)) {}
    ~StackRestore()
    {
        if (!kept_)
            lua_settop(L_, top_);
    }
    StackRestore(const StackRestore&) = delete;
    StackRestore& operator=(const StackRestore&) = delete;
    void keep() { kept_ = true; }

private:
    lua_State* L_;
    int top_;
    bool kept_ = false;
};

std::string typeOf(lua_State* L, int index) { return luaL_typename(L, index); }

std::string keyText(lua_State* L, int index)
{
    return lua_type(L, index) == LUA_TSTRING ? std::string(lua_tostring(L, index)) : "(a " + typeOf(L, index) + ")";
}

bool isIdentifier(const std::string& name)
{
    if (name.empty() || name.size() > kMaxPropertyNameBytes || std::isdigit(static_cast<unsigned char>(name[0])))
        return false;
    return std::all_of(name.begin(), name.end(),
                       [](char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_'; });
}

std::optional<ScriptCallback> callbackNamed(const std::string& name)
{
    for (int i = 0; i < kScriptCallbackCount; ++i)
        if (name == scriptCallbackName(static_cast<ScriptCallback>(i)))
            return static_cast<ScriptCallback>(i);
    return std::nullopt;
}

double numberField(lua_State* L, int index, const std::string& where, const char* what)
{
    if (lua_type(L, index) != LUA_TNUMBER)
        throw Error(where + ": " + what + " must be a number, not a " + typeOf(L, index));
    const double value = lua_tonumber(L, index);
    if (!std::isfinite(value))
        throw Error(where + ": " + what + " must be finite");
    return value;
}

Colour readColour(lua_State* L, int index, const std::string& where)
{
    if (lua_type(L, index) != LUA_TTABLE)
        throw Error(where + ": a colour's default is a table {r, g, b}, not a " + typeOf(L, index));
    Colour colour;
    static constexpr const char* kFields[] = {"r", "g", "b"};
    for (int i = 0; i < 3; ++i) {
        if (lua_rawgeti(L, index, i + 1) == LUA_TNIL) {
            lua_pop(L, 1);
            lua_pushstring(L, kFields[i]);
            lua_rawget(L, index);
        }
        if (lua_type(L, -1) != LUA_TNUMBER)
            throw Error(where + ": a colour's default is {r, g, b} (or {r =, g =, b =}) with three numbers");
        colour.rgb[i] = lua_tonumber(L, -1);
        lua_pop(L, 1);
    }
    return colour;
}

PropertyType readType(lua_State* L, int declaration, const std::string& where)
{
    lua_pushliteral(L, "type");
    if (lua_rawget(L, declaration) != LUA_TSTRING)
        throw Error(where + " needs a type (\"number\", \"boolean\", \"colour\" or \"node\")");
    const std::string type = lua_tostring(L, -1);
    lua_pop(L, 1);
    for (PropertyType candidate : {PropertyType::Number, PropertyType::Boolean, PropertyType::Colour, PropertyType::Node})
        if (type == propertyTypeName(candidate))
            return candidate;
    throw Error(where + ": unknown type '" + type + "' (\"number\", \"boolean\", \"colour\" or \"node\")");
}

// declaration: the table at `index`, e.g. {type = "number", default = 1, min = 0, max = 2}.
PropertyDeclaration readProperty(lua_State* L, const std::string& name, int index)
{
    const std::string where = "property '" + name + "'";
    if (lua_type(L, index) != LUA_TTABLE)
        throw Error(where + " is declared as a " + typeOf(L, index) + "; declare it as a table {type = …, default = …}");
    PropertyDeclaration property;
    property.name = name;
    property.type = readType(L, index, where);

    lua_pushliteral(L, "default");
    std::optional<int> default_index;
    if (lua_rawget(L, index) != LUA_TNIL)
        default_index = lua_gettop(L);
    lua_pushnil(L);
    while (lua_next(L, index) != 0) {
        const std::string key = keyText(L, -2);
        if (key == "min" || key == "max") {
            if (property.type != PropertyType::Number)
                throw Error(where + ": min and max are for numbers, not a " + propertyTypeName(property.type));
            (key == "min" ? property.min : property.max) = numberField(L, -1, where, key.c_str());
        } else if (key != "type" && key != "default") {
            throw Error(where + ": unknown key '" + key + "' (a declaration has type, default, min and max)");
        }
        lua_pop(L, 1);
    }
    if (property.min && property.max && *property.min > *property.max)
        throw Error(where + ": min is above max");

    switch (property.type) {
    case PropertyType::Number:
        property.default_value = default_index
                                     ? numberField(L, *default_index, where, "default")
                                     : std::clamp(0.0, property.min.value_or(-HUGE_VAL), property.max.value_or(HUGE_VAL));
        break;
    case PropertyType::Boolean:
        if (default_index && lua_type(L, *default_index) != LUA_TBOOLEAN)
            throw Error(where + ": default must be a boolean, not a " + typeOf(L, *default_index));
        property.default_value = default_index && lua_toboolean(L, *default_index) != 0;
        break;
    case PropertyType::Colour:
        property.default_value = default_index ? readColour(L, *default_index, where) : Colour{};
        break;
    case PropertyType::Node:
        if (default_index)
            throw Error(where + ": a node property has no default (the scene sets it)");
        property.default_value = NodeRef{};
        break;
    }
    checkPropertyValue(property, property.default_value);
    return property;
}

std::vector<PropertyDeclaration> readProperties(lua_State* L, int index)
{
    if (lua_type(L, index) != LUA_TTABLE)
        throw Error("properties must be a table of declarations, not a " + typeOf(L, index));
    std::vector<PropertyDeclaration> properties;
    lua_pushnil(L);
    while (lua_next(L, index) != 0) {
        if (lua_type(L, -2) != LUA_TSTRING || !isIdentifier(lua_tostring(L, -2)))
            throw Error("property names are identifiers of at most " + std::to_string(kMaxPropertyNameBytes) +
                        " characters: " + keyText(L, -2) + " is not");
        if (properties.size() >= static_cast<std::size_t>(kMaxSceneDocumentProperties))
            throw Error("a script declares at most " + std::to_string(kMaxSceneDocumentProperties) + " properties");
        const int value = lua_gettop(L);
        properties.push_back(readProperty(L, lua_tostring(L, -2), value));
        lua_settop(L, value - 1); // the key stays for lua_next
    }
    std::sort(properties.begin(), properties.end(),
              [](const PropertyDeclaration& a, const PropertyDeclaration& b) { return a.name < b.name; });
    return properties;
}

} // namespace

ScriptDeclaration readScriptDeclaration(lua_State* L, int index)
{
    index = lua_absindex(L, index);
    if (lua_type(L, index) != LUA_TTABLE)
        throw Error("the script must return a table of callbacks (" + std::string(kTableHolds) + "), not a " +
                    typeOf(L, index));
    StackRestore restore(L);
    ScriptDeclaration declaration;
    lua_createtable(L, kScriptCallbackCount, 0);
    const int callbacks = lua_gettop(L);
    lua_pushnil(L);
    while (lua_next(L, index) != 0) {
        if (lua_type(L, -2) != LUA_TSTRING)
            throw Error("the script's table has a key that is " + keyText(L, -2) + "; " + kTableHolds);
        const std::string key = lua_tostring(L, -2);
        if (key == "properties") {
            declaration.properties = readProperties(L, lua_gettop(L));
        } else if (const auto callback = callbackNamed(key)) {
            if (lua_type(L, -1) != LUA_TFUNCTION)
                throw Error(key + " must be a function, not a " + typeOf(L, -1));
            lua_pushvalue(L, -1);
            lua_rawseti(L, callbacks, 1 + static_cast<int>(*callback));
            declaration.callbacks[static_cast<std::size_t>(*callback)] = true;
        } else {
            throw Error("unknown key '" + key + "' in the script's table (" + kTableHolds + ")");
        }
        lua_pop(L, 1);
    }
    restore.keep(); // the callbacks table stays pushed
    return declaration;
}

void pushPropertyValue(lua_State* L, const PropertyValue& value)
{
    if (const double* number = std::get_if<double>(&value)) {
        lua_pushnumber(L, *number);
    } else if (const bool* flag = std::get_if<bool>(&value)) {
        lua_pushboolean(L, *flag ? 1 : 0);
    } else if (const Colour* colour = std::get_if<Colour>(&value)) {
        lua_createtable(L, 0, 3);
        static constexpr const char* kFields[] = {"r", "g", "b"};
        for (int i = 0; i < 3; ++i) {
            lua_pushnumber(L, colour->rgb[i]);
            lua_setfield(L, -2, kFields[i]);
        }
    } else {
        const NodeId id = std::get<NodeRef>(value).id;
        if (id == kNoNode)
            lua_pushnil(L);
        else
            lua_pushinteger(L, static_cast<lua_Integer>(id));
    }
}

} // namespace lumis::lua_detail
