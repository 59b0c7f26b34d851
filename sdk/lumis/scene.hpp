#pragma once
// Everything lumis::scene offers in one include: OpenSceneGraph nodes for the live estimate,
// materials, glTF, offscreen rendering and compositing, AR scene files. Includes <lumis/core.hpp>.
// tests/api/check_public_headers.py keeps this list equal to the installed headers.
#include <lumis/core.hpp>
#include <lumis/scene/ar/ar_scene.hpp>
#include <lumis/scene/ar/ar_scene_document.hpp>
#include <lumis/scene/composite/ar_compositor.hpp>
#include <lumis/scene/composite/occluder_spheres.hpp>
#include <lumis/scene/composite/receiver_region.hpp>
#include <lumis/scene/document/commands.hpp>
#include <lumis/scene/document/document_file.hpp>
#include <lumis/scene/document/scene_document.hpp>
#include <lumis/scene/gltf/gltf_loader.hpp>
#include <lumis/scene/gltf/gltf_mesh_writer.hpp>
#include <lumis/scene/live/live_ar_scene.hpp>
#include <lumis/scene/live/still_frame.hpp>
#include <lumis/scene/materials/material_definition.hpp>
#include <lumis/scene/materials/material_program.hpp>
#include <lumis/scene/materials/shader_interface.hpp>
#include <lumis/scene/nodes/environment_probe.hpp>
#include <lumis/scene/nodes/horizontal_plane.hpp>
#include <lumis/scene/nodes/light_rig.hpp>
#include <lumis/scene/nodes/local_probe.hpp>
#include <lumis/scene/nodes/real_scene_mesh.hpp>
#include <lumis/scene/nodes/shadow_catcher.hpp>
#include <lumis/scene/nodes/shadow_maps.hpp>
#include <lumis/scene/nodes/video_background.hpp>
#include <lumis/scene/render/offscreen_renderer.hpp>
#include <lumis/scene/render/pinhole_projection.hpp>
#include <lumis/scene/view/scene_view.hpp>
#include <lumis/scene/view/virtual_lights.hpp>
