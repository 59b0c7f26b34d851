#pragma once
// Everything lumis::lua offers in one include: the sandboxed Lua 5.4 runtime of node behaviours,
// its limits and errors, script properties, the binding façade and the behaviour host that binds
// scenes to scripts. Includes <lumis/scene.hpp>.
// tests/api/check_public_headers.py keeps this list equal to the installed headers.
#include <lumis/scene.hpp>
#include <lumis/lua/behaviour_event.hpp>
#include <lumis/lua/behaviour_host.hpp>
#include <lumis/lua/behaviour_scene.hpp>
#include <lumis/lua/lua_call.hpp>
#include <lumis/lua/lua_runtime.hpp>
#include <lumis/lua/sandbox_limits.hpp>
#include <lumis/lua/script_error.hpp>
#include <lumis/lua/script_properties.hpp>
