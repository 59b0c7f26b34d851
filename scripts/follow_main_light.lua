-- follow_main_light.lua: turns the node's front (its local +Y axis) towards the room's main
-- light — a sundial's gnomon, a virtual lamp shade that faces the real lamp. The rotation that
-- does it is {x = elevation, y = 0, z = -azimuth} (about X, then Y, then Z). With a turn rate,
-- each axis moves at most turn_rate · dt degrees per frame (about Z the short way round).
local function angle_towards(from, to, step)
    local delta = (to - from + 180) % 360 - 180
    if step <= 0 or math.abs(delta) <= step then
        return to
    end
    return from + (delta > 0 and step or -step)
end

return {
    properties = {
        turn_rate = { type = "number", default = 0, min = 0, max = 3600 }, -- degrees per second; 0: at once
    },

    on_start = function(self)
        self.node = nodes.self()
        self.light = estimate.main_light()
    end,

    on_lights_changed = function(self, est)
        self.light = est.main_light
    end,

    on_update = function(self, dt)
        local light = self.light
        if not light then
            return
        end
        local r = self.node:rotation()
        local step = self.turn_rate * dt
        r.x = angle_towards(r.x, light.elevation, step)
        r.y = angle_towards(r.y, 0, step)
        r.z = angle_towards(r.z, -light.azimuth, step)
        self.node:set_rotation(r)
    end,
}
