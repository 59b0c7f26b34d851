#include <lumis/lua/detail/bind_values.hpp>

#include <lumis/core/error.hpp>

#include <cmath>
#include <optional>

namespace lumis::lua_detail {

void field(LuaCall& call, std::string_view key, double value)
{
    call.pushNumber(value);
    call.setField(key);
}

void field(LuaCall& call, std::string_view key, bool value)
{
    call.pushBoolean(value);
    call.setField(key);
}

void field(LuaCall& call, std::string_view key, const char* value)
{
    call.pushString(value);
    call.setField(key);
}

void field(LuaCall& call, std::string_view key, const std::string& value)
{
    call.pushString(value);
    call.setField(key);
}

void integerField(LuaCall& call, std::string_view key, std::int64_t value)
{
    call.pushInteger(value);
    call.setField(key);
}

void pushVector(LuaCall& call, const glm::dvec3& v)
{
    call.pushTable(0, 3);
    field(call, "x", v.x);
    field(call, "y", v.y);
    field(call, "z", v.z);
}

void pushColour(LuaCall& call, const glm::dvec3& rgb)
{
    call.pushTable(0, 3);
    field(call, "r", rgb.r);
    field(call, "g", rgb.g);
    field(call, "b", rgb.b);
}

namespace {

// x/y/z, then r/g/b, then [1]/[2]/[3]: the first complete set.
std::optional<glm::dvec3> vectorFromTable(const LuaCall& call, int index)
{
    for (const char* names : {"xyz", "rgb"}) {
        const auto a = call.numberField(index, std::string_view(names, 1));
        const auto b = call.numberField(index, std::string_view(names + 1, 1));
        const auto c = call.numberField(index, std::string_view(names + 2, 1));
        if (a && b && c)
            return glm::dvec3(*a, *b, *c);
    }
    const auto a = call.numberAt(index, 1), b = call.numberAt(index, 2), c = call.numberAt(index, 3);
    if (a && b && c)
        return glm::dvec3(*a, *b, *c);
    return std::nullopt;
}

} // namespace

glm::dvec3 readVector(const LuaCall& call, int index)
{
    std::optional<glm::dvec3> v;
    if (call.isTable(index))
        v = vectorFromTable(call, index);
    else if (call.isNumber(index) && call.isNumber(index + 1) && call.isNumber(index + 2))
        v = glm::dvec3(call.number(index), call.number(index + 1), call.number(index + 2));
    if (!v)
        call.argumentError(index, "a vector {x, y, z}, an array of three numbers or three numbers expected");
    if (!std::isfinite(v->x) || !std::isfinite(v->y) || !std::isfinite(v->z))
        call.argumentError(index, "a vector of finite numbers expected");
    return *v;
}

std::string describeNode(std::uint64_t id, const std::string& name)
{
    std::string text = "node " + std::to_string(id);
    if (!name.empty())
        text += " '" + name.substr(0, 80) + "'";
    return text;
}

} // namespace lumis::lua_detail
