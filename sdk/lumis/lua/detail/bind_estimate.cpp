#include <lumis/lua/detail/bind_estimate.hpp>

#include <lumis/core/error.hpp>
#include <lumis/lua/detail/bind_values.hpp>

#include <glm/geometric.hpp>

namespace lumis::lua_detail {

void pushLight(LuaCall& call, const Light& light)
{
    call.pushTable(0, 11);
    integerField(call, "id", light.id);
    pushVector(call, light.direction);
    call.setField("direction");
    field(call, "azimuth", light.azimuth_deg);
    field(call, "elevation", light.elevation_deg);
    pushColour(call, light.color);
    call.setField("colour");
    field(call, "intensity", light.intensity);
    field(call, "irradiance", light.irradiance);
    pushColour(call, light.irradiance_rgb);
    call.setField("irradiance_rgb");
    field(call, "softness", light.shadow_softness);
    field(call, "angular_radius", light.angular_radius_deg);
    field(call, "saturated", light.saturated);
}

namespace {

void pushLights(LuaCall& call, const std::vector<Light>& lights)
{
    call.pushTable(static_cast<int>(lights.size()), 0);
    for (std::size_t k = 0; k < lights.size(); ++k) {
        pushLight(call, lights[k]);
        call.setIndex(static_cast<std::int64_t>(k + 1));
    }
}

void pushMainLight(LuaCall& call, const LightEstimate& estimate)
{
    if (estimate.lights.empty())
        call.pushNil();
    else
        pushLight(call, estimate.lights.front()); // strongest first
}

const SphericalHarmonics& shOf(const BindingContext& ctx, const LuaCall& call, HandleType type)
{
    return call.handle(1, type) == kFullSh ? ctx.estimate.sh : ctx.estimate.ambient_sh;
}

glm::dvec3 unitArgument(const LuaCall& call, int index)
{
    const glm::dvec3 v = readVector(call, index);
    const double length = glm::length(v);
    if (!(length > 0.0))
        call.argumentError(index, "a non-zero direction expected");
    return v / length;
}

} // namespace

void pushEstimate(LuaCall& call, const BindingContext& ctx, const HandleTypes& types)
{
    const LightEstimate& e = ctx.estimate;
    call.pushTable(0, 7);
    pushLights(call, e.lights);
    call.setField("lights");
    pushMainLight(call, e);
    call.setField("main_light");
    field(call, "total_irradiance", e.total_irradiance);
    field(call, "state", ctx.has_estimate ? toString(e.state) : "none");
    field(call, "timestamp", e.timestamp_s);
    call.pushHandle(types.sh, kAmbientSh);
    call.setField("sh");
    call.pushHandle(types.sh, kFullSh);
    call.setField("full_sh");
}

void registerEstimateBindings(LuaRuntime& runtime, BindingContext& context, HandleTypes& types)
{
    BindingContext* c = &context;
    HandleTypes* t = &types;
    types.sh = runtime.registerHandleType(
        "sh",
        {
            {"irradiance",
             [c, t](LuaCall& call) { pushColour(call, shIrradiance(shOf(*c, call, t->sh), unitArgument(call, 2))); }},
            {"radiance",
             [c, t](LuaCall& call) { pushColour(call, shRadiance(shOf(*c, call, t->sh), unitArgument(call, 2))); }},
        });
    runtime.registerLibrary(
        "estimate",
        {
            {"get", [c, t](LuaCall& call) { pushEstimate(call, *c, *t); }},
            {"lights", [c](LuaCall& call) { pushLights(call, c->estimate.lights); }},
            {"main_light", [c](LuaCall& call) { pushMainLight(call, c->estimate); }},
            {"total_irradiance", [c](LuaCall& call) { call.pushNumber(c->estimate.total_irradiance); }},
            {"ready", [c](LuaCall& call) { call.pushBoolean(c->has_estimate && c->estimate.state == EstimateState::Ok); }},
            {"sh", [t](LuaCall& call) { call.pushHandle(t->sh, kAmbientSh); }},
        });
}

} // namespace lumis::lua_detail
