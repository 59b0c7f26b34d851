#pragma once
// Three random draws in a fixed order. `glm::dvec3(d(rng), d(rng), d(rng))` leaves the order to
// the compiler (gcc draws z first, clang x first), so a test's random scene, and the bounds tuned
// on it, changed with the compiler: the clang sanitizer build saw other points than the gcc
// Release build. This draws z, then y, then x: the order the gcc builds have always used.
#include <glm/vec3.hpp>

namespace lumis::test {

template <typename Draw>
glm::dvec3 drawVec3(Draw&& draw)
{
    const double z = draw();
    const double y = draw();
    const double x = draw();
    return {x, y, z};
}

} // namespace lumis::test
