#pragma once
// The events a behaviour's on_event(self, event) receives (docs/scripting.md): input the
// application posts (pointer, key) and what the host derives from successive estimates and plane
// lists (a plane found or lost, a light on or off). In Lua an event is a table:
//
//   {type = "pointer", kind = "down"|"move"|"up", x = px, y = px, button = 0}  -- AR image pixels
//   {type = "key", kind = "down"|"up", key = "space"}
//   {type = "plane_found"|"plane_lost", plane = {id, normal, offset, centre, extent, role, type}}
//   {type = "light_on"|"light_off", light = {id, direction, colour, intensity, …}}
//
// A lost plane or a light that went off comes with its last known values.
#include <lumis/core/geometry/plane_tracker.hpp>
#include <lumis/core/lights/light_estimate.hpp>

#include <string>

namespace lumis {

enum class BehaviourEventType { Pointer, Key, PlaneFound, PlaneLost, LightOn, LightOff };
enum class PointerKind { Down, Move, Up };

// "pointer", "key", "plane_found", "plane_lost", "light_on", "light_off".
const char* behaviourEventTypeName(BehaviourEventType type);

struct BehaviourEvent {
    BehaviourEventType type = BehaviourEventType::Pointer;
    // Pointer: where, in the AR camera image's pixel coordinates (camera.ray(x, y) turns them into
    // a ray), and which button (0 = primary, or a touch).
    PointerKind pointer = PointerKind::Down;
    double x = 0.0, y = 0.0;
    int button = 0;
    // Key: its name as the application gives it ("a", "space", "left"), pressed or released.
    std::string key;
    bool key_down = true;
    // PlaneFound / PlaneLost, LightOn / LightOff.
    TrackedPlane plane;
    Light light;

    static BehaviourEvent pointerEvent(PointerKind kind, double x, double y, int button = 0);
    static BehaviourEvent keyEvent(std::string key, bool down);
};

} // namespace lumis
