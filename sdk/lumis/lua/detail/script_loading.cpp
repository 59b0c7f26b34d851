// Loading and reloading script files, and turning a failed metered call into a ScriptError.
#include <lumis/core/error.hpp>
#include <lumis/core/io/file_io.hpp>
#include <lumis/lua/detail/runtime_impl.hpp>
#include <lumis/lua/detail/sandbox_library.hpp>

#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cstring>

namespace lumis {
namespace ld = lua_detail;
namespace {

char traceback_key; // registry: the traceback of the last failed call

// Lua's name for a chunk "@file" in messages (luaO_chunkid): the path, or "..." and its end.
std::string shortSource(const std::string& path)
{
    const std::size_t length = path.size() + 1; // with the '@'
    if (length <= LUA_IDSIZE)
        return path;
    std::string short_source = "...";
    short_source += path.substr(path.size() - (LUA_IDSIZE - 4));
    return short_source;
}

// Splits "short_src:12: text" into 12 and "text" when the prefix names this script.
void splitPosition(const std::string& short_source, std::string& message, int& line)
{
    if (message.compare(0, short_source.size(), short_source) != 0 || message.size() <= short_source.size() ||
        message[short_source.size()] != ':')
        return;
    std::size_t end = short_source.size() + 1;
    int parsed = 0;
    while (end < message.size() && std::isdigit(static_cast<unsigned char>(message[end])) != 0 && parsed < 100000000)
        parsed = parsed * 10 + (message[end++] - '0');
    if (end == short_source.size() + 1 || message.compare(end, 2, ": ") != 0)
        return;
    line = parsed;
    message.erase(0, end + 2);
}

} // namespace

int ld::messageHandler(lua_State* L)
{
    SandboxState& state = sandboxOf(L);
    state.enforcing = false; // the callback is over: the traceback may allocate
    state.error_line = 0;
    lua_Debug ar;
    for (int level = 1; lua_getstack(L, level, &ar) != 0; ++level) {
        if (lua_getinfo(L, "l", &ar) != 0 && ar.currentline > 0) {
            state.error_line = ar.currentline;
            break;
        }
    }
    luaL_traceback(L, L, nullptr, 1);
    lua_rawsetp(L, LUA_REGISTRYINDEX, &traceback_key);
    return 1; // the error object, unchanged (never its __tostring: that would be script code)
}

FileStamp stampOf(const std::filesystem::path& file)
{
    struct stat info {};
    if (::stat(file.c_str(), &info) != 0)
        return {};
    return {true, static_cast<std::int64_t>(info.st_mtim.tv_sec) * 1'000'000'000 + info.st_mtim.tv_nsec,
            static_cast<std::uintmax_t>(info.st_size)};
}

ScriptError LuaRuntime::Impl::describeFailure(int status, const LoadedScript& owner, const char* callback)
{
    ScriptError error;
    error.file = owner.file.string();
    error.callback = callback;
    const ld::TripReason reason = sandbox->tripped;
    if (reason != ld::TripReason::None) {
        error.kind = reason == ld::TripReason::Memory ? ScriptErrorKind::Memory
                     : reason == ld::TripReason::Time ? ScriptErrorKind::Time
                                                      : ScriptErrorKind::Budget;
        ld::pushTripMessage(L, reason);
        error.message = lua_tostring(L, -1);
        lua_pop(L, 1);
        error.line = sandbox->trip_line > 0 && owner.short_source == sandbox->trip_source ? sandbox->trip_line
                                                                                          : sandbox->error_line;
    } else if (status == LUA_ERRMEM) {
        error.kind = ScriptErrorKind::Memory;
        error.message = "not enough memory (the system refused an allocation)";
    } else {
        error.kind = ScriptErrorKind::Runtime;
        if (lua_type(L, -1) == LUA_TSTRING)
            error.message = lua_tostring(L, -1);
        else
            error.message = std::string("(error object is a ") + luaL_typename(L, -1) + " value)";
        error.line = sandbox->error_line;
        splitPosition(owner.short_source, error.message, error.line);
    }
    if (lua_rawgetp(L, LUA_REGISTRYINDEX, &traceback_key) == LUA_TSTRING) // none after a memory error
        error.traceback = lua_tostring(L, -1);
    lua_pop(L, 1);
    lua_pushnil(L);
    lua_rawsetp(L, LUA_REGISTRYINDEX, &traceback_key);
    sandbox->tripped = ld::TripReason::None;
    sandbox->error_line = 0;
    return error;
}

std::variant<LuaRuntime::Impl::Compiled, ScriptError> LuaRuntime::Impl::compile(LoadedScript& owner)
{
    ScriptError error;
    error.file = owner.file.string();
    error.callback = "load";
    owner.short_source = shortSource(owner.file.string());
    std::string text;
    try {
        text = readFileBytes(owner.file.string(), sandbox->limits.max_script_bytes, "Lua script");
    } catch (const Error& failure) {
        error.kind = ScriptErrorKind::File;
        error.message = failure.what();
        return error;
    }
    const int top = lua_gettop(L);
    lua_pushcfunction(L, ld::messageHandler);
    const int handler = lua_gettop(L);
    const std::string chunk_name = std::string(1, '@').append(owner.file.string());
    // Text only: binary chunks are not verified by Lua and can break out of any sandbox.
    if (luaL_loadbufferx(L, text.data(), text.size(), chunk_name.c_str(), "t") != LUA_OK) {
        error.kind = ScriptErrorKind::Syntax;
        error.message = lua_tostring(L, -1);
        splitPosition(owner.short_source, error.message, error.line);
        lua_settop(L, top);
        return error;
    }
    ld::pushScriptEnvironment(L);
    lua_setupvalue(L, -2, 1); // the chunk's _ENV
    running_script = &owner;
    const int status = runMetered(0, 1, handler);
    running_script = nullptr;
    if (status != LUA_OK || sandbox->tripped != ld::TripReason::None) {
        ScriptError failure = describeFailure(status, owner, "load");
        lua_settop(L, top);
        return failure;
    }
    try {
        Compiled compiled{LUA_NOREF, ld::readScriptDeclaration(L, -1)};
        compiled.callbacks_ref = luaL_ref(L, LUA_REGISTRYINDEX);
        lua_settop(L, top);
        return compiled;
    } catch (const Error& failure) {
        error.kind = ScriptErrorKind::Declaration;
        error.message = failure.what();
        lua_settop(L, top);
        return error;
    }
}

ReloadReport LuaRuntime::Impl::reload(ScriptId id)
{
    ReloadReport report;
    LoadedScript& owner = scripts[id];
    owner.stamp = stampOf(owner.file); // before reading: an edit during the read shows next poll
    auto result = compile(owner);
    if (auto* error = std::get_if<ScriptError>(&result)) {
        owner.error = *error;
        report.errors.push_back(std::move(*error));
        return report; // the old version, if any, goes on
    }
    auto& compiled = std::get<Compiled>(result);
    const bool replaced = owner.running;
    if (owner.callbacks_ref != LUA_NOREF)
        luaL_unref(L, LUA_REGISTRYINDEX, owner.callbacks_ref);
    owner.callbacks_ref = compiled.callbacks_ref;
    owner.callbacks = compiled.declaration.callbacks;
    std::vector<PropertyDeclaration> old_properties = std::move(owner.properties);
    owner.properties = std::move(compiled.declaration.properties);
    owner.running = true;
    owner.error.reset();
    report.reloaded.push_back(id);

    // Ids first: an on_reload's binding may create instances (the map may rehash).
    std::vector<InstanceId> of_script;
    for (const auto& [instance_id, instance] : instances)
        if (instance.script == id)
            of_script.push_back(instance_id);
    std::sort(of_script.begin(), of_script.end());
    for (const InstanceId instance_id : of_script) {
        ScriptInstance& instance = instances.at(instance_id);
        // old_state: a shallow copy of self from before; self itself goes on (state survives).
        lua_newtable(L);
        pushSelf(instance);
        lua_pushnil(L);
        while (lua_next(L, -2) != 0) {
            lua_pushvalue(L, -2);
            lua_insert(L, -2);
            lua_rawset(L, -5);
        }
        lua_pop(L, 1);
        const int old_state = luaL_ref(L, LUA_REGISTRYINDEX);
        applyProperties(instance, old_properties);
        instance.paused = false;
        instance.error.reset();
        if (replaced && owner.callbacks[static_cast<std::size_t>(ScriptCallback::Reload)]) {
            const ScriptValue state(
                [old_state](LuaCall& call) { lua_rawgeti(call.state(), LUA_REGISTRYINDEX, old_state); });
            CallOutcome outcome = call(instance_id, ScriptCallback::Reload, std::span<const ScriptValue>(&state, 1));
            if (outcome.error)
                report.errors.push_back(std::move(*outcome.error));
        }
        luaL_unref(L, LUA_REGISTRYINDEX, old_state);
    }
    return report;
}

} // namespace lumis
