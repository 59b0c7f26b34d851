#pragma once
// What a scene consumes from the frame pipeline. Scene nodes declare their needs (the scene
// layer collects them from the materials in use), and the pipeline runs a stage only when some
// declared output depends on it: no cube map without a material that samples the environment,
// no local sample for an object out of view, no marker tracking without a registered camera.
#include <lumis/core/spatial/aabb.hpp>

#include <vector>

namespace lumis {

struct LocalSampleRequest {
    int object_id = 0;
    Aabb bounds;   // world-space box of the object (metres)
};

struct PipelineDemand {
    bool lights = false;             // direct lights (light rig, shadows)
    bool ambient_sh = false;         // diffuse ambient as SH (the ambient part when `lights` is set)
    bool environment = false;        // a sharp radiance cube map (mirror reflection, refraction)
    bool glossy_environment = false; // the prefiltered mip chain (rough reflections); implies a cube
    bool ar_frame = false;           // the AR camera image itself (video background, composite)
    bool camera_pose = false;        // the AR camera's pose (registering virtual and real)
    std::vector<LocalSampleRequest> local_samples; // objects lit by the image around them

    // Adds another consumer's needs (a local-sample request for an id already present
    // replaces its box).
    PipelineDemand& operator|=(const PipelineDemand& other);
    bool any() const;
};

} // namespace lumis
