#include <lumis/lua/behaviour_host.hpp>

#include <lumis/core/error.hpp>
#include <lumis/lua/detail/bind_estimate_diff.hpp>
#include <lumis/lua/detail/bind_scene.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <span>
#include <utility>

namespace lumis {

const char* behaviourLogLevelName(BehaviourLogLevel level)
{
    switch (level) {
    case BehaviourLogLevel::Info: return "info";
    case BehaviourLogLevel::Warning: return "warning";
    case BehaviourLogLevel::Error: return "error";
    }
    return "info";
}

std::string BehaviourLogEntry::describe() const
{
    std::string line_text;
    if (!file.empty()) {
        line_text = file;
        if (line > 0)
            line_text.append(":").append(std::to_string(line));
        line_text.append(": ");
    }
    if (level != BehaviourLogLevel::Info)
        line_text.append(behaviourLogLevelName(level)).append(": ");
    line_text += text;
    if (node != kNoNode)
        line_text += " (node " + std::to_string(node) + ")";
    return line_text;
}

namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point start)
{
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

} // namespace

struct BehaviourHost::Impl {
    // One node's behaviour. `instance` is empty while its script has not loaded (a syntax error
    // waits for the file to change) or its document properties do not fit the declarations.
    struct Behaviour {
        NodeId node = kNoNode;
        std::string path; // as the document writes it
        ScriptId script = 0;
        std::optional<InstanceId> instance;
        bool started = false;       // on_start ran (or was due and failed)
        bool create_failed = false; // createInstance refused the properties; retried on a change
    };

    Impl(SceneDocument& document, BehaviourHostOptions host_options)
        : doc(document), options(std::move(host_options)), runtime(options.limits)
    {
        context.document = &doc;
        context.node_of_running_instance = [this] {
            const std::optional<InstanceId> running = runtime.runningInstance();
            if (running)
                for (const auto& [id, b] : behaviours)
                    if (b.instance == running)
                        return id;
            return kNoNode;
        };
        context.log = [this](lua_detail::BindLogLevel level, const std::string& file, int line, const std::string& text) {
            const BehaviourLogLevel l = level == lua_detail::BindLogLevel::Info      ? BehaviourLogLevel::Info
                                        : level == lua_detail::BindLogLevel::Warning ? BehaviourLogLevel::Warning
                                                                                     : BehaviourLogLevel::Error;
            write({l, file, line, context.runningNode(), text, {}, frame});
        };
        lua_detail::registerSceneBindings(runtime, context, types);
        runtime.setLogSink([this](const std::string& file, int line, const std::string& text) {
            write({BehaviourLogLevel::Info, file, line, context.runningNode(), text, {}, frame});
        });
        subscription = doc.subscribe([this](const Change& change) { changes.push_back(change); });
        doc.forEachNode([this](const Node& n) {
            if (n.script)
                attach(n);
        });
    }

    ~Impl()
    {
        doc.unsubscribe(subscription);
        for (auto& [id, b] : behaviours)
            destroy(b);
    }

    // ---- The log

    void write(BehaviourLogEntry entry)
    {
        if (sink)
            sink(entry);
        if (entry.level == BehaviourLogLevel::Error) {
            ++stats.errors;
            keep(errors, entry);
        }
        keep(log, std::move(entry));
    }

    void keep(std::vector<BehaviourLogEntry>& entries, BehaviourLogEntry entry) const
    {
        if (options.max_log_entries == 0)
            return;
        if (entries.size() >= options.max_log_entries)
            entries.erase(entries.begin(),
                          entries.begin() + static_cast<std::ptrdiff_t>(entries.size() - options.max_log_entries + 1));
        entries.push_back(std::move(entry));
    }

    void scriptError(const ScriptError& error, NodeId node)
    {
        write({BehaviourLogLevel::Error, error.file, error.line, node,
               error.message + (error.callback.empty() ? std::string() : " (in " + error.callback + ")"),
               error.traceback, frame});
    }

