#pragma once
// The virtual objects as the ambient occlusion sees them (materials/shaders/occlusion.glsl): the
// world bounding sphere of each drawn leaf (Geode) with its albedo. Spheres are cheap enough to
// evaluate per fragment in closed form and cover a compact object well; a long thin object is
// over-covered (its sphere is larger than it).
#include <glm/vec3.hpp>

#include <cstddef>
#include <vector>

namespace osg {
class Node;
class StateSet;
} // namespace osg

namespace lumis {

struct OccluderSphere {
    glm::dvec3 centre{0.0};
    double radius = 0.0;
    double albedo = 0.5; // luminance of the nearest u_albedo (or glTF u_base_color) above the leaf
};

// The spheres of the leaves under `root` that are switched on (node masks), largest first, at
// most `max` (the smaller ones beyond it are left out). Empty leaves have no sphere.
std::vector<OccluderSphere> occluderSpheres(osg::Node& root, std::size_t max);

// u_occluder_count, u_occluder and u_occluder_albedo (shader_interface.hpp) on `state`, made
// on first use and then updated in place.
void setOccluderUniforms(osg::StateSet& state, const std::vector<OccluderSphere>& spheres);

} // namespace lumis
