#include <editor/core/transform_math.hpp>

#include <lumis/core/error.hpp>

#include <glm/geometric.hpp>
#include <glm/gtc/constants.hpp>
#include <glm/matrix.hpp>

#include <algorithm>
#include <cmath>

namespace lumis::editor {

namespace {

constexpr double kDeg = glm::pi<double>() / 180.0;

glm::dmat3 axisRotation(int axis, double radians)
{
    const double c = std::cos(radians), s = std::sin(radians);
    glm::dmat3 r(1.0);
    const int i = (axis + 1) % 3, j = (axis + 2) % 3; // the plane the axis turns: X turns Y→Z
    r[i][i] = c;
    r[i][j] = s;
    r[j][i] = -s;
    r[j][j] = c;
    return r;
}

} // namespace

glm::dmat3 rotationMatrix(const glm::dvec3& rotation_deg)
{
    // About X first, then Y, then Z (the scene view's osg::Matrixd::rotate order).
    return axisRotation(2, rotation_deg.z * kDeg) * axisRotation(1, rotation_deg.y * kDeg) *
           axisRotation(0, rotation_deg.x * kDeg);
}

glm::dvec3 eulerDegrees(const glm::dmat3& r)
{
    // r = Rz(c) Ry(b) Rx(a); glm is r[column][row].
    const double sb = std::clamp(-r[0][2], -1.0, 1.0);
    double a = 0.0, b = std::asin(sb), c = 0.0;
    if (std::abs(sb) < 1.0 - 1e-12) {
        a = std::atan2(r[1][2], r[2][2]);
        c = std::atan2(r[0][1], r[0][0]);
    } else if (sb > 0.0) { // b = +90°: only a − c is defined
        a = std::atan2(r[1][0], r[2][0]);
    } else { // b = −90°: only a + c is defined
        a = std::atan2(-r[1][0], -r[2][0]);
    }
    return glm::dvec3(a, b, c) / kDeg;
}

glm::dmat4 localMatrix(const Transform& t)
{
    const glm::dmat3 r = rotationMatrix(t.rotation_deg);
    glm::dmat4 m(1.0);
    for (int c = 0; c < 3; ++c)
        m[c] = glm::dvec4(r[c] * t.scale[c], 0.0);
    m[3] = glm::dvec4(t.position, 1.0);
    return m;
}

glm::dmat4 parentWorldMatrix(const SceneDocument& document, NodeId node)
{
    if (node == kNoNode)
        return glm::dmat4(1.0);
    const Node* n = document.node(node);
    if (!n)
        throw Error("node " + std::to_string(node) + " is not in the document");
    return worldMatrix(document, n->parent);
}

glm::dmat4 worldMatrix(const SceneDocument& document, NodeId node)
{
    glm::dmat4 m(1.0);
    for (NodeId id = node; id != kNoNode;) {
        const Node* n = document.node(id);
        if (!n)
            throw Error("node " + std::to_string(id) + " is not in the document");
        m = localMatrix(n->transform) * m;
        id = n->parent;
    }
    return m;
}

Transform decompose(const glm::dmat4& m)
{
    Transform t;
    t.position = glm::dvec3(m[3]);
    const glm::dvec3 c0(m[0]), c1(m[1]), c2(m[2]);
    constexpr double kMinScale = 1e-9;
    // Gram-Schmidt: the rotation nearest the columns when a parent's uneven scale sheared them.
    glm::dvec3 x = glm::length(c0) > kMinScale ? glm::normalize(c0) : glm::dvec3(1, 0, 0);
    glm::dvec3 y = c1 - glm::dot(c1, x) * x;
    if (glm::length(y) > kMinScale)
        y = glm::normalize(y);
    else // the second column is gone or along the first: any perpendicular keeps the rotation proper
        y = glm::normalize(glm::cross(std::abs(x.z) < 0.9 ? glm::dvec3(0, 0, 1) : glm::dvec3(1, 0, 0), x));
    glm::dvec3 z = glm::cross(x, y);
    t.scale = glm::dvec3(std::max(glm::length(c0), kMinScale), std::max(std::abs(glm::dot(c1, y)), kMinScale),
                         std::max(std::abs(glm::dot(c2, z)), kMinScale));
    t.rotation_deg = eulerDegrees(glm::dmat3(x, y, z));
    return t;
}

} // namespace lumis::editor
