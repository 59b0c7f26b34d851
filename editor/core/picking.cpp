#include <editor/core/picking.hpp>

#include <lumis/core/spatial/ray_intersection.hpp>

#include <glm/geometric.hpp>
#include <osg/ComputeBoundsVisitor>
#include <osg/MatrixTransform>
#include <osgUtil/IntersectionVisitor>
#include <osgUtil/LineSegmentIntersector>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>

namespace lumis::editor {

std::optional<double> intersectRayAabb(const Ray& ray, const Aabb& box)
{
    return rayAabbDistance(ray.origin, ray.direction, box);
}

std::optional<double> intersectRayTriangle(const Ray& ray, const glm::dvec3& a, const glm::dvec3& b,
                                           const glm::dvec3& c)
{
    return rayTriangleDistance(ray.origin, ray.direction, a, b, c);
}

namespace {

// The matrix from the node's transform to the top of the graph (the document's world).
osg::Matrixd worldOf(osg::Node& node)
{
    const osg::MatrixList matrices = node.getWorldMatrices();
    return matrices.empty() ? osg::Matrixd::identity() : matrices.front();
}

void grow(Aabb& box, bool& any, const Aabb& more)
{
    if (!any) {
        box = more;
        any = true;
        return;
    }
    box.min = glm::min(box.min, more.min);
    box.max = glm::max(box.max, more.max);
}

} // namespace

std::optional<Aabb> modelWorldBounds(const SceneView& view, NodeId node)
{
    osg::Node* model = view.modelOf(node);
    osg::MatrixTransform* transform = view.transformOf(node);
    if (!model || !transform)
        return std::nullopt;
    osg::ComputeBoundsVisitor bounds;
    model->accept(bounds);
    const osg::BoundingBox& local = bounds.getBoundingBox();
    if (!local.valid())
        return std::nullopt;
    const osg::Matrixd world = worldOf(*transform);
    Aabb box;
    bool any = false;
    for (unsigned i = 0; i < 8; ++i) {
        const osg::Vec3d p = osg::Vec3d(local.corner(i)) * world;
        grow(box, any, Aabb{{p.x(), p.y(), p.z()}, {p.x(), p.y(), p.z()}});
    }
    return box;
}

std::optional<Aabb> subtreeWorldBounds(const SceneView& view, const SceneDocument& document, NodeId node)
{
    Aabb box;
    bool any = false;
    const std::function<void(NodeId)> visit = [&](NodeId id) {
        const Node* n = document.node(id);
        if (!n)
            return;
        if (const auto own = modelWorldBounds(view, id))
            grow(box, any, *own);
        for (NodeId child : n->children)
            visit(child);
    };
    visit(node);
    if (!any)
        return std::nullopt;
    return box;
}

std::optional<PickHit> pick(const SceneView& view, const SceneDocument& document, const Ray& ray, double max_distance)
{
    std::map<const osg::Node*, NodeId> owner;
    document.forEachNode([&](const Node& n) {
        if (const osg::MatrixTransform* t = view.transformOf(n.id))
            owner.emplace(t, n.id);
    });
    const glm::dvec3 end = ray.at(max_distance);
    osg::ref_ptr<osgUtil::LineSegmentIntersector> intersector = new osgUtil::LineSegmentIntersector(
        osg::Vec3d(ray.origin.x, ray.origin.y, ray.origin.z), osg::Vec3d(end.x, end.y, end.z));
    // Hidden nodes have node mask 0: the visitor's default traversal mask skips them.
    osgUtil::IntersectionVisitor visitor(intersector.get());
    view.virtualRoot()->accept(visitor);
    // Sorted nearest first; the first whose path reaches a document node's transform wins.
    for (const osgUtil::LineSegmentIntersector::Intersection& hit : intersector->getIntersections()) {
        for (auto it = hit.nodePath.rbegin(); it != hit.nodePath.rend(); ++it) {
            const auto found = owner.find(*it);
            if (found == owner.end())
                continue;
            const osg::Vec3d p = hit.getWorldIntersectPoint();
            PickHit out;
            out.node = found->second;
            out.point = {p.x(), p.y(), p.z()};
            out.distance = glm::length(out.point - ray.origin);
            return out;
        }
    }
    return std::nullopt;
}

} // namespace lumis::editor
