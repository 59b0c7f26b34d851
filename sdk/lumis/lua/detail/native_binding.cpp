#include <lumis/lua/detail/native_binding.hpp>
#include <lumis/lua/detail/sandbox_state.hpp>

#include <cstring>
#include <exception>
#include <new>
#include <utility>

namespace lumis::lua_detail {
namespace {

char binding_metatable_key; // metatable of the userdata holding a Binding
char handle_metatables_key; // HandleType::index + 1 → the type's metatable

struct Binding {
    std::string name;
    NativeFunction body;
};

struct HandleBlock {
    std::uint64_t id;
};

int destroyBinding(lua_State* L)
{
    static_cast<Binding*>(lua_touserdata(L, 1))->~Binding();
    return 0;
}

// Lifts the memory cap while a binding runs (its pushes cannot raise) and restores it.
class HostMode {
public:
    explicit HostMode(SandboxState& state) : state_(state), was_enforcing_(state.enforcing) { state.enforcing = false; }
    ~HostMode() { state_.enforcing = was_enforcing_; }
    HostMode(const HostMode&) = delete;
    HostMode& operator=(const HostMode&) = delete;

private:
    SandboxState& state_;
    bool was_enforcing_;
};

constexpr std::size_t kMessageCapacity = 512;

void copyMessage(char (&message)[kMessageCapacity], const char* text)
{
    std::strncpy(message, text, kMessageCapacity - 1);
    message[kMessageCapacity - 1] = '\0';
}

// The one C function behind every binding: the C++ work happens in the inner scope; the Lua
// error, if any, is raised after it has closed.
int invokeBinding(lua_State* L)
{
    char message[kMessageCapacity];
    bool failed = false;
    int results = 0;
    {
        auto& binding = *static_cast<Binding*>(lua_touserdata(L, lua_upvalueindex(1)));
        HostMode host(sandboxOf(L));
        try {
            LuaCall call(L, binding.name);
            binding.body(call);
            results = call.resultCount();
        } catch (const std::exception& error) {
            copyMessage(message, error.what());
            failed = true;
        } catch (...) {
            copyMessage(message, "an unknown C++ exception");
            failed = true;
        }
    }
    if (failed)
        return luaL_error(L, "%s", message);
    return results;
}

int handleToString(lua_State* L)
{
    const auto* block = static_cast<const HandleBlock*>(lua_touserdata(L, 1));
    lua_getmetatable(L, 1);
    lua_getfield(L, -1, "__name");
    lua_pushfstring(L, "%s #%I", lua_tostring(L, -1), static_cast<lua_Integer>(block->id));
    return 1;
}

int handleEquals(lua_State* L)
{
    bool equal = false;
    if (lua_type(L, 1) == LUA_TUSERDATA && lua_type(L, 2) == LUA_TUSERDATA && lua_getmetatable(L, 1) != 0 &&
        lua_getmetatable(L, 2) != 0) {
        equal = lua_rawequal(L, -1, -2) != 0 && static_cast<const HandleBlock*>(lua_touserdata(L, 1))->id ==
                                                    static_cast<const HandleBlock*>(lua_touserdata(L, 2))->id;
    }
    lua_pushboolean(L, equal ? 1 : 0);
    return 1;
}

} // namespace

void prepareBindings(lua_State* L)
{
    lua_createtable(L, 0, 2);
    lua_pushcfunction(L, destroyBinding);
    lua_setfield(L, -2, "__gc");
    lua_pushboolean(L, 0);
    lua_setfield(L, -2, "__metatable");
    lua_rawsetp(L, LUA_REGISTRYINDEX, &binding_metatable_key);
    lua_newtable(L);
    lua_rawsetp(L, LUA_REGISTRYINDEX, &handle_metatables_key);
}

void pushNativeFunction(lua_State* L, std::string name, NativeFunction body)
{
    void* memory = lua_newuserdatauv(L, sizeof(Binding), 0);
    new (memory) Binding{std::move(name), std::move(body)};
    lua_rawgetp(L, LUA_REGISTRYINDEX, &binding_metatable_key);
    lua_setmetatable(L, -2);
    lua_pushcclosure(L, invokeBinding, 1);
}

HandleType registerHandleType(lua_State* L, const std::string& name, std::vector<LuaFunction> methods)
{
    SandboxState& state = sandboxOf(L);
    const HandleType type{static_cast<int>(state.handle_types.size())};
    state.handle_types.push_back(name);

    lua_createtable(L, 0, 5);
    lua_pushstring(L, name.c_str());
    lua_setfield(L, -2, "__name");
    lua_createtable(L, 0, static_cast<int>(methods.size()));
    for (LuaFunction& method : methods) {
        pushNativeFunction(L, name + ":" + method.name, std::move(method.body));
        lua_setfield(L, -2, method.name.c_str());
    }
    lua_setfield(L, -2, "__index");
    lua_pushcfunction(L, handleToString);
    lua_setfield(L, -2, "__tostring");
    lua_pushcfunction(L, handleEquals);
    lua_setfield(L, -2, "__eq");
    lua_pushboolean(L, 0); // shared by every script: nobody may change it
    lua_setfield(L, -2, "__metatable");
    lua_rawgetp(L, LUA_REGISTRYINDEX, &handle_metatables_key);
    lua_insert(L, -2);
    lua_rawseti(L, -2, type.index + 1);
    lua_pop(L, 1);
    return type;
}

namespace {

void pushHandleMetatable(lua_State* L, HandleType type)
{
    lua_rawgetp(L, LUA_REGISTRYINDEX, &handle_metatables_key);
    lua_rawgeti(L, -1, type.index + 1);
    lua_remove(L, -2);
}

} // namespace

// LuaCall's handle operations live here, beside the metatables they use.

std::uint64_t* handleBlock(lua_State* L, int index, HandleType type)
{
    void* block = lua_touserdata(L, index);
    if (block == nullptr || lua_type(L, index) != LUA_TUSERDATA || lua_getmetatable(L, index) == 0)
        return nullptr;
    pushHandleMetatable(L, type);
    const bool match = lua_rawequal(L, -1, -2) != 0;
    lua_pop(L, 2);
    return match ? &static_cast<HandleBlock*>(block)->id : nullptr;
}

void pushHandle(lua_State* L, HandleType type, std::uint64_t id)
{
    static_cast<HandleBlock*>(lua_newuserdatauv(L, sizeof(HandleBlock), 0))->id = id;
    pushHandleMetatable(L, type);
    lua_setmetatable(L, -2);
}

} // namespace lumis::lua_detail
