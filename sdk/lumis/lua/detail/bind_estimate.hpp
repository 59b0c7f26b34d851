#pragma once
// The light estimate, read-only: the `estimate` library, the tables of lights and of the whole
// estimate (what on_lights_changed receives), and the `sh` handle whose irradiance(normal)
// evaluates the estimate's ambient SH.
#include <lumis/lua/detail/bind_nodes.hpp>

namespace lumis::lua_detail {

// Registers the `sh` handle type and the `estimate` library.
void registerEstimateBindings(LuaRuntime& runtime, BindingContext& context, HandleTypes& types);

// {id, direction, azimuth, elevation, colour, intensity, irradiance, irradiance_rgb, softness,
//  angular_radius, saturated}
void pushLight(LuaCall& call, const Light& light);
// {lights = {…}, main_light = light or nil, total_irradiance, state, timestamp, sh, full_sh}
void pushEstimate(LuaCall& call, const BindingContext& context, const HandleTypes& types);

// The sh handle's ids: the estimate's ambient SH (its lights removed) and the whole map's.
inline constexpr std::uint64_t kAmbientSh = 0;
inline constexpr std::uint64_t kFullSh = 1;

} // namespace lumis::lua_detail
