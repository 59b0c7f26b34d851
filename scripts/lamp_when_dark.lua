-- lamp_when_dark.lua: switches a virtual lamp on when the room gets dark. The lamp (the `lamp`
-- node's virtual light, or this node's) goes on when the estimate's total irradiance falls
-- below `threshold`, and off again once it rises above threshold · (1 + hysteresis), so a
-- flickering estimate near the threshold does not flicker the lamp. Before the first estimate
-- the lamp is left as the scene has it.
local function lamp_of(self)
    if self.lamp then
        return nodes.get(self.lamp)
    end
    return self.node
end

return {
    properties = {
        threshold = { type = "number", default = 1.0, min = 0 },           -- total irradiance
        hysteresis = { type = "number", default = 0.2, min = 0, max = 10 }, -- relative
        lamp = { type = "node" },                                          -- none: this node
    },

    on_start = function(self)
        self.node = nodes.self()
    end,

    on_update = function(self)
        if estimate.get().state == "none" then
            return
        end
        local lamp = lamp_of(self)
        if not lamp then
            return
        end
        local light = lamp:light()
        local on = light ~= nil and light.enabled
        local total = estimate.total_irradiance()
        local want = on
        if total < self.threshold then
            want = true
        elseif total > self.threshold * (1 + self.hysteresis) then
            want = false
        end
        if want ~= on then
            lamp:set_light({ enabled = want })
            log.info(lamp:name(), want and "on" or "off", "at total irradiance", total)
        end
    end,
}
