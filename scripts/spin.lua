-- spin.lua: turns the node about the world's up axis (Z) at a constant rate — a turntable, a
-- rotating sign. Its rotation about Z after t seconds is (start + speed · t) mod 360.
return {
    properties = {
        speed = { type = "number", default = 45, min = -3600, max = 3600 }, -- degrees per second
    },

    on_start = function(self)
        self.node = nodes.self()
    end,

    on_update = function(self, dt)
        local r = self.node:rotation()
        r.z = (r.z + self.speed * dt) % 360
        self.node:set_rotation(r)
    end,
}
