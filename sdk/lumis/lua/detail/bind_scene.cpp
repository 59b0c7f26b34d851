#include <lumis/lua/detail/bind_scene.hpp>

#include <lumis/core/error.hpp>

#include <lua.hpp>

#include <string>

namespace lumis::lua_detail {
namespace {

// The script's file and line that called the binding (level 1: its caller).
void callerPosition(const LuaCall& call, std::string& file, int& line)
{
    lua_State* L = call.state();
    lua_Debug ar;
    if (lua_getstack(L, 1, &ar) && lua_getinfo(L, "Sl", &ar)) {
        file = ar.source && ar.source[0] == '@' ? ar.source + 1 : ar.short_src;
        line = ar.currentline;
    }
}

// The arguments as text, separated by spaces. No __tostring runs: a binding must not call back
// into script code outside the callback's budget.
std::string messageOf(const LuaCall& call)
{
    lua_State* L = call.state();
    std::string text;
    for (int k = 1; k <= call.argumentCount(); ++k) {
        if (k > 1)
            text += ' ';
        switch (lua_type(L, k)) {
        case LUA_TSTRING:
        case LUA_TNUMBER: {
            std::size_t length = 0;
            const char* s = lua_tolstring(L, k, &length); // a number converts in place: a copy of it is at k
            text.append(s, length);
            break;
        }
        case LUA_TBOOLEAN: text += lua_toboolean(L, k) ? "true" : "false"; break;
        case LUA_TNIL:
        case LUA_TNONE: text += "nil"; break;
        default: text += luaL_typename(L, k); break;
        }
    }
    return text;
}

LuaFunction logFunction(BindingContext* c, const char* name, BindLogLevel level)
{
    return {name, [c, level](LuaCall& call) {
                std::string file;
                int line = 0;
                callerPosition(call, file, line);
                if (c->log)
                    c->log(level, file, line, messageOf(call));
            }};
}

} // namespace

void registerTimeAndLogBindings(LuaRuntime& runtime, BindingContext& context)
{
    BindingContext* c = &context;
    runtime.registerLibrary("time", {
                                        {"now", [c](LuaCall& call) { call.pushNumber(c->time_s); }},
                                        {"dt", [c](LuaCall& call) { call.pushNumber(c->dt_s); }},
                                        {"frame", [c](LuaCall& call) { call.pushInteger(c->frame); }},
                                    });
    runtime.registerLibrary("log", {logFunction(c, "info", BindLogLevel::Info), logFunction(c, "warn", BindLogLevel::Warning),
                                    logFunction(c, "error", BindLogLevel::Error)});
}

void registerSceneBindings(LuaRuntime& runtime, BindingContext& context, HandleTypes& types)
{
    registerNodeBindings(runtime, context, types);
    registerEstimateBindings(runtime, context, types);
    registerPlaneBindings(runtime, context);
    registerTimeAndLogBindings(runtime, context);
}

} // namespace lumis::lua_detail
