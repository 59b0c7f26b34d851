#pragma once
// What is under a pixel: the pointer's ray (view_camera.hpp) against the drawn models. Closed-
// form ray tests against boxes and triangles, the world bounds of a node's model, and the pick
// over a SceneView's graph (osgUtil::LineSegmentIntersector over the real triangles, hidden
// nodes skipped; each hit mapped to its document node through SceneView::transformOf).
#include <editor/core/view_camera.hpp>

#include <lumis/core/spatial/aabb.hpp>
#include <lumis/scene/document/scene_document.hpp>
#include <lumis/scene/view/scene_view.hpp>

#include <glm/vec3.hpp>

#include <optional>

namespace lumis::editor {

struct PickHit {
    NodeId node = kNoNode;
    double distance = 0.0; // along the ray, metres
    glm::dvec3 point{0.0}; // world
};

// Entry distance of the ray into the box (0 when it starts inside); nullopt when it misses.
std::optional<double> intersectRayAabb(const Ray& ray, const Aabb& box);
// Distance to the triangle (either side); nullopt when it misses or the ray lies in its plane.
std::optional<double> intersectRayTriangle(const Ray& ray, const glm::dvec3& a, const glm::dvec3& b,
                                           const glm::dvec3& c);

// The world-space box of the node's own model (not its children), from the view's graph;
// nullopt when the node has no model (or an empty one).
std::optional<Aabb> modelWorldBounds(const SceneView& view, NodeId node);
// The box of the node's model and of every model below it; nullopt when there is none.
std::optional<Aabb> subtreeWorldBounds(const SceneView& view, const SceneDocument& document, NodeId node);

// The nearest node whose model the ray hits (its triangles), among visible nodes; nullopt when
// it hits none. `max_distance` bounds the search (metres).
std::optional<PickHit> pick(const SceneView& view, const SceneDocument& document, const Ray& ray,
                            double max_distance = 1000.0);

} // namespace lumis::editor
