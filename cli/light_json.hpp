#pragma once
// A light as JSON, in the one schema of docs/lights.md: `lumis lights --json`, every frame of
// `lumis live` and the estimate `lumis render` writes next to its frame all use it.
#include <nlohmann/json_fwd.hpp>

namespace lumis {
struct Light;
struct RejectedLight;
} // namespace lumis

namespace lumis::cli {

// Every field of the light; "id" is the tracker's id (0 = not tracked), "polarization" only
// when it was measured; "placement" (none, pinned, mesh, plane), "distance_m" (0 for none) and
// "position" ([x, y, z] world metres, null for none) say where it is.
nlohmann::json lightJson(const Light& light);
// The light's fields, with "reason" and "detail".
nlohmann::json rejectedLightJson(const RejectedLight& rejected);

} // namespace lumis::cli