    void hostError(NodeId node, const std::string& text)
    {
        write({BehaviourLogLevel::Error, {}, 0, node, text, {}, frame});
    }

    // ---- Scripts and instances

    std::string resolve(const std::string& path) const
    {
        const std::filesystem::path p(path);
        if (!options.scene_folder.empty() && p.is_relative())
            return (options.scene_folder / p).lexically_normal().string();
        return doc.resolvePath(path);
    }

    ScriptId scriptFor(const std::string& path)
    {
        const std::string file = resolve(path);
        if (const auto it = scripts.find(file); it != scripts.end())
            return it->second;
        const ScriptId id = runtime.loadScript(file);
        scripts[file] = id;
        if (!runtime.scriptLoaded(id) && runtime.scriptError(id))
            scriptError(*runtime.scriptError(id), kNoNode);
        return id;
    }

    void attach(const Node& n)
    {
        Behaviour b;
        b.node = n.id;
        b.path = n.script->path;
        b.script = scriptFor(b.path);
        behaviours[n.id] = b;
    }

    CallOutcome call(Behaviour& b, ScriptCallback callback, std::span<const ScriptValue> args = {})
    {
        if (!b.instance)
            return {CallStatus::NoCallback, std::nullopt};
        if (!runtime.hasCallback(b.script, callback))
            return {CallStatus::NoCallback, std::nullopt};
        context.current_node = b.node;
        const auto start = Clock::now();
        CallOutcome outcome = runtime.call(*b.instance, callback, args);
        account(outcome, b.node, start);
        return outcome;
    }

    // A callback's time and count, and its failure in the log.
    void account(const CallOutcome& outcome, NodeId node, Clock::time_point start)
    {
        stats.lua_ms += msSince(start);
        context.current_node = kNoNode;
        if (outcome.status == CallStatus::Ran || outcome.status == CallStatus::Failed)
            ++stats.callbacks;
        if (outcome.status == CallStatus::Failed && outcome.error)
            scriptError(*outcome.error, node);
    }

    void destroy(Behaviour& b)
    {
        if (!b.instance)
            return;
        context.current_node = b.node;
        const auto start = Clock::now();
        account(runtime.destroyInstance(*b.instance), b.node, start);
        b.instance.reset();
        b.started = false;
    }

    // Creates the instance once its script has loaded; the document's property values must fit
    // the script's declarations.
    void instantiate(Behaviour& b)
    {
        if (b.instance || b.create_failed || !runtime.scriptLoaded(b.script))
            return;
        const Node* n = doc.node(b.node);
        if (!n || !n->script)
            return;
        try {
            b.instance = runtime.createInstance(b.script, n->script->properties);
            b.started = false;
        } catch (const Error& e) {
            b.create_failed = true;
            hostError(b.node, "node " + std::to_string(b.node) + " script '" + b.path + "': " + e.what());
        }
    }

    // A property the document set, or the script's default when the document dropped it.
    void syncProperty(Behaviour& b, const Node& n, const std::string& name)
    {
        if (!b.instance) {
            b.create_failed = false; // the new values may fit
            return;
        }
        std::optional<PropertyValue> value;
        if (const auto it = n.script->properties.find(name); it != n.script->properties.end())
            value = it->second;
        else
            for (const PropertyDeclaration& d : runtime.properties(b.script))
                if (d.name == name)
                    value = d.default_value;
        if (!value) {
            hostError(b.node,
                      "node " + std::to_string(b.node) + " script '" + b.path + "' declares no property '" + name + "'");
            return;
        }
        try {
            runtime.setProperty(*b.instance, name, *value);
        } catch (const Error& e) {
            hostError(b.node, "node " + std::to_string(b.node) + " script '" + b.path + "': " + e.what());
        }
    }

