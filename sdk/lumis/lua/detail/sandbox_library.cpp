#include <lumis/lua/detail/bounded_pattern.hpp>
#include <lumis/lua/detail/sandbox_functions.hpp>
#include <lumis/lua/detail/sandbox_library.hpp>
#include <lumis/lua/detail/sandbox_state.hpp>

#include <cstring>

// Everything here runs in host mode (openSandboxLibraries, pushScriptEnvironment) or is a C
// function Lua calls; no C++ object with a destructor lives in these frames.
namespace lumis::lua_detail {
namespace {

// Registry keys (their addresses).
char base_key;              // the base functions every _ENV gets, by name
char libraries_key;         // library name → master table (copied into every _ENV)
char absent_metatables_key; // library name → the metatable of its copies (names it lacks on purpose)
char environment_metatable_key;

// Base functions kept as Lua has them (each is bounded or runs metered Lua code).
constexpr const char* kKeptBase[] = {"assert",   "error",    "getmetatable", "ipairs",  "next",   "pairs",
                                     "pcall",    "rawequal", "rawget",       "rawlen",  "rawset", "select",
                                     "tonumber", "tostring", "type",         "_VERSION"};

// What a script reading one of these names gets told (instead of a bare nil).
struct Removed {
    const char* name;
    const char* why;
};
constexpr Removed kRemovedGlobals[] = {
    {"load", "scripts cannot compile code at run time"},
    {"loadstring", "scripts cannot compile code at run time"},
    {"loadfile", "scripts cannot read files"},
    {"dofile", "scripts cannot read files"},
    {"require", "scripts cannot load modules (each script is one file)"},
    {"package", "scripts cannot load modules (each script is one file)"},
    {"io", "scripts cannot read or write files"},
    {"debug", "the debug library would let a script leave the sandbox"},
    {"warn", "use print (it goes to the scene's log)"},
    {"setfenv", "it is Lua 5.1 (use _ENV)"},
    {"getfenv", "it is Lua 5.1 (use _ENV)"},
    {"newproxy", "scripts cannot make userdata"},
    {"unpack", "it is Lua 5.1 (use table.unpack)"},
};
constexpr Removed kRemovedOs[] = {
    {"execute", "the sandbox's os has clock and time only"},   {"exit", "the sandbox's os has clock and time only"},
    {"getenv", "the sandbox's os has clock and time only"},    {"remove", "the sandbox's os has clock and time only"},
    {"rename", "the sandbox's os has clock and time only"},    {"tmpname", "the sandbox's os has clock and time only"},
    {"setlocale", "the sandbox's os has clock and time only"}, {"date", "the sandbox's os has clock and time only"},
    {"difftime", "the sandbox's os has clock and time only"},
};
constexpr Removed kRemovedString[] = {{"dump", "binary chunks are refused"}};

const char* whyRemoved(const Removed* list, std::size_t count, const char* name)
{
    for (std::size_t i = 0; i < count; ++i)
        if (std::strcmp(list[i].name, name) == 0)
            return list[i].why;
    return nullptr;
}

// __index of an _ENV (upvalue 1: nil) or a library copy (upvalue 1: the library's name).
int reportRemoved(lua_State* L)
{
    if (lua_type(L, 2) != LUA_TSTRING)
        return 0;
    const char* key = lua_tostring(L, 2);
    const char* library = lua_tostring(L, lua_upvalueindex(1));
    const char* why = nullptr;
    if (library == nullptr)
        why = whyRemoved(kRemovedGlobals, std::size(kRemovedGlobals), key);
    else if (std::strcmp(library, "os") == 0)
        why = whyRemoved(kRemovedOs, std::size(kRemovedOs), key);
    else if (std::strcmp(library, "string") == 0)
        why = whyRemoved(kRemovedString, std::size(kRemovedString), key);
    if (why == nullptr)
        return 0;
    if (library == nullptr)
        return luaL_error(L, "'%s' is not available to lumis scripts: %s", key, why);
    return luaL_error(L, "'%s.%s' is not available to lumis scripts: %s", library, key, why);
}

// setmetatable, refusing what would escape: a metatable with __gc (finalizers run with the hook
// off, outside any callback) and a new metatable for a script's _ENV. Upvalue 1: Lua's own.
int sandboxSetmetatable(lua_State* L)
{
    luaL_checktype(L, 1, LUA_TTABLE);
    const int type = lua_type(L, 2);
    luaL_argexpected(L, type == LUA_TNIL || type == LUA_TTABLE, 2, "nil or table");
    if (lua_getmetatable(L, 1) != 0) {
        lua_rawgetp(L, LUA_REGISTRYINDEX, &environment_metatable_key);
        const bool environment = lua_rawequal(L, -1, -2) != 0;
        lua_pop(L, 2);
        if (environment)
            return luaL_error(L, "setmetatable: a script's environment (_ENV, _G) keeps the sandbox's metatable");
    }
    if (type == LUA_TTABLE) {
        lua_pushliteral(L, "__gc");
        // Any value counts: Lua marks the object for finalization when the field exists at all.
        const bool finalizer = lua_rawget(L, 2) != LUA_TNIL;
        lua_pop(L, 1);
        if (finalizer)
            return luaL_error(L, "setmetatable: metatables with __gc are refused in lumis scripts (a finalizer "
                                 "would run outside the instruction budget)");
    }
    return lua_tocfunction(L, lua_upvalueindex(1))(L);
}

// The collector belongs to the runtime: scripts may read its count, nothing else.
int sandboxCollectgarbage(lua_State* L)
{
    const char* option = luaL_optstring(L, 1, "collect");
    if (std::strcmp(option, "count") != 0)
        return luaL_error(L,
                          "collectgarbage(\"%s\") is not available to lumis scripts (only \"count\": the runtime "
                          "runs the collector)",
                          option);
    lua_pushnumber(L, lua_gc(L, LUA_GCCOUNT, 0) + lua_gc(L, LUA_GCCOUNTB, 0) / 1024.0);
    return 1;
}

// xpcall as pcall plus a handler called afterwards: Lua calls an xpcall handler inside the error,
// with the hook off when the error came from the hook, so a looping handler would never be
// stopped. Here it runs as ordinary metered code (and not at all once the budget tripped).
constexpr const char kXpcall[] = R"lua(local pcall, pack, unpack, type, error = ...
return function(f, handler, ...)
  if type(handler) ~= "function" then error("bad argument #2 to 'xpcall' (function expected)", 2) end
  local results = pack(pcall(f, ...))
  if results[1] then return unpack(results, 1, results.n) end
  return false, (handler(results[2]))
end)lua";

void pushXpcall(lua_State* L, int real_table)
{
    luaL_loadbufferx(L, kXpcall, sizeof kXpcall - 1, "=xpcall", "t");
    lua_newtable(L); // its _ENV: empty, it uses its arguments only
    lua_setupvalue(L, -2, 1);
    lua_getglobal(L, "pcall");
    lua_getfield(L, real_table, "pack");
    lua_getfield(L, real_table, "unpack");
    lua_getglobal(L, "type");
    lua_getglobal(L, "error");
    lua_call(L, 5, 1);
}

// Pushes a shallow copy of the table at `index` without the names in `removed`.
void pushCopy(lua_State* L, int index, const Removed* removed = nullptr, std::size_t removed_count = 0)
{
    index = lua_absindex(L, index);
    lua_newtable(L);
    lua_pushnil(L);
    while (lua_next(L, index) != 0) {
        if (lua_type(L, -2) == LUA_TSTRING && whyRemoved(removed, removed_count, lua_tostring(L, -2)) != nullptr) {
            lua_pop(L, 1);
            continue;
        }
        lua_pushvalue(L, -2);
        lua_insert(L, -2);
        lua_rawset(L, -4);
    }
}

void setFunction(lua_State* L, int table, const char* name, lua_CFunction function)
{
    lua_pushcfunction(L, function);
    lua_setfield(L, table, name);
}

// The metatable of every copy of `library`: names it lacks on purpose raise a clear error.
void addAbsentMetatable(lua_State* L, const char* library)
{
    lua_rawgetp(L, LUA_REGISTRYINDEX, &absent_metatables_key);
    lua_createtable(L, 0, 2);
    lua_pushstring(L, library);
    lua_pushcclosure(L, reportRemoved, 1);
    lua_setfield(L, -2, "__index");
    lua_pushboolean(L, 0);
    lua_setfield(L, -2, "__metatable");
    lua_setfield(L, -2, library);
    lua_pop(L, 1);
}

void addLibrary(lua_State* L, const char* name) // pops the master table
{
    lua_rawgetp(L, LUA_REGISTRYINDEX, &libraries_key);
    lua_insert(L, -2);
    lua_setfield(L, -2, name);
    lua_pop(L, 1);
}

} // namespace

