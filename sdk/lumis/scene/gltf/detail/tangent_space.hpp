#pragma once
// Per-vertex normals and tangent frames for indexed triangle meshes, in glTF's convention: the
// tangent points along +u, and the bitangent, cross(normal, tangent.xyz) * tangent.w, points
// along −v (glTF's v runs down the image, its normal maps use +Y up). The glTF loader fills in
// what an asset leaves out with these; they work on any mesh.
#include <osg/Array>
#include <osg/ref_ptr>

#include <array>
#include <cstdint>
#include <vector>

namespace lumis {

using Triangle = std::array<std::uint32_t, 3>; // vertex indices, counter-clockwise = front

// The triangles that a GL_TRIANGLES / GL_TRIANGLE_STRIP / GL_TRIANGLE_FAN index list draws, with
// the strip's alternate triangles flipped back to the common winding. Empty for other modes.
std::vector<Triangle> trianglesOf(unsigned gl_mode, const std::vector<std::uint32_t>& indices);

// Smooth per-vertex normals: area-weighted sum of the face normals of the triangles that share
// an index (vertices that are split in the index list stay split). Vertices that belong to no
// (non-degenerate) triangle get +Z.
osg::ref_ptr<osg::Vec3Array> computeSmoothNormals(const osg::Vec3Array& positions,
                                                  const std::vector<Triangle>& triangles);

// Per-vertex tangents (xyz unit, perpendicular to the normal; w = ±1 handedness): per-triangle
// dP/du and dP/dv accumulated per vertex, then Gram-Schmidt against the normal. Where the UVs
// give no direction (degenerate mapping), an arbitrary unit vector perpendicular to the normal.
// All arrays must hold as many elements as `positions`.
osg::ref_ptr<osg::Vec4Array> computeTangents(const osg::Vec3Array& positions,
                                             const osg::Vec3Array& normals,
                                             const osg::Vec2Array& uvs,
                                             const std::vector<Triangle>& triangles);

} // namespace lumis
