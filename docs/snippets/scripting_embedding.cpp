// The embedding example of docs/scripting.md, compiled and run by the tests so that it cannot rot:
// an application runs a scene's behaviours as `lumis run` does — the document, a still estimate
// of its panorama, its floor plane, frames — and reads what the scripts did from the document.
// Usage: scripting_embedding SCENE MATERIALS FRAMES
#include <lumis/core/error.hpp>
#include <lumis/lua/behaviour_host.hpp>
#include <lumis/lua/behaviour_scene.hpp>
#include <lumis/scene/document/document_file.hpp>

#include <cstdio>
#include <string>

int main(int argc, char** argv)
{
    if (argc != 4) {
        std::fprintf(stderr, "usage: scripting_embedding SCENE MATERIALS FRAMES\n");
        return 2;
    }
    try {
        // [embed]
        lumis::SceneDocument doc = lumis::loadSceneDocument(argv[1], argv[2]);
        lumis::BehaviourHost host(doc); // one instance per node with a script
        host.setLogSink([](const lumis::BehaviourLogEntry& e) { std::printf("%s\n", e.describe().c_str()); });
        if (const auto estimate = lumis::stillEstimate(doc)) // live: FrameOutputs::estimate each frame
            host.setEstimate(*estimate);
        host.setPlanes(lumis::scenePlanes(doc)); // live: PlaneMap::planes()
        double lua_ms = 0;
        for (int frame = 0; frame < std::stoi(argv[3]); ++frame)
            lua_ms += host.update(1.0 / 30).lua_ms; // then render: a LiveArScene follows the document
        doc.forEachNode([](const lumis::Node& n) {
            const lumis::Transform& t = n.transform;
            std::printf("%-10s position (%.2f, %.2f, %.2f) rotation (%.1f, %.1f, %.1f)\n", n.name.c_str(), t.position.x,
                        t.position.y, t.position.z, t.rotation_deg.x, t.rotation_deg.y, t.rotation_deg.z);
        });
        std::printf("%zu errors, %.3f ms in Lua\n", host.errors().size(), lua_ms);
        // [embed]
    } catch (const lumis::Error& e) {
        std::fprintf(stderr, "scripting_embedding: %s\n", e.what());
        return 1;
    }
    return 0;
}
