#pragma once
// An axis-aligned box in world space (metres): the bounds of a virtual object that local samples
// and the pipeline's visibility test use.
#include <glm/vec3.hpp>

namespace lumis {

struct Aabb {
    glm::dvec3 min{0.0}, max{0.0};
};

} // namespace lumis