    void followScriptChange(NodeId id)
    {
        const Node* n = doc.node(id);
        const auto it = behaviours.find(id);
        if (!n || !n->script) {
            if (it != behaviours.end()) {
                destroy(it->second);
                behaviours.erase(it);
            }
            return;
        }
        if (it == behaviours.end() || it->second.path != n->script->path) {
            if (it != behaviours.end()) {
                destroy(it->second);
                behaviours.erase(it);
            }
            attach(*n);
            return;
        }
        // The same file with other property values: each one is set again.
        std::vector<std::string> names;
        for (const PropertyDeclaration& d : runtime.properties(it->second.script))
            names.push_back(d.name);
        for (const auto& [name, value] : n->script->properties)
            if (std::find(names.begin(), names.end(), name) == names.end())
                names.push_back(name);
        for (const std::string& name : names)
            syncProperty(it->second, *n, name);
    }

    void followChanges()
    {
        std::vector<Change> pending;
        pending.swap(changes);
        for (const Change& change : pending) {
            switch (change.kind) {
            case ChangeKind::NodeAdded:
                if (const Node* n = doc.node(change.node); n && n->script && !behaviours.count(n->id))
                    attach(*n);
                break;
            case ChangeKind::NodeRemoved:
                if (const auto it = behaviours.find(change.node); it != behaviours.end()) {
                    destroy(it->second);
                    behaviours.erase(it);
                }
                break;
            case ChangeKind::Script: followScriptChange(change.node); break;
            case ChangeKind::Property:
                if (const auto it = behaviours.find(change.node); it != behaviours.end())
                    if (const Node* n = doc.node(change.node); n && n->script)
                        syncProperty(it->second, *n, change.key);
                break;
            default: break; // transforms, materials, …: the scripts read them when they run
            }
        }
    }

    void hotReload()
    {
        const ReloadReport report = runtime.reloadIfChanged();
        stats.reloaded += static_cast<int>(report.reloaded.size());
        for (const ScriptError& error : report.errors)
            scriptError(error, kNoNode);
        for (const ScriptId script : report.reloaded)
            for (auto& [id, b] : behaviours)
                if (b.script == script)
                    b.create_failed = false;
    }

    // Behaviours in document order (parents before children), so every frame runs them alike.
    std::vector<Behaviour*> ordered()
    {
        std::vector<Behaviour*> list;
        list.reserve(behaviours.size());
        doc.forEachNode([&](const Node& n) {
            if (const auto it = behaviours.find(n.id); it != behaviours.end())
                list.push_back(&it->second);
        });
        return list;
    }

    BehaviourFrameStats update(double dt)
    {
        const auto start = Clock::now();
        stats = {};
        ++frame;
        stats.frame = frame;
        time_s += dt;
        context.frame = frame;
        context.dt_s = dt;
        context.time_s = time_s;

        if (options.hot_reload)
            hotReload();
        followChanges();

        std::vector<BehaviourEvent> frame_events;
        bool lights_due = false;
        if (estimate_pending) {
            lua_detail::appendLightEvents(context.estimate, pending_estimate, frame_events);
            context.estimate = std::move(pending_estimate);
            context.has_estimate = true;
            estimate_pending = false;
            lights_due = !reported || lua_detail::lightsChanged(reported_estimate, context.estimate,
                                                                options.light_moved_deg, options.irradiance_change);
        }
        if (planes_pending) {
            lua_detail::appendPlaneEvents(context.planes, pending_planes, frame_events);
            context.planes = std::move(pending_planes);
            planes_pending = false;
        }
        for (BehaviourEvent& e : events)
            frame_events.push_back(std::move(e));
        events.clear();

        const std::vector<Behaviour*> list = ordered();
        for (Behaviour* b : list) {
            instantiate(*b);
            if (b->instance && !b->started) {
                b->started = true;
                call(*b, ScriptCallback::Start);
            }
        }
        if (lights_due) {
            reported_estimate = context.estimate;
            reported = true;
            const ScriptValue estimate(
                ScriptValue::Push([this](LuaCall& c) { lua_detail::pushEstimate(c, context, types); }));
            for (Behaviour* b : list)
                call(*b, ScriptCallback::LightsChanged, std::span<const ScriptValue>(&estimate, 1));
        }
        for (const BehaviourEvent& e : frame_events) {
            const ScriptValue event(ScriptValue::Push([&e](LuaCall& c) { lua_detail::pushEvent(c, e); }));
            for (Behaviour* b : list)
                call(*b, ScriptCallback::Event, std::span<const ScriptValue>(&event, 1));
            ++stats.events;
        }
        const ScriptValue step(dt);
        for (Behaviour* b : list)
            call(*b, ScriptCallback::Update, std::span<const ScriptValue>(&step, 1));

        for (Behaviour* b : list)
            if (b->instance) {
                ++stats.instances;
                if (runtime.paused(*b->instance))
                    ++stats.paused;
            }
        stats.total_ms = msSince(start);
        return stats;
    }

