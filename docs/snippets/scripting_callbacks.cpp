// The callbacks example of docs/scripting.md, compiled and run by the tests so that it cannot rot:
// one script with every callback, run by a BehaviourHost on a document built in code, with what
// each callback printed. Usage: scripting_callbacks FOLDER (a writable folder for the script)
#include <lumis/lua/behaviour_host.hpp>
#include <lumis/scene/document/commands.hpp>

#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

// [script]
constexpr const char* kLamp = R"(-- lamp.lua: every callback, each printing what it got
return {
    properties = {
        speed = { type = "number", default = 90, min = 0, max = 720 }, -- degrees per second
    },
    on_start = function(self)
        self.node = nodes.self()
        self.turned = 0
        print("start", self.node:name(), "speed", self.speed)
    end,
    on_update = function(self, dt)
        local r = self.node:rotation()
        r.z = (r.z + self.speed * dt) % 360
        self.node:set_rotation(r)
        self.turned = self.turned + self.speed * dt
    end,
    on_lights_changed = function(self, estimate)
        local main = estimate.main_light
        print("lights", #estimate.lights, "main", main.id, "elevation", main.elevation)
        local e = estimate.sh:irradiance({ x = 0, y = 0, z = 1 })
        print(string.format("irradiance from above %.3f %.3f %.3f", e.r, e.g, e.b))
    end,
    on_event = function(self, event)
        if event.type == "pointer" then
            print("pointer", event.kind, event.x, event.y)
        elseif event.type == "light_on" then
            print("light on", event.light.id)
        end
    end,
    on_reload = function(self, old_state)
        print("reloaded; turned so far", old_state.turned)
    end,
    on_destroy = function(self)
        print("destroyed after turning", self.turned)
    end,
}
)";
// [script]

} // namespace

int main(int argc, char** argv)
{
    if (argc != 2) {
        std::fprintf(stderr, "usage: scripting_callbacks FOLDER\n");
        return 2;
    }
    try {
        const std::filesystem::path folder = argv[1];
        std::filesystem::create_directories(folder);
        std::ofstream(folder / "lamp.lua") << kLamp;
        // [host]
        lumis::SceneDocument doc;
        doc.setFile((folder / "scene.json").string()); // script paths are relative to the scene's folder
        lumis::Node lamp;
        lamp.name = "lamp";
        lamp.script = lumis::ScriptComponent{"lamp.lua", {{"speed", 45.0}}};
        lumis::AddNode add(lamp);
        doc.apply(add);

        lumis::BehaviourHost host(doc);
        host.setLogSink([](const lumis::BehaviourLogEntry& e) { std::printf("%s\n", e.describe().c_str()); });
        host.update(1.0 / 30); // on_start, then on_update

        lumis::LightEstimate estimate; // normally FrameOutputs::estimate, every frame
        lumis::Light light;
        light.id = 1;
        light.elevation_deg = 60;
        estimate.lights = {light};
        estimate.ambient_sh.coefficients[0] = glm::dvec3(0.5);
        host.setEstimate(estimate);
        host.postEvent(lumis::BehaviourEvent::pointerEvent(lumis::PointerKind::Down, 320, 240));
        host.update(1.0 / 30); // on_lights_changed, on_event (light_on, pointer), on_update

        std::ofstream(folder / "lamp.lua") << kLamp << "-- edited\n"; // hot reload on the next frame
        std::filesystem::last_write_time(folder / "lamp.lua",
                                         std::filesystem::last_write_time(folder / "lamp.lua") + std::chrono::seconds(1));
        host.update(1.0 / 30); // on_reload, on_update

        lumis::SetProperty faster(add.id(), "speed", 90.0); // an edit in the document reaches self.speed
        doc.apply(faster);
        host.update(1.0 / 30);
        std::printf("rotation %.2f degrees\n", doc.node(add.id())->transform.rotation_deg.z); // 3 × 1.5 + 3

        lumis::RemoveNode remove(add.id());
        doc.apply(remove);
        const lumis::BehaviourFrameStats stats = host.update(1.0 / 30); // on_destroy
        std::printf("%zu errors; last frame: %d callbacks, %.3f ms in Lua\n", host.errors().size(), stats.callbacks,
                    stats.lua_ms);
        // [host]
    } catch (const std::exception& e) { // lumis::Error, or the folder that cannot be written
        std::fprintf(stderr, "scripting_callbacks: %s\n", e.what());
        return 1;
    }
    return 0;
}
