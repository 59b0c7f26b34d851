#include <lumis/core/error.hpp>
#include <lumis/lua/detail/native_binding.hpp>
#include <lumis/lua/detail/runtime_impl.hpp>
#include <lumis/lua/detail/sandbox_library.hpp>
#include <lumis/lua/lua_runtime.hpp>

#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <iostream>

namespace lumis {
namespace ld = lua_detail;
namespace {

// At most this many print lines per callback reach the log (a loop of prints floods nothing).
constexpr int kMaxPrintsPerCall = 200;

// A Lua error outside any protected call: only the host's own code runs there, so this is a
// lumis bug or the system out of memory; there is no way to go on.
int panic(lua_State* L)
{
    const char* message = lua_tostring(L, -1);
    std::fprintf(stderr, "lumis: unprotected Lua error: %s\n", message != nullptr ? message : "(not a string)");
    std::abort();
}

class StackTop {
public:
    explicit StackTop(lua_State* L) : L_(L), top_(lua_gettop(L)) {}
    ~StackTop() { lua_settop(L_, top_); }
    StackTop(const StackTop&) = delete;
    StackTop& operator=(const StackTop&) = delete;

private:
    lua_State* L_;
    int top_;
};

void checkLimits(const SandboxLimits& limits)
{
    if (limits.memory_bytes < (std::size_t{1} << 20))
        throw Error("SandboxLimits: memory_bytes must be at least 1 MiB (the libraries need about 100 KiB)");
    if (limits.max_allocation_bytes == 0 || limits.max_allocation_bytes > limits.memory_bytes)
        throw Error("SandboxLimits: max_allocation_bytes must be in (0, memory_bytes]");
    if (limits.instructions_per_callback == 0 || limits.hook_interval < 1 || limits.time_per_callback.count() <= 0)
        throw Error("SandboxLimits: the instruction budget, the hook interval and the time limit must be positive");
}

bool isIdentifier(const std::string& name)
{
    if (name.empty() || std::isdigit(static_cast<unsigned char>(name[0])) != 0)
        return false;
    for (char c : name)
        if (std::isalnum(static_cast<unsigned char>(c)) == 0 && c != '_')
            return false;
    return true;
}

// print(...) to the log sink: values as Lua shows them, without running any __tostring (a
// binding never calls into Lua).
void printToLog(LuaRuntime::Impl& impl, LuaCall& call)
{
    if (++impl.prints_this_call > kMaxPrintsPerCall)
        return;
    lua_State* L = call.state();
    std::string text;
    for (int i = 1; i <= call.argumentCount(); ++i) {
        if (i > 1)
            text += '\t';
        switch (lua_type(L, i)) {
        case LUA_TSTRING:
        case LUA_TNUMBER: {
            lua_pushvalue(L, i); // converted on a copy: the argument stays a number
            std::size_t length = 0;
            const char* chars = lua_tolstring(L, -1, &length);
            text.append(chars, length);
            lua_pop(L, 1);
            break;
        }
        case LUA_TBOOLEAN: text += lua_toboolean(L, i) != 0 ? "true" : "false"; break;
        case LUA_TNIL: text += "nil"; break;
        default: {
            char pointer[64];
            std::snprintf(pointer, sizeof pointer, "%s: %p", luaL_typename(L, i), lua_topointer(L, i));
            text += pointer;
        }
        }
    }
    if (impl.prints_this_call == kMaxPrintsPerCall)
        text += " (print: the callback's later lines are dropped)";
    lua_Debug ar;
    int line = 0;
    if (lua_getstack(L, 1, &ar) != 0 && lua_getinfo(L, "l", &ar) != 0)
        line = ar.currentline;
    impl.log(line, text);
}

} // namespace

const char* scriptCallbackName(ScriptCallback callback)
{
    static constexpr const char* kNames[kScriptCallbackCount] = {"on_start", "on_update", "on_lights_changed",
                                                                 "on_event", "on_reload", "on_destroy"};
    return kNames[static_cast<int>(callback)];
}

ScriptCallback scriptCallbackFromName(std::string_view name)
{
    for (int i = 0; i < kScriptCallbackCount; ++i)
        if (name == scriptCallbackName(static_cast<ScriptCallback>(i)))
            return static_cast<ScriptCallback>(i);
    throw Error("unknown script callback '" + std::string(name) +
                "' (on_start, on_update, on_lights_changed, on_event, on_reload or on_destroy)");
}

LuaRuntime::Impl::Impl(LuaRuntime& owner, const SandboxLimits& limits) : sandbox(std::make_unique<ld::SandboxState>())
{
    checkLimits(limits);
    sandbox->limits = limits;
    sandbox->runtime = &owner;
    L = lua_newstate(ld::sandboxAllocate, sandbox.get());
    if (L == nullptr)
        throw Error("LuaRuntime: could not create a Lua state (out of memory)");
    *static_cast<ld::SandboxState**>(lua_getextraspace(L)) = sandbox.get();
    sandbox->main = L;
    lua_atpanic(L, panic);
    ld::openSandboxLibraries(L);
    ld::prepareBindings(L);
    ld::prepareTripMessages(L, limits);
    ld::pushNativeFunction(L, "print", [this](LuaCall& call) { printToLog(*this, call); });
    ld::addHostGlobal(L, "print");
    log_sink = [](const std::string& file, int line, const std::string& text) {
        std::cerr << file << ':' << line << ": " << text << '\n';
    };
}

LuaRuntime::Impl::~Impl() { lua_close(L); }

int LuaRuntime::Impl::runMetered(int nargs, int nresults, int handler)
{
    in_call = true;
    prints_this_call = 0;
    ld::beginMetered(*sandbox);
    const int status = lua_pcall(L, nargs, nresults, handler);
    ld::endMetered(*sandbox);
    in_call = false;
    return status;
}

LoadedScript& LuaRuntime::Impl::script(ScriptId id)
{
    if (id >= scripts.size())
        throw Error("LuaRuntime: no script with id " + std::to_string(id));
    return scripts[id];
}

ScriptInstance& LuaRuntime::Impl::instance(InstanceId id)
{
    const auto found = instances.find(id);
    if (found == instances.end())
        throw Error("LuaRuntime: no script instance with id " + std::to_string(id) + " (destroyed or never made)");
    return found->second;
}

const PropertyDeclaration* LuaRuntime::Impl::declaration(const LoadedScript& script, const std::string& name) const
{
    for (const PropertyDeclaration& property : script.properties)
        if (property.name == name)
            return &property;
    return nullptr;
}

void LuaRuntime::Impl::pushSelf(const ScriptInstance& instance)
{
    lua_rawgeti(L, LUA_REGISTRYINDEX, instance.self_ref);
}

void LuaRuntime::Impl::applyProperties(ScriptInstance& instance, const std::vector<PropertyDeclaration>& removed)
{
    const LoadedScript& owner = scripts[instance.script];
    StackTop top(L);
    pushSelf(instance);
    for (const PropertyDeclaration& old : removed) { // no longer declared: the field goes
        if (declaration(owner, old.name) != nullptr)
            continue;
        lua_pushnil(L);
        lua_setfield(L, -2, old.name.c_str());
    }
    for (const PropertyDeclaration& property : owner.properties) {
        const PropertyValue* value = &property.default_value;
        if (const auto set = instance.values.find(property.name); set != instance.values.end()) {
            try {
                checkPropertyValue(property, set->second);
                value = &set->second;
            } catch (const Error& error) {
                log(0, std::string("the scene's value does not fit (the default is used): ") + error.what());
            }
        }
        lua_pushstring(L, property.name.c_str());
        ld::pushPropertyValue(L, *value);
        lua_rawset(L, -3); // raw: a script may have given self a metatable
    }
}

void LuaRuntime::Impl::log(int line, const std::string& text)
{
    const std::string file = running_script != nullptr ? running_script->file.string() : std::string("lua");
    if (log_sink)
        log_sink(file, line, text);
}

void LuaRuntime::Impl::checkNotInCall(const char* what) const
{
    if (in_call)
        throw Error(std::string("LuaRuntime::") + what + ": a callback is running (the runtime is not re-entrant)");
}

CallOutcome LuaRuntime::Impl::call(InstanceId id, ScriptCallback callback, std::span<const ScriptValue> args)
{
    ScriptInstance& target = instance(id);
    checkNotInCall("call");
    if (target.paused)
        return {CallStatus::Paused, std::nullopt};
    const LoadedScript& owner = scripts[target.script];
    const int index = static_cast<int>(callback);
    if (!owner.running || !owner.callbacks[static_cast<std::size_t>(index)])
        return {CallStatus::NoCallback, std::nullopt};

    StackTop top(L);
    if (lua_checkstack(L, static_cast<int>(args.size()) + 8) == 0)
        throw Error("LuaRuntime::call: too many arguments");
    lua_pushcfunction(L, ld::messageHandler);
    const int handler = lua_gettop(L);
    lua_rawgeti(L, LUA_REGISTRYINDEX, owner.callbacks_ref);
    lua_rawgeti(L, -1, 1 + index);
    lua_remove(L, -2);
    pushSelf(target);
    for (const ScriptValue& arg : args) {
        std::visit(
            [&](const auto& value) {
            using T = std::decay_t<decltype(value)>;
            if constexpr (std::is_same_v<T, std::monostate>) {
                lua_pushnil(L);
            } else if constexpr (std::is_same_v<T, bool>) {
                lua_pushboolean(L, value ? 1 : 0);
            } else if constexpr (std::is_same_v<T, double>) {
                lua_pushnumber(L, value);
            } else if constexpr (std::is_same_v<T, std::string>) {
                lua_pushlstring(L, value.data(), value.size());
            } else {
                static const std::string name = "an argument's push";
                const int before = lua_gettop(L);
                LuaCall push_call(L, name);
                value(push_call);
                if (lua_gettop(L) != before + 1)
                    throw Error("LuaRuntime::call: a ScriptValue::Push must push exactly one value");
            }
            },
            arg.value());
    }
    running_script = &owner;
    running_instance = id;
    const int status = runMetered(1 + static_cast<int>(args.size()), 0, handler);
    running_script = nullptr;
    running_instance.reset();
    if (status == LUA_OK && sandbox->tripped == ld::TripReason::None)
        return {CallStatus::Ran, std::nullopt};

    ScriptError error = describeFailure(status, owner, scriptCallbackName(callback));
    target.paused = true;
    target.error = error;
    if (error.kind == ScriptErrorKind::Memory) {
        // What the instance holds may be what filled the heap: it starts again from its
        // properties, so every other instance gets the memory back.
        luaL_unref(L, LUA_REGISTRYINDEX, target.self_ref);
        lua_newtable(L);
        target.self_ref = luaL_ref(L, LUA_REGISTRYINDEX);
        applyProperties(target, {});
        lua_gc(L, LUA_GCCOLLECT, 0);
    }
    return {CallStatus::Failed, std::move(error)};
}

LuaRuntime::LuaRuntime(SandboxLimits limits) : impl_(std::make_unique<Impl>(*this, limits)) {}
LuaRuntime::~LuaRuntime() = default;

const SandboxLimits& LuaRuntime::limits() const { return impl_->sandbox->limits; }
std::size_t LuaRuntime::memoryUsed() const { return impl_->sandbox->memory_used; }

void LuaRuntime::registerLibrary(const std::string& name, std::vector<LuaFunction> functions)
{
    if (!impl_->scripts.empty())
        throw Error("LuaRuntime::registerLibrary('" + name +
                    "'): register bindings before the first loadScript (each script copies them when it loads)");
    if (!isIdentifier(name))
        throw Error("LuaRuntime::registerLibrary: '" + name + "' is not a Lua identifier");
    lua_State* L = impl_->L;
    StackTop top(L);
    lua_createtable(L, 0, static_cast<int>(functions.size()));
    for (LuaFunction& function : functions) {
        if (!isIdentifier(function.name))
            throw Error("LuaRuntime::registerLibrary('" + name + "'): '" + function.name + "' is not a Lua identifier");
        ld::pushNativeFunction(L, name + "." + function.name, std::move(function.body));
        lua_setfield(L, -2, function.name.c_str());
    }
    ld::addHostLibrary(L, name.c_str());
}

HandleType LuaRuntime::registerHandleType(const std::string& name, std::vector<LuaFunction> methods)
{
    if (!isIdentifier(name))
        throw Error("LuaRuntime::registerHandleType: '" + name + "' is not a Lua identifier");
    StackTop top(impl_->L);
    return ld::registerHandleType(impl_->L, name, std::move(methods));
}

void LuaRuntime::setLogSink(ScriptLogSink sink) { impl_->log_sink = std::move(sink); }

ScriptId LuaRuntime::loadScript(const std::filesystem::path& file)
{
    impl_->checkNotInCall("loadScript");
    const auto id = static_cast<ScriptId>(impl_->scripts.size());
    LoadedScript script;
    script.file = file;
    impl_->scripts.push_back(std::move(script));
    impl_->reload(id);
    return id;
}

bool LuaRuntime::scriptLoaded(ScriptId script) const { return impl_->script(script).running; }
const std::optional<ScriptError>& LuaRuntime::scriptError(ScriptId script) const { return impl_->script(script).error; }
const std::vector<PropertyDeclaration>& LuaRuntime::properties(ScriptId script) const
{
    return impl_->script(script).properties;
}
bool LuaRuntime::hasCallback(ScriptId script, ScriptCallback callback) const
{
    const LoadedScript& loaded = impl_->script(script);
    return loaded.running && loaded.callbacks[static_cast<std::size_t>(callback)];
}
const std::filesystem::path& LuaRuntime::scriptFile(ScriptId script) const { return impl_->script(script).file; }

ReloadReport LuaRuntime::reloadIfChanged()
{
    impl_->checkNotInCall("reloadIfChanged");
    ReloadReport report;
    for (ScriptId id = 0; id < impl_->scripts.size(); ++id) {
        if (stampOf(impl_->scripts[id].file) == impl_->scripts[id].stamp)
            continue;
        ReloadReport one = impl_->reload(id);
        report.reloaded.insert(report.reloaded.end(), one.reloaded.begin(), one.reloaded.end());
        report.errors.insert(report.errors.end(), one.errors.begin(), one.errors.end());
    }
    return report;
}

ReloadReport LuaRuntime::reload(ScriptId script)
{
    impl_->checkNotInCall("reload");
    impl_->script(script);
    return impl_->reload(script);
}

InstanceId LuaRuntime::createInstance(ScriptId script, const std::map<std::string, PropertyValue>& values)
{
    const LoadedScript& owner = impl_->script(script);
    if (owner.running) {
        for (const auto& [name, value] : values) {
            const PropertyDeclaration* property = impl_->declaration(owner, name);
            if (property == nullptr)
                throw Error(owner.file.string() + " declares no property '" + name + "'");
            checkPropertyValue(*property, value);
        }
    }
    ScriptInstance instance;
    instance.script = script;
    instance.values = values;
    lua_newtable(impl_->L);
    instance.self_ref = luaL_ref(impl_->L, LUA_REGISTRYINDEX);
    const InstanceId id = impl_->next_instance++;
    auto& stored = impl_->instances.emplace(id, std::move(instance)).first->second;
    impl_->applyProperties(stored, {});
    return id;
}

CallOutcome LuaRuntime::destroyInstance(InstanceId instance)
{
    impl_->checkNotInCall("destroyInstance");
    const ScriptInstance& target = impl_->instance(instance);
    CallOutcome outcome = impl_->call(instance, ScriptCallback::Destroy, {});
    luaL_unref(impl_->L, LUA_REGISTRYINDEX, target.self_ref);
    impl_->instances.erase(instance);
    return outcome;
}

void LuaRuntime::setProperty(InstanceId instance, const std::string& name, const PropertyValue& value)
{
    ScriptInstance& target = impl_->instance(instance);
    const LoadedScript& owner = impl_->scripts[target.script];
    if (owner.running) {
        const PropertyDeclaration* property = impl_->declaration(owner, name);
        if (property == nullptr)
            throw Error(owner.file.string() + " declares no property '" + name + "'");
        checkPropertyValue(*property, value);
    }
    target.values[name] = value;
    if (owner.running) {
        StackTop top(impl_->L);
        impl_->pushSelf(target);
        lua_pushstring(impl_->L, name.c_str());
        ld::pushPropertyValue(impl_->L, value);
        lua_rawset(impl_->L, -3);
    }
}

bool LuaRuntime::paused(InstanceId instance) const { return impl_->instance(instance).paused; }
const std::optional<ScriptError>& LuaRuntime::instanceError(InstanceId instance) const
{
    return impl_->instance(instance).error;
}
ScriptId LuaRuntime::scriptOf(InstanceId instance) const { return impl_->instance(instance).script; }
std::optional<InstanceId> LuaRuntime::runningInstance() const { return impl_->running_instance; }

CallOutcome LuaRuntime::call(InstanceId instance, ScriptCallback callback, std::span<const ScriptValue> args)
{
    return impl_->call(instance, callback, args);
}

} // namespace lumis