    SceneDocument& doc;
    BehaviourHostOptions options;
    lua_detail::BindingContext context;
    lua_detail::HandleTypes types;
    LuaRuntime runtime;
    int subscription = 0;
    std::vector<Change> changes;             // from the document since the last frame
    std::map<std::string, ScriptId> scripts; // by resolved file: nodes sharing a file share its chunk
    std::map<NodeId, Behaviour> behaviours;

    LightEstimate pending_estimate, reported_estimate; // the next one, and the one scripts last saw
    bool estimate_pending = false, reported = false;
    std::vector<TrackedPlane> pending_planes;
    bool planes_pending = false;
    std::vector<BehaviourEvent> events;

    std::vector<BehaviourLogEntry> log, errors;
    std::function<void(const BehaviourLogEntry&)> sink;
    BehaviourFrameStats stats;
    long long frame = 0;
    double time_s = 0.0;
};

BehaviourHost::BehaviourHost(SceneDocument& document, BehaviourHostOptions options)
    : impl_(std::make_unique<Impl>(document, std::move(options)))
{
}

BehaviourHost::~BehaviourHost() = default;

void BehaviourHost::setEstimate(const LightEstimate& estimate)
{
    impl_->pending_estimate = estimate;
    impl_->estimate_pending = true;
}

void BehaviourHost::setPlanes(std::vector<TrackedPlane> planes)
{
    impl_->pending_planes = std::move(planes);
    impl_->planes_pending = true;
}

void BehaviourHost::setRealMesh(Mesh mesh) { impl_->context.real_mesh = lua_detail::makeRealMesh(std::move(mesh)); }

void BehaviourHost::postEvent(BehaviourEvent event) { impl_->events.push_back(std::move(event)); }

BehaviourFrameStats BehaviourHost::update(double dt_seconds)
{
    if (!std::isfinite(dt_seconds) || dt_seconds < 0.0)
        throw Error("BehaviourHost::update: the frame step must be a finite number of seconds >= 0, got " +
                    std::to_string(dt_seconds));
    return impl_->update(dt_seconds);
}

const std::vector<BehaviourLogEntry>& BehaviourHost::log() const { return impl_->log; }
const std::vector<BehaviourLogEntry>& BehaviourHost::errors() const { return impl_->errors; }

void BehaviourHost::clearLog()
{
    impl_->log.clear();
    impl_->errors.clear();
}

void BehaviourHost::setLogSink(std::function<void(const BehaviourLogEntry&)> sink) { impl_->sink = std::move(sink); }

std::optional<InstanceId> BehaviourHost::instanceOf(NodeId node) const
{
    const auto it = impl_->behaviours.find(node);
    return it == impl_->behaviours.end() ? std::nullopt : it->second.instance;
}

bool BehaviourHost::paused(NodeId node) const
{
    const std::optional<InstanceId> instance = instanceOf(node);
    return instance && impl_->runtime.paused(*instance);
}

const BehaviourFrameStats& BehaviourHost::lastStats() const { return impl_->stats; }
double BehaviourHost::time() const { return impl_->time_s; }
LuaRuntime& BehaviourHost::runtime() { return impl_->runtime; }

} // namespace lumis
