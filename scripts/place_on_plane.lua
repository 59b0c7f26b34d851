-- place_on_plane.lua: puts the node on the nearest horizontal surface facing up (a floor or a
-- table) that the planes detected, `height` above it: its position becomes the point of the
-- plane below it (the projection along the plane's normal) plus height along the normal. It
-- places the node at the start and again whenever a plane is found (once = true: only once).
-- The node's position is taken as a world position (a root node).
local function place(self)
    local node = self.node
    local p = node:position()
    local plane = planes.nearest(p, "horizontal_up")
    if not plane then
        return false
    end
    local n = plane.normal
    local along = n.x * p.x + n.y * p.y + n.z * p.z - plane.offset - self.height
    node:set_position({ x = p.x - along * n.x, y = p.y - along * n.y, z = p.z - along * n.z })
    self.placed_on = plane.id
    return true
end

return {
    properties = {
        height = { type = "number", default = 0, min = -100, max = 100 }, -- metres above the plane
        once = { type = "boolean", default = false },
    },

    on_start = function(self)
        self.node = nodes.self()
        place(self)
    end,

    on_event = function(self, event)
        if event.type == "plane_found" and not (self.once and self.placed_on) then
            place(self)
        end
    end,
}