void openSandboxLibraries(lua_State* L)
{
    luaL_requiref(L, LUA_GNAME, luaopen_base, 1);
    luaL_requiref(L, LUA_STRLIBNAME, luaopen_string, 1);
    luaL_requiref(L, LUA_TABLIBNAME, luaopen_table, 1);
    luaL_requiref(L, LUA_MATHLIBNAME, luaopen_math, 1);
    luaL_requiref(L, LUA_UTF8LIBNAME, luaopen_utf8, 1);
    luaL_requiref(L, LUA_COLIBNAME, luaopen_coroutine, 1);
    luaL_requiref(L, LUA_OSLIBNAME, luaopen_os, 1);
    const int real_globals = lua_absindex(L, -7);
    const int real_string = real_globals + 1, real_table = real_globals + 2, real_math = real_globals + 3;
    const int real_utf8 = real_globals + 4, real_coroutine = real_globals + 5, real_os = real_globals + 6;

    lua_newtable(L);
    lua_rawsetp(L, LUA_REGISTRYINDEX, &libraries_key);
    lua_newtable(L);
    lua_rawsetp(L, LUA_REGISTRYINDEX, &absent_metatables_key);

    // Base.
    lua_newtable(L);
    const int base = lua_gettop(L);
    for (const char* name : kKeptBase) {
        lua_getfield(L, real_globals, name);
        lua_setfield(L, base, name);
    }
    lua_getfield(L, real_globals, "setmetatable");
    lua_pushcclosure(L, sandboxSetmetatable, 1);
    lua_setfield(L, base, "setmetatable");
    setFunction(L, base, "collectgarbage", sandboxCollectgarbage);
    pushXpcall(L, real_table);
    lua_setfield(L, base, "xpcall");

    // string: the bounded matcher, the charged rep and byte, no dump.
    pushCopy(L, real_string, kRemovedString, std::size(kRemovedString));
    const int string = lua_gettop(L);
    setFunction(L, string, "find", boundedFind);
    setFunction(L, string, "match", boundedMatch);
    setFunction(L, string, "gmatch", boundedGmatch);
    setFunction(L, string, "gsub", boundedGsub);
    pushCopy(L, real_table);
    pushCopy(L, real_utf8);
    installChargedFunctions(L, base, string, string + 1, string + 2);
    // Methods on strings ("x"):rep(n) use this table too, and nobody may change it: the string
    // metatable is shared by every script.
    lua_pushliteral(L, "");
    lua_getmetatable(L, -1);
    lua_pushvalue(L, string);
    lua_setfield(L, -2, "__index");
    lua_pushboolean(L, 0);
    lua_setfield(L, -2, "__metatable");
    lua_pop(L, 2);
    addLibrary(L, LUA_UTF8LIBNAME);
    addLibrary(L, LUA_TABLIBNAME);
    addLibrary(L, LUA_STRLIBNAME);
    addAbsentMetatable(L, LUA_STRLIBNAME);
    lua_rawsetp(L, LUA_REGISTRYINDEX, &base_key);

    pushCopy(L, real_math);
    addLibrary(L, LUA_MATHLIBNAME);

    pushCopy(L, real_coroutine);
    const int coroutine = lua_gettop(L);
    setFunction(L, coroutine, "create", sandboxCoroutineCreate);
    setFunction(L, coroutine, "resume", sandboxCoroutineResume);
    setFunction(L, coroutine, "wrap", sandboxCoroutineWrap);
    lua_getfield(L, real_coroutine, "close");
    lua_pushcclosure(L, sandboxCoroutineClose, 1);
    lua_setfield(L, coroutine, "close");
    addLibrary(L, LUA_COLIBNAME);

    lua_createtable(L, 0, 2);
    lua_getfield(L, real_os, "clock");
    lua_setfield(L, -2, "clock");
    lua_getfield(L, real_os, "time");
    lua_setfield(L, -2, "time");
    addLibrary(L, LUA_OSLIBNAME);
    addAbsentMetatable(L, LUA_OSLIBNAME);

    // The metatable of every _ENV.
    lua_createtable(L, 0, 2);
    lua_pushnil(L);
    lua_pushcclosure(L, reportRemoved, 1);
    lua_setfield(L, -2, "__index");
    lua_pushboolean(L, 0);
    lua_setfield(L, -2, "__metatable");
    lua_rawsetp(L, LUA_REGISTRYINDEX, &environment_metatable_key);

    lua_settop(L, real_globals - 1);
}

