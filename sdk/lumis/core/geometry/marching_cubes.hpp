#pragma once
// The zero level set of a sparse signed distance field as a welded triangle mesh, CCW seen from
// outside (positive distance). Each cube is split into the 6 tetrahedra of the Kuhn triangulation
// (marching tetrahedra): neighbouring cubes split their shared face along the same diagonal, so
// ambiguous faces are decided the same way from both sides and the surface has no cracks, with no
// case table to get wrong. Vertices are shared through an edge-indexed map. A cube with a corner
// that is missing or under `min_weight` gets no triangles: unseen parts stay holes.
#include <lumis/core/geometry/mesh.hpp>
#include <lumis/core/geometry/signed_distance.hpp>

#include <cstddef>

namespace lumis {

struct SurfaceOptions {
    float min_weight = 0.25f; // corners with less weight are not trusted
};

struct SurfaceReport {
    std::size_t cells_meshed = 0;  // cubes that produced triangles
    std::size_t cells_skipped = 0; // cubes the surface seems to cross, left out for a missing or
                                   // untrusted corner (where holes come from)
};

Mesh extractSurface(const SparseSdf& sdf, const SurfaceOptions& options = {}, SurfaceReport* report = nullptr);

} // namespace lumis
