#pragma once
// Every scene binding a behaviour gets (docs/scripting.md, "API reference"), registered into a
// LuaRuntime before its first script: nodes and materials (bind_nodes), the light estimate
// (bind_estimate), planes, the real-scene mesh and the AR camera (bind_planes), time and log.
#include <lumis/lua/behaviour_event.hpp>
#include <lumis/lua/detail/bind_estimate.hpp>
#include <lumis/lua/detail/bind_nodes.hpp>

namespace lumis::lua_detail {

void registerSceneBindings(LuaRuntime& runtime, BindingContext& context, HandleTypes& types);

// `planes`, `mesh` and `camera`.
void registerPlaneBindings(LuaRuntime& runtime, BindingContext& context);
// `time` and `log`.
void registerTimeAndLogBindings(LuaRuntime& runtime, BindingContext& context);

// {id, normal, offset, centre, extent = {x, y}, role, type}
void pushPlane(LuaCall& call, const TrackedPlane& plane);

// The event table on_event receives (behaviour_event.hpp).
void pushEvent(LuaCall& call, const BehaviourEvent& event);

const char* planeRoleName(PlaneRole role); // "floor", "ceiling", "table", "wall", "other"
const char* planeTypeName(PlaneType type); // "horizontal_up", "horizontal_down", "vertical", "other"

} // namespace lumis::lua_detail
