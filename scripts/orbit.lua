-- orbit.lua: moves the node on a horizontal circle around a centre — another node (`centre`)
-- or the point where the node started — turning its front (local +Y) towards the centre: a
-- virtual camera rig, a satellite. After t seconds the node is at
--   centre + (radius · cos a, radius · sin a, height),  a = start_angle + speed · t (degrees)
-- with rotation about Z of a + 90 (its +Y then points at the centre).
return {
    properties = {
        centre = { type = "node" },                                         -- none: the start position
        radius = { type = "number", default = 1, min = 0, max = 1000 },     -- metres
        speed = { type = "number", default = 30, min = -3600, max = 3600 }, -- degrees per second, counter-clockwise from above
        start_angle = { type = "number", default = 0 },                     -- degrees from +X
        height = { type = "number", default = 0, min = -1000, max = 1000 }, -- metres above the centre
    },

    on_start = function(self)
        self.node = nodes.self()
        self.origin = self.node:position()
        self.angle = self.start_angle
    end,

    on_update = function(self, dt)
        self.angle = (self.angle + self.speed * dt) % 360
        local c = self.origin
        if self.centre then
            local centre = nodes.get(self.centre)
            if centre then
                c = centre:world_position()
            end
        end
        local a = math.rad(self.angle)
        self.node:set_position({
            x = c.x + self.radius * math.cos(a),
            y = c.y + self.radius * math.sin(a),
            z = c.z + self.height,
        })
        local r = self.node:rotation()
        r.z = (self.angle + 90) % 360
        self.node:set_rotation(r)
    end,

    on_reload = function(self, old)
        self.angle = old.angle or self.start_angle
    end,
}
