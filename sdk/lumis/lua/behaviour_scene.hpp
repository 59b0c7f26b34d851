#pragma once
// What a scene document itself gives its behaviours when no live detection runs (lumis run, an
// editor's play mode): its real floor and the planes of its real-scene mesh, the mesh itself,
// and a still light estimate of its panorama.
#include <lumis/core/geometry/mesh.hpp>
#include <lumis/core/geometry/plane_tracker.hpp>
#include <lumis/core/lights/light_estimate.hpp>
#include <lumis/scene/document/scene_document.hpp>

#include <optional>
#include <vector>

namespace lumis {

// The scene's planes: its catcher (the real floor z = catcher_z, catcher_size wide, centred on
// the origin) as plane 1 with role Floor, then the planes detectPlanes finds among the real
// mesh's vertices (ids 2, 3, …; a plane within 5° and 5 cm of the floor is the floor already).
std::vector<TrackedPlane> scenePlanes(const SceneDocument& document, const Mesh* real_mesh = nullptr);

// The scene's real_mesh, read (readMesh); nullopt when the scene names none. Throws lumis::Error
// naming the file when it cannot be read.
std::optional<Mesh> readSceneMesh(const SceneDocument& document);

// The light estimate of the scene's panorama as `lumis render` computes it: one FramePipeline
// run with FramePipelineOptions::stillFrame (full-resolution detection, no filter: untracked
// lights, id 0). nullopt when the scene names no panorama. Throws lumis::Error naming the file.
std::optional<LightEstimate> stillEstimate(const SceneDocument& document);

} // namespace lumis
