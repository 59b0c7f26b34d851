#pragma once
// World lines and polygons drawn over the viewport's picture (the real mesh's wireframe, the
// planes' outlines), projected with the camera the picture was rendered with. They are clipped
// in clip space against the near plane and the four sides of the view (a small guard band past
// the edges), so a line passing behind the camera is cut where it crosses the near plane rather
// than wrapping around through infinity, and nothing projects to huge pixel coordinates.
#include <editor/core/view_camera.hpp>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <array>
#include <optional>
#include <vector>

namespace lumis::editor {

// How far past the viewport's edges lines are kept, as a fraction of its size (so a line's end
// does not stop visibly at the edge of the picture when the window is a little larger).
inline constexpr double kOverlayGuardBand = 0.05;

// The part of the segment in view, in viewport pixels (view_camera.hpp); nullopt when none is.
std::optional<std::array<glm::dvec2, 2>> projectSegment(const ViewCamera& camera, const glm::dvec3& a,
                                                        const glm::dvec3& b);

// The part of a convex world polygon in view, in viewport pixels (convex again: a polygon
// clipped by planes stays convex); empty when none of it is in view.
std::vector<glm::dvec2> projectConvexPolygon(const ViewCamera& camera, const std::vector<glm::dvec3>& polygon);

} // namespace lumis::editor
