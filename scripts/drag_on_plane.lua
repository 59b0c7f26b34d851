-- drag_on_plane.lua: drag the node along the detected planes with the pointer. A press whose ray
-- (from the AR camera through the pointer) hits a plane within grab_radius of the node picks it
-- up; each move puts it where the ray now hits a plane, keeping the offset it was grabbed at;
-- the release drops it. Pointer positions are pixels of the AR camera's image.
local function hit_under(x, y)
    local origin, direction = camera.ray(x, y)
    return planes.raycast(origin, direction)
end

return {
    properties = {
        grab_radius = { type = "number", default = 0.3, min = 0, max = 100 }, -- metres, along the plane
        button = { type = "number", default = 0, min = 0, max = 16 },
    },

    on_start = function(self)
        self.node = nodes.self()
    end,

    on_event = function(self, event)
        if event.type ~= "pointer" or event.button ~= self.button then
            return
        end
        if event.kind == "down" then
            local hit = hit_under(event.x, event.y)
            if not hit then
                return
            end
            local p, n = self.node:position(), hit.normal
            local d = { x = p.x - hit.point.x, y = p.y - hit.point.y, z = p.z - hit.point.z }
            local along = d.x * n.x + d.y * n.y + d.z * n.z
            local sideways = math.sqrt(math.max(0, d.x * d.x + d.y * d.y + d.z * d.z - along * along))
            if sideways <= self.grab_radius then
                self.offset = d
            end
        elseif event.kind == "move" and self.offset then
            local hit = hit_under(event.x, event.y)
            if hit then
                local o = self.offset
                self.node:set_position({ x = hit.point.x + o.x, y = hit.point.y + o.y, z = hit.point.z + o.z })
            end
        elseif event.kind == "up" then
            self.offset = nil
        end
    end,
}
