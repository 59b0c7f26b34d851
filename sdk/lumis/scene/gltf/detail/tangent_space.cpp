#include <lumis/scene/gltf/detail/tangent_space.hpp>

#include <osg/PrimitiveSet>

#include <cmath>

namespace lumis {
namespace {

// Any unit vector perpendicular to n (n unit): crosses n with the axis it is least aligned to.
osg::Vec3 anyPerpendicular(const osg::Vec3& n) {
    const osg::Vec3 axis = std::fabs(n.x()) < 0.9f ? osg::Vec3(1.0f, 0.0f, 0.0f) : osg::Vec3(0.0f, 1.0f, 0.0f);
    osg::Vec3 t = axis ^ n;
    t.normalize();
    return t;
}

} // namespace

std::vector<Triangle> trianglesOf(unsigned gl_mode, const std::vector<std::uint32_t>& indices) {
    std::vector<Triangle> triangles;
    const std::size_t n = indices.size();
    if (gl_mode == osg::PrimitiveSet::TRIANGLES) {
        triangles.reserve(n / 3);
        for (std::size_t i = 0; i + 2 < n; i += 3) {
            triangles.push_back({indices[i], indices[i + 1], indices[i + 2]});
        }
    } else if (gl_mode == osg::PrimitiveSet::TRIANGLE_STRIP) {
        for (std::size_t i = 0; i + 2 < n; ++i) {
            if (i % 2 == 0) {
                triangles.push_back({indices[i], indices[i + 1], indices[i + 2]});
            } else {
                triangles.push_back({indices[i + 1], indices[i], indices[i + 2]});
            }
        }
    } else if (gl_mode == osg::PrimitiveSet::TRIANGLE_FAN) {
        for (std::size_t i = 1; i + 1 < n; ++i) {
            triangles.push_back({indices[0], indices[i], indices[i + 1]});
        }
    }
    return triangles;
}

osg::ref_ptr<osg::Vec3Array> computeSmoothNormals(const osg::Vec3Array& positions,
                                                  const std::vector<Triangle>& triangles) {
    osg::ref_ptr<osg::Vec3Array> normals = new osg::Vec3Array(positions.getNumElements());
    for (const Triangle& t : triangles) {
        // The cross product's length is twice the area: summing it weights faces by area.
        const osg::Vec3 face = (positions[t[1]] - positions[t[0]]) ^ (positions[t[2]] - positions[t[0]]);
        for (std::uint32_t v : t) (*normals)[v] += face;
    }
    for (osg::Vec3& n : *normals) {
        const float length = n.length();
        n = length > 0.0f && std::isfinite(length) ? n / length : osg::Vec3(0.0f, 0.0f, 1.0f);
    }
    return normals;
}

osg::ref_ptr<osg::Vec4Array> computeTangents(const osg::Vec3Array& positions,
                                             const osg::Vec3Array& normals,
                                             const osg::Vec2Array& uvs,
                                             const std::vector<Triangle>& triangles) {
    const std::size_t count = positions.size();
    std::vector<osg::Vec3> along_u(count), along_v(count);
    for (const Triangle& t : triangles) {
        const osg::Vec3 e1 = positions[t[1]] - positions[t[0]];
        const osg::Vec3 e2 = positions[t[2]] - positions[t[0]];
        const osg::Vec2 d1 = uvs[t[1]] - uvs[t[0]];
        const osg::Vec2 d2 = uvs[t[2]] - uvs[t[0]];
        const float det = d1.x() * d2.y() - d2.x() * d1.y();
        if (!(std::fabs(det) > 1e-20f) || !std::isfinite(det)) continue; // no UV direction here
        // Solve [e1 e2] = [dP/du dP/dv] [d1 d2] for the two surface derivatives; weighting by
        // the triangle's area in 3D (not in UV space) keeps tiny UV islands from dominating.
        const osg::Vec3 dp_du = (e1 * d2.y() - e2 * d1.y()) / det;
        const osg::Vec3 dp_dv = (e2 * d1.x() - e1 * d2.x()) / det;
        const float area = ((e1 ^ e2).length());
        const float lu = dp_du.length(), lv = dp_dv.length();
        for (std::uint32_t v : t) {
            if (lu > 0.0f) along_u[v] += dp_du * (area / lu);
            if (lv > 0.0f) along_v[v] += dp_dv * (area / lv);
        }
    }

    osg::ref_ptr<osg::Vec4Array> tangents = new osg::Vec4Array(positions.getNumElements());
    for (std::size_t i = 0; i < count; ++i) {
        const osg::Vec3& n = normals[i];
        osg::Vec3 t = along_u[i] - n * (n * along_u[i]); // Gram-Schmidt
        const float length = t.length();
        t = length > 1e-12f && std::isfinite(length) ? t / length : anyPerpendicular(n);
        // glTF: bitangent = cross(n, t) * w must point along −dP/dv.
        const float w = ((n ^ t) * along_v[i]) > 0.0f ? -1.0f : 1.0f;
        (*tangents)[i] = osg::Vec4(t, w);
    }
    return tangents;
}

} // namespace lumis
