#pragma once
// LuaRuntime's state: the sandboxed lua_State, the scripts and the instances.
#include <lumis/lua/detail/sandbox_state.hpp>
#include <lumis/lua/detail/script_declaration.hpp>
#include <lumis/lua/lua_runtime.hpp>

#include <lua.hpp>

#include <cstdint>
#include <memory>
#include <unordered_map>
#include <variant>

namespace lumis {
namespace lua_detail {
// The error handler of every metered call: records the traceback and the innermost line (it
// lifts the memory cap: the callback is over).
int messageHandler(lua_State* L);
} // namespace lua_detail

struct FileStamp {
    bool exists = false;
    std::int64_t modified_ns = 0;
    std::uintmax_t size = 0;
    bool operator==(const FileStamp&) const = default;
};
FileStamp stampOf(const std::filesystem::path& file);

struct LoadedScript {
    std::filesystem::path file;
    std::string short_source; // how Lua names the chunk in messages (luaO_chunkid)
    FileStamp stamp;          // of the version last read
    bool running = false;     // a version compiled and declared (maybe an older one)
    int callbacks_ref = LUA_NOREF;
    std::array<bool, kScriptCallbackCount> callbacks{};
    std::vector<PropertyDeclaration> properties;
    std::optional<ScriptError> error;
};

struct ScriptInstance {
    ScriptId script = 0;
    int self_ref = LUA_NOREF;
    bool paused = false;
    std::optional<ScriptError> error;
    std::map<std::string, PropertyValue> values; // set by the host; the rest are defaults
};

class LuaRuntime::Impl {
public:
    Impl(LuaRuntime& owner, const SandboxLimits& limits);
    ~Impl();

    // Runs the function below `nargs` arguments under the budget (handler: the error handler's index).
    int runMetered(int nargs, int nresults, int handler);
    // Throws lumis::Error when a callback is running (a binding may not reload or destroy).
    void checkNotInCall(const char* what) const;
    ScriptError describeFailure(int status, const LoadedScript& script, const char* callback);
    CallOutcome call(InstanceId id, ScriptCallback callback, std::span<const ScriptValue> args);

    // Compiles and runs the file's chunk; on success pushes nothing and returns the new version.
    struct Compiled {
        int callbacks_ref;
        lua_detail::ScriptDeclaration declaration;
    };
    std::variant<Compiled, ScriptError> compile(LoadedScript& script);
    ReloadReport reload(ScriptId id);

    LoadedScript& script(ScriptId id);
    ScriptInstance& instance(InstanceId id);
    const PropertyDeclaration* declaration(const LoadedScript& script, const std::string& name) const;
    // Sets every declared property of the instance's self (a host value that fits, else the default).
    void applyProperties(ScriptInstance& instance, const std::vector<PropertyDeclaration>& removed_declarations);
    void pushSelf(const ScriptInstance& instance);
    void log(int line, const std::string& text);

    std::unique_ptr<lua_detail::SandboxState> sandbox;
    lua_State* L = nullptr;
    std::vector<LoadedScript> scripts;
    std::unordered_map<InstanceId, ScriptInstance> instances;
    InstanceId next_instance = 1;
    ScriptLogSink log_sink;
    const LoadedScript* running_script = nullptr; // whose code runs now (print names its file)
    std::optional<InstanceId> running_instance;   // whose callback runs now
    int prints_this_call = 0;
    bool in_call = false;
};

} // namespace lumis
