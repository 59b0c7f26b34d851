#pragma once
// What changed between two estimates or two plane lists, as the behaviour host reports it to
// scripts: whether on_lights_changed is due, and the light_on/light_off, plane_found/plane_lost
// events. Lights are matched by their tracker id; an untracked light (id 0, a one-shot
// detection) by its place in the list.
#include <lumis/lua/behaviour_event.hpp>

#include <vector>

namespace lumis::lua_detail {

// True when a light appeared or disappeared, one moved by more than `moved_deg`, or the total
// irradiance changed by more than `irradiance_change` (relative to the earlier one).
bool lightsChanged(const LightEstimate& before, const LightEstimate& now, double moved_deg, double irradiance_change);

// light_off for each light of `before` that `now` lacks (with its last values), then light_on
// for each new one, appended to `events`.
void appendLightEvents(const LightEstimate& before, const LightEstimate& now, std::vector<BehaviourEvent>& events);
// plane_lost, then plane_found, by plane id.
void appendPlaneEvents(const std::vector<TrackedPlane>& before, const std::vector<TrackedPlane>& now,
                       std::vector<BehaviourEvent>& events);

} // namespace lumis::lua_detail
