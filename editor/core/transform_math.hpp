#pragma once
// A document Transform as a matrix and back: position, rotation about X then Y then Z (degrees),
// scale, composed as the scene view does (M = T · Rz · Ry · Rx · S, column vectors), and a node's
// world matrix through its parents.
#include <lumis/scene/document/scene_document.hpp>

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>

namespace lumis::editor {

glm::dmat4 localMatrix(const Transform& transform);
glm::dmat3 rotationMatrix(const glm::dvec3& rotation_deg);
// The XYZ angles (degrees) of a rotation matrix; at the gimbal lock (Y = ±90°) X takes it all.
glm::dvec3 eulerDegrees(const glm::dmat3& rotation);
// The node's parents' matrices times its own; the identity for kNoNode. Throws lumis::Error for
// an id the document lacks.
glm::dmat4 worldMatrix(const SceneDocument& document, NodeId node);
glm::dmat4 parentWorldMatrix(const SceneDocument& document, NodeId node);
// Position, rotation and scale of a matrix without shear (scales clamped to > 0). A shear (a
// rotated child of a non-uniformly scaled parent) has no exact Transform: the nearest is given.
Transform decompose(const glm::dmat4& matrix);

} // namespace lumis::editor
