#include <lumis/lua/behaviour_event.hpp>

#include <lumis/lua/detail/bind_scene.hpp>
#include <lumis/lua/detail/bind_values.hpp>

#include <utility>

namespace lumis {

const char* behaviourEventTypeName(BehaviourEventType type)
{
    switch (type) {
    case BehaviourEventType::Pointer: return "pointer";
    case BehaviourEventType::Key: return "key";
    case BehaviourEventType::PlaneFound: return "plane_found";
    case BehaviourEventType::PlaneLost: return "plane_lost";
    case BehaviourEventType::LightOn: return "light_on";
    case BehaviourEventType::LightOff: return "light_off";
    }
    return "pointer";
}

BehaviourEvent BehaviourEvent::pointerEvent(PointerKind kind, double x, double y, int button)
{
    BehaviourEvent e;
    e.type = BehaviourEventType::Pointer;
    e.pointer = kind;
    e.x = x;
    e.y = y;
    e.button = button;
    return e;
}

BehaviourEvent BehaviourEvent::keyEvent(std::string key, bool down)
{
    BehaviourEvent e;
    e.type = BehaviourEventType::Key;
    e.key = std::move(key);
    e.key_down = down;
    return e;
}

namespace lua_detail {

void pushEvent(LuaCall& call, const BehaviourEvent& event)
{
    call.pushTable(0, 6);
    field(call, "type", behaviourEventTypeName(event.type));
    switch (event.type) {
    case BehaviourEventType::Pointer:
        field(call, "kind",
              event.pointer == PointerKind::Down   ? "down"
              : event.pointer == PointerKind::Move ? "move"
                                                   : "up");
        field(call, "x", event.x);
        field(call, "y", event.y);
        integerField(call, "button", event.button);
        break;
    case BehaviourEventType::Key:
        field(call, "kind", event.key_down ? "down" : "up");
        field(call, "key", event.key);
        break;
    case BehaviourEventType::PlaneFound:
    case BehaviourEventType::PlaneLost:
        pushPlane(call, event.plane);
        call.setField("plane");
        break;
    case BehaviourEventType::LightOn:
    case BehaviourEventType::LightOff:
        pushLight(call, event.light);
        call.setField("light");
        break;
    }
}

} // namespace lua_detail
} // namespace lumis
