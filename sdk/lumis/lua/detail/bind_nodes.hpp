#pragma once
// The node bindings: the `nodes` library, the `node` handle (name, tree, transform, visibility,
// virtual light) and the `material` handle (the node's material parameters, set through the
// document's SetParameter so the schema's names and ranges are enforced).
#include <lumis/lua/detail/bind_context.hpp>
#include <lumis/lua/lua_runtime.hpp>

#include <glm/mat4x4.hpp>

namespace lumis::lua_detail {

struct HandleTypes {
    HandleType node, material, sh;
};

void registerNodeBindings(LuaRuntime& runtime, BindingContext& context, HandleTypes& types);

// The node's frame in its parent's: T · Rz · Ry · Rx · S (rotation about X, then Y, then Z).
glm::dmat4 localMatrix(const Transform& transform);
// The node's frame in the world (its parents' matrices applied).
glm::dmat4 worldMatrix(const SceneDocument& document, NodeId id);

} // namespace lumis::lua_detail