void addHostLibrary(lua_State* L, const char* name) { addLibrary(L, name); }

void addHostGlobal(lua_State* L, const char* name)
{
    lua_rawgetp(L, LUA_REGISTRYINDEX, &base_key);
    lua_insert(L, -2);
    lua_setfield(L, -2, name);
    lua_pop(L, 1);
}

void pushScriptEnvironment(lua_State* L)
{
    lua_createtable(L, 0, 32);
    const int environment = lua_gettop(L);
    lua_pushvalue(L, environment);
    lua_setfield(L, environment, LUA_GNAME); // _G is the script's own _ENV

    lua_rawgetp(L, LUA_REGISTRYINDEX, &base_key);
    lua_pushnil(L);
    while (lua_next(L, -2) != 0) {
        lua_pushvalue(L, -2);
        lua_insert(L, -2);
        lua_rawset(L, environment);
    }
    lua_pop(L, 1);

    lua_rawgetp(L, LUA_REGISTRYINDEX, &libraries_key);
    lua_rawgetp(L, LUA_REGISTRYINDEX, &absent_metatables_key);
    const int absent = lua_gettop(L);
    lua_pushnil(L);
    while (lua_next(L, absent - 1) != 0) {
        pushCopy(L, -1);
        lua_pushvalue(L, -3); // the name
        if (lua_rawget(L, absent) == LUA_TTABLE)
            lua_setmetatable(L, -2);
        else
            lua_pop(L, 1);
        lua_pushvalue(L, -3);
        lua_insert(L, -2);
        lua_rawset(L, environment); // environment[name] = copy
        lua_pop(L, 1);              // the master
    }
    lua_pop(L, 2);

    lua_rawgetp(L, LUA_REGISTRYINDEX, &environment_metatable_key);
    lua_setmetatable(L, environment);
}

} // namespace lumis::lua_detail
