#pragma once
// The Lua 5.4 runtime of per-node behaviours (docs/scripting.md): one lua_State in a sandbox, the
// scripts loaded into it (each file its own _ENV, returning a table of callbacks and property
// declarations), and their instances (one `self` table per node that runs the script).
//
// Nothing a script does throws through this class: a syntax error, a runtime error, a spent
// instruction budget, the time limit or the memory cap comes back as a ScriptError, the instance
// whose callback failed is paused (its callbacks are skipped) until its script is reloaded, and
// every other instance goes on. lumis::Error is thrown only for the host's own mistakes (an
// unknown id, an unknown callback name, a property value that does not fit its declaration).
//
// Not thread-safe: one runtime belongs to one thread. Not re-entrant: while a callback runs, a
// binding may create instances and set properties, but not call, load, reload or destroy.
#include <lumis/lua/lua_call.hpp>
#include <lumis/lua/sandbox_limits.hpp>
#include <lumis/lua/script_error.hpp>
#include <lumis/lua/script_properties.hpp>

#include <array>
#include <concepts>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace lumis {

enum class ScriptCallback { Start, Update, LightsChanged, Event, Reload, Destroy };
inline constexpr int kScriptCallbackCount = 6;
// "on_start", "on_update", "on_lights_changed", "on_event", "on_reload", "on_destroy".
const char* scriptCallbackName(ScriptCallback callback);
// Throws lumis::Error naming the known callbacks for any other name.
ScriptCallback scriptCallbackFromName(std::string_view name);

// An argument handed to a callback: nil, a boolean, a number, a string, or a value a binding
// pushes (exactly one, e.g. a handle or a table of the light estimate).
class ScriptValue {
public:
    using Push = std::function<void(LuaCall&)>;
    ScriptValue() = default;
    ScriptValue(std::nullptr_t) {}
    // Exactly a bool: a lambda or a pointer must not become one.
    ScriptValue(std::same_as<bool> auto value) : value_(value) {}
    ScriptValue(double value) : value_(value) {}
    ScriptValue(int value) : value_(static_cast<double>(value)) {}
    ScriptValue(const char* value) : value_(std::string(value)) {}
    ScriptValue(std::string value) : value_(std::move(value)) {}
    ScriptValue(Push push) : value_(std::move(push)) {}
    const auto& value() const { return value_; }

private:
    std::variant<std::monostate, bool, double, std::string, Push> value_;
};

enum class CallStatus {
    Ran,        // the callback ran and returned
    NoCallback, // the script does not define it (or has never loaded)
    Paused,     // the instance failed earlier and waits for its script to be reloaded
    Failed,     // the callback failed now: see error; the instance is paused
};

struct CallOutcome {
    CallStatus status = CallStatus::Ran;
    std::optional<ScriptError> error;
};

using ScriptId = std::uint32_t;
using InstanceId = std::uint32_t;

struct ReloadReport {
    std::vector<ScriptId> reloaded;  // compiled and now running their new version
    std::vector<ScriptError> errors; // failed reloads (the old version goes on) and failed on_reload
};

// Where print() goes: the script's file, the line and the text.
using ScriptLogSink = std::function<void(const std::string& file, int line, const std::string& text)>;

class LuaRuntime {
public:
    explicit LuaRuntime(SandboxLimits limits = {});
    ~LuaRuntime();
    LuaRuntime(const LuaRuntime&) = delete;
    LuaRuntime& operator=(const LuaRuntime&) = delete;

    const SandboxLimits& limits() const;
    std::size_t memoryUsed() const; // bytes the Lua heap holds now

    // Bindings; all before the first loadScript (each script's _ENV gets its own copy).
    // registerLibrary("nodes", {{"find", f}, …}) makes nodes.find.
    void registerLibrary(const std::string& name, std::vector<LuaFunction> functions);
    HandleType registerHandleType(const std::string& name, std::vector<LuaFunction> methods);
    void setLogSink(ScriptLogSink sink); // default: stderr

    // Reads, compiles and runs the file's chunk (with the budget). Its problems do not throw: the
    // script exists anyway (scriptError says why it is not running) and reloadIfChanged retries
    // it once the file changes.
    ScriptId loadScript(const std::filesystem::path& file);
    bool scriptLoaded(ScriptId script) const;                             // its current version compiled and declared
    const std::optional<ScriptError>& scriptError(ScriptId script) const; // its last failure
    const std::vector<PropertyDeclaration>& properties(ScriptId script) const;
    bool hasCallback(ScriptId script, ScriptCallback callback) const;
    const std::filesystem::path& scriptFile(ScriptId script) const;

    // Polls each script file's modification time and size; a changed file is compiled and, when
    // it loads, replaces the old version: every instance keeps its self table, gets its
    // properties' values again and is unpaused, and its on_reload(self, old_state) runs with a
    // copy of self from before. A file that fails keeps the old version running.
    ReloadReport reloadIfChanged();
    // The same for one script, whether its file changed or not.
    ReloadReport reload(ScriptId script);

    // A node's behaviour: `values` are property values the document set (the rest take the
    // declared defaults). Throws lumis::Error for a value that does not fit a declaration.
    InstanceId createInstance(ScriptId script, const std::map<std::string, PropertyValue>& values = {});
    // Calls on_destroy (unless paused) and forgets the instance.
    CallOutcome destroyInstance(InstanceId instance);
    // Sets self[name]; throws lumis::Error for an undeclared name or a value that does not fit.
    void setProperty(InstanceId instance, const std::string& name, const PropertyValue& value);
    bool paused(InstanceId instance) const;
    const std::optional<ScriptError>& instanceError(InstanceId instance) const;
    ScriptId scriptOf(InstanceId instance) const;

    // The instance whose callback runs now (a binding asks, e.g. during the on_reload calls that
    // reload makes itself); empty outside callbacks and at a script's top level.
    std::optional<InstanceId> runningInstance() const;

    // Runs callback(self, args...) under the budget. Not re-entrant: a binding cannot call it.
    CallOutcome call(InstanceId instance, ScriptCallback callback, std::span<const ScriptValue> args = {});
    template <class... Args> CallOutcome call(InstanceId instance, std::string_view callback, Args&&... args)
    {
        const std::array<ScriptValue, sizeof...(Args)> values{ScriptValue(std::forward<Args>(args))...};
        return call(instance, scriptCallbackFromName(callback), std::span<const ScriptValue>(values));
    }

    class Impl;

private:
    std::unique_ptr<Impl> impl_;
};

} // namespace lumis
