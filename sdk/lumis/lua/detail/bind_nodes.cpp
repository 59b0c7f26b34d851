#include <lumis/lua/detail/bind_nodes.hpp>

#include <lumis/core/error.hpp>
#include <lumis/lua/detail/bind_values.hpp>
#include <lumis/scene/document/commands.hpp>

#include <lua.hpp>

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace lumis::lua_detail {

glm::dmat4 localMatrix(const Transform& t)
{
    const glm::dvec3 r = glm::radians(t.rotation_deg);
    glm::dmat4 m = glm::translate(glm::dmat4(1.0), t.position);
    m = glm::rotate(m, r.z, glm::dvec3(0, 0, 1));
    m = glm::rotate(m, r.y, glm::dvec3(0, 1, 0));
    m = glm::rotate(m, r.x, glm::dvec3(1, 0, 0));
    return glm::scale(m, t.scale);
}

glm::dmat4 worldMatrix(const SceneDocument& document, NodeId id)
{
    glm::dmat4 m(1.0);
    for (const Node* n = document.node(id); n; n = document.node(n->parent))
        m = localMatrix(n->transform) * m;
    return m;
}

namespace {

// The node a handle names, looked up now: a removed node is an error the script sees.
const Node& nodeOf(const BindingContext& ctx, const LuaCall& call, std::uint64_t id)
{
    if (const Node* n = ctx.doc().node(id))
        return *n;
    if (id != kNoNode && id < ctx.doc().nextId())
        throw Error(call.functionName() + ": node " + std::to_string(id) +
                    " no longer exists (it was removed from the scene); check nodes.get(id) before using a kept handle");
    throw Error(call.functionName() + ": the scene has no node " + std::to_string(id));
}

const Node& handleNode(const BindingContext& ctx, const LuaCall& call, HandleType type)
{
    return nodeOf(ctx, call, call.handle(1, type));
}

// Runs a document command; its refusal (the schema's ranges, an unknown name) becomes the
// script's error, named after the binding.
void applyCommand(BindingContext& ctx, const LuaCall& call, Command&& command)
{
    try {
        ctx.doc().apply(command);
    } catch (const Error& e) {
        throw Error(call.functionName() + ": " + e.what());
    }
}

void pushNodeOrNil(LuaCall& call, const HandleTypes& types, const Node* node)
{
    if (node)
        call.pushHandle(types.node, node->id);
    else
        call.pushNil();
}

void pushNodeArray(LuaCall& call, const HandleTypes& types, const std::vector<NodeId>& ids)
{
    call.pushTable(static_cast<int>(ids.size()), 0);
    for (std::size_t k = 0; k < ids.size(); ++k) {
        call.pushHandle(types.node, ids[k]);
        call.setIndex(static_cast<std::int64_t>(k + 1));
    }
}

// A node id argument: an integer, or a node handle.
std::optional<NodeId> optionalNodeId(const LuaCall& call, int index, const HandleTypes& types)
{
    if (call.isNil(index))
        return std::nullopt;
    if (call.isHandle(index, types.node))
        return call.handle(index, types.node);
    const std::int64_t id = call.integer(index);
    if (id <= 0)
        return std::nullopt;
    return static_cast<NodeId>(id);
}

// ---- Virtual lights as tables

const char* lightKindName(VirtualLightKind kind)
{
    switch (kind) {
    case VirtualLightKind::Directional: return "directional";
    case VirtualLightKind::Point: return "point";
    case VirtualLightKind::Spot: return "spot";
    }
    return "point";
}

void pushLight(LuaCall& call, const VirtualLightComponent& light)
{
    call.pushTable(0, 6);
    field(call, "kind", lightKindName(light.kind));
    pushColour(call, light.colour.rgb);
    call.setField("colour");
    field(call, "intensity", light.intensity);
    field(call, "range", light.range);
    field(call, "spot_angle", light.spot_angle_deg);
    field(call, "enabled", light.enabled);
}

// t[key] of the table at `index` without metamethods; the value is left on the stack.
int rawField(const LuaCall& call, int index, const char* key)
{
    lua_State* L = call.state();
    lua_pushstring(L, key);
    return lua_rawget(L, index);
}

// Fields of a set_light table that are present change; the rest keep the light's values.
VirtualLightComponent updatedLight(const LuaCall& call, VirtualLightComponent light)
{
    if (!call.isTable(2))
        call.argumentError(2, "a table of light fields expected (kind, colour, intensity, range, spot_angle, enabled)");
    lua_State* L = call.state();
    std::optional<std::string> kind;
    std::optional<bool> enabled;
    bool bad_kind = false, bad_enabled = false;
    if (const int type = rawField(call, 2, "kind"); type == LUA_TSTRING)
        kind = lua_tostring(L, -1);
    else
        bad_kind = type != LUA_TNIL;
    lua_pop(L, 1);
    if (const int type = rawField(call, 2, "enabled"); type == LUA_TBOOLEAN)
        enabled = lua_toboolean(L, -1) != 0;
    else
        bad_enabled = type != LUA_TNIL;
    lua_pop(L, 1);
    if (bad_kind)
        call.argumentError(2, "field 'kind' must be \"point\", \"spot\" or \"directional\"");
    if (bad_enabled)
        call.argumentError(2, "field 'enabled' must be a boolean");
    if (kind) {
        if (*kind == "point")
            light.kind = VirtualLightKind::Point;
        else if (*kind == "spot")
            light.kind = VirtualLightKind::Spot;
        else if (*kind == "directional")
            light.kind = VirtualLightKind::Directional;
        else
            call.argumentError(2, "field 'kind' must be \"point\", \"spot\" or \"directional\", got \"" +
                                      kind->substr(0, 40) + "\"");
    }
    if (enabled)
        light.enabled = *enabled;
    if (const auto v = call.numberField(2, "intensity"))
        light.intensity = *v;
    if (const auto v = call.numberField(2, "range"))
        light.range = *v;
    if (const auto v = call.numberField(2, "spot_angle"))
        light.spot_angle_deg = *v;
    const int colour_type = rawField(call, 2, "colour");
    std::optional<glm::dvec3> rgb;
    if (colour_type == LUA_TTABLE) {
        const int colour = lua_gettop(L);
        double c[3] = {0, 0, 0};
        int found = 0;
        for (int k = 0; k < 3; ++k) {
            const char key[2] = {"rgb"[k], 0};
            if (rawField(call, colour, key) != LUA_TNUMBER) {
                lua_pop(L, 1);
                lua_rawgeti(L, colour, k + 1);
            }
            if (lua_type(L, -1) == LUA_TNUMBER) {
                c[k] = lua_tonumber(L, -1);
                ++found;
            }
            lua_pop(L, 1);
        }
        if (found == 3)
            rgb = glm::dvec3(c[0], c[1], c[2]);
    }
    lua_pop(L, 1);
    if (colour_type != LUA_TNIL && !rgb)
        call.argumentError(2, "field 'colour' must be {r=, g=, b=} or an array of three numbers");
    if (rgb)
        light.colour.rgb = *rgb;
    return light;
}

// ---- Material parameters

const MaterialDefinition& materialOf(const BindingContext& ctx, const LuaCall& call, const Node& node)
{
    if (!node.material)
        throw Error(call.functionName() + ": " + describeNode(node.id, node.name) + " has no material");
    const auto it = ctx.doc().materials().find(node.material->name);
    if (it == ctx.doc().materials().end())
        throw Error(call.functionName() + ": " + describeNode(node.id, node.name) + "'s material '" +
                    node.material->name + "' is not in the material library");
    return it->second;
}

const MaterialParameter& parameterOf(const LuaCall& call, const Node& node, const MaterialDefinition& material,
                                     const std::string& name)
{
    if (const MaterialParameter* p = material.find(name))
        return *p;
    std::string known;
    for (const MaterialParameter& p : material.parameters)
        known += (known.empty() ? "" : ", ") + p.name;
    throw Error(call.functionName() + ": material '" + material.name + "' of " + describeNode(node.id, node.name) +
                " has no parameter '" + name.substr(0, 80) + "' (its parameters: " + (known.empty() ? "none" : known) + ")");
}

void pushParameter(LuaCall& call, const MaterialParameter& p, const std::vector<double>& values)
{
    const auto at = [&](std::size_t k) { return k < values.size() ? values[k] : 0.0; };
    switch (p.type) {
    case ParameterType::Float:
    case ParameterType::Int: call.pushNumber(at(0)); return;
    case ParameterType::Bool: call.pushBoolean(at(0) != 0.0); return;
    case ParameterType::Color: pushColour(call, {at(0), at(1), at(2)}); return;
    case ParameterType::Vec3: pushVector(call, {at(0), at(1), at(2)}); return;
    }
}

std::vector<double> readParameter(const LuaCall& call, int index, const MaterialParameter& p)
{
    switch (p.type) {
    case ParameterType::Float:
    case ParameterType::Int: return {call.number(index)};
    case ParameterType::Bool: return {call.boolean(index) ? 1.0 : 0.0};
    case ParameterType::Color:
    case ParameterType::Vec3: {
        const glm::dvec3 v = readVector(call, index);
        return {v.x, v.y, v.z};
    }
    }
    return {};
}

std::vector<double> currentParameter(const Node& node, const MaterialParameter& p)
{
    const auto it = node.material->parameters.find(p.name);
    if (it != node.material->parameters.end())
        return it->second;
    const glm::dvec4& v = p.default_value.value;
    if (p.type == ParameterType::Color || p.type == ParameterType::Vec3)
        return {v.x, v.y, v.z};
    return {v.x};
}

// ---- Registration

std::vector<LuaFunction> nodesLibrary(BindingContext& ctx, const HandleTypes& types)
{
    BindingContext* c = &ctx;
    const HandleTypes* t = &types;
    return {
        {"self",
         [c, t](LuaCall& call) {
        const NodeId running = c->runningNode();
        if (running == kNoNode)
            throw Error(call.functionName() + ": no node's callback is running (at a script's top level there is none)");
        call.pushHandle(t->node, running);
         }},
        {"find", [c, t](LuaCall& call) { pushNodeOrNil(call, *t, c->doc().findByName(call.string(1))); }},
        {"get",
         [c, t](LuaCall& call) {
        const std::optional<NodeId> id = optionalNodeId(call, 1, *t);
        pushNodeOrNil(call, *t, id ? c->doc().node(*id) : nullptr);
         }},
        {"roots", [c, t](LuaCall& call) { pushNodeArray(call, *t, c->doc().roots()); }},
        };
}

std::vector<LuaFunction> nodeMethods(BindingContext& ctx, const HandleTypes& types)
{
    BindingContext* c = &ctx;
    const HandleTypes* t = &types;
    const auto node = [c, t](const LuaCall& call) -> const Node& { return handleNode(*c, call, t->node); };
    // A transform setter: reads the vector, changes one part and applies SetTransform.
    const auto setter = [c, node](glm::dvec3 Transform::*part) {
        return [c, node, part](LuaCall& call) {
            const Node& n = node(call);
            Transform transform = n.transform;
            transform.*part = readVector(call, 2);
            applyCommand(*c, call, SetTransform(n.id, transform));
        };
    };
    const auto getter = [node](glm::dvec3 Transform::*part) {
        return [node, part](LuaCall& call) { pushVector(call, node(call).transform.*part); };
    };
    return {
        // The id needs no lookup: a script may still name a removed node (in on_destroy, in a log).
        {"id", [t](LuaCall& call) { call.pushInteger(static_cast<std::int64_t>(call.handle(1, t->node))); }},
        {"name", [node](LuaCall& call) { call.pushString(node(call).name); }},
        {"exists", [c, t](LuaCall& call) { call.pushBoolean(c->doc().node(call.handle(1, t->node)) != nullptr); }},
        {"parent", [c, t, node](LuaCall& call) { pushNodeOrNil(call, *t, c->doc().node(node(call).parent)); }},
        {"children", [t, node](LuaCall& call) { pushNodeArray(call, *t, node(call).children); }},
        {"position", getter(&Transform::position)},
        {"set_position", setter(&Transform::position)},
        {"rotation", getter(&Transform::rotation_deg)},
        {"set_rotation", setter(&Transform::rotation_deg)},
        {"scale", getter(&Transform::scale)},
        {"set_scale", setter(&Transform::scale)},
        {"world_position",
         [c, node](LuaCall& call) {
        const glm::dmat4 m = worldMatrix(c->doc(), node(call).id);
        pushVector(call, glm::dvec3(m[3]));
         }},
        {"visible", [node](LuaCall& call) { call.pushBoolean(node(call).visible); }},
        {"set_visible",
         [c, node](LuaCall& call) {
        const Node& n = node(call);
        applyCommand(*c, call, SetVisible(n.id, call.boolean(2)));
         }},
        {"material",
         [t, node](LuaCall& call) {
        const Node& n = node(call);
        if (n.material)
            call.pushHandle(t->material, n.id);
        else
            call.pushNil();
         }},
        {"light",
         [node](LuaCall& call) {
        const Node& n = node(call);
        if (n.light)
            pushLight(call, *n.light);
        else
            call.pushNil();
         }},
        {"set_light",
         [c, node](LuaCall& call) {
        const Node& n = node(call);
        const VirtualLightComponent light = updatedLight(call, n.light.value_or(VirtualLightComponent{}));
        applyCommand(*c, call, SetLight(n.id, light));
         }},
        };
}

std::vector<LuaFunction> materialMethods(BindingContext& ctx, const HandleTypes& types)
{
    BindingContext* c = &ctx;
    const HandleTypes* t = &types;
    const auto node = [c, t](const LuaCall& call) -> const Node& {
        const Node& n = handleNode(*c, call, t->material);
        materialOf(*c, call, n); // the material may have been removed since the handle was made
        return n;
    };
    return {
        {"name", [node](LuaCall& call) { call.pushString(node(call).material->name); }},
        {"node", [t, node](LuaCall& call) { call.pushHandle(t->node, node(call).id); }},
        {"parameters",
         [c, node](LuaCall& call) {
        const MaterialDefinition& m = materialOf(*c, call, node(call));
        call.pushTable(static_cast<int>(m.parameters.size()), 0);
        for (std::size_t k = 0; k < m.parameters.size(); ++k) {
            call.pushString(m.parameters[k].name);
            call.setIndex(static_cast<std::int64_t>(k + 1));
        }
         }},
        {"get",
         [c, node](LuaCall& call) {
        const Node& n = node(call);
        const MaterialParameter& p = parameterOf(call, n, materialOf(*c, call, n), std::string(call.string(2)));
        pushParameter(call, p, currentParameter(n, p));
         }},
        {"set",
         [c, node](LuaCall& call) {
        const Node& n = node(call);
        const MaterialParameter& p = parameterOf(call, n, materialOf(*c, call, n), std::string(call.string(2)));
        applyCommand(*c, call, SetParameter(n.id, p.name, readParameter(call, 3, p)));
         }},
        {"reset",
         [c, node](LuaCall& call) {
        const Node& n = node(call);
        const MaterialParameter& p = parameterOf(call, n, materialOf(*c, call, n), std::string(call.string(2)));
        applyCommand(*c, call, SetParameter(n.id, p.name, std::nullopt));
         }},
        };
}

} // namespace

void registerNodeBindings(LuaRuntime& runtime, BindingContext& context, HandleTypes& types)
{
    types.node = runtime.registerHandleType("node", nodeMethods(context, types));
    types.material = runtime.registerHandleType("material", materialMethods(context, types));
    runtime.registerLibrary("nodes", nodesLibrary(context, types));
}

} // namespace lumis::lua_detail
