#include <editor/core/picking.hpp>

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
    // Slabs; a direction component of 0 is inside its slab or misses it.
    double t_near = 0.0, t_far = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 3; ++i) {
        const double o = ray.origin[i], d = ray.direction[i];
        if (std::abs(d) < 1e-300) {
            if (o < box.min[i] || o > box.max[i])
                return std::nullopt;
            continue;
        }
        double t0 = (box.min[i] - o) / d, t1 = (box.max[i] - o) / d;
        if (t0 > t1)
            std::swap(t0, t1);
        t_near = std::max(t_near, t0);
        t_far = std::min(t_far, t1);
        if (t_near > t_far)
            return std::nullopt;
    }
    return t_near;
}

std::optional<double> intersectRayTriangle(const Ray& ray, const glm::dvec3& a, const glm::dvec3& b,
                                           const glm::dvec3& c)
{
    // Möller–Trumbore.
    const glm::dvec3 e1 = b - a, e2 = c - a;
    const glm::dvec3 p = glm::cross(ray.direction, e2);
    const double det = glm::dot(e1, p);
    const double scale = glm::length(e1) * glm::length(e2);
    if (!(std::abs(det) > 1e-12 * scale))
        return std::nullopt; // parallel to the plane, or a degenerate triangle
    const double inv = 1.0 / det;
    const glm::dvec3 s = ray.origin - a;
    const double u = glm::dot(s, p) * inv;
    if (u < 0.0 || u > 1.0)
        return std::nullopt;
    const glm::dvec3 q = glm::cross(s, e1);
    const double v = glm::dot(ray.direction, q) * inv;
    if (v < 0.0 || u + v > 1.0)
        return std::nullopt;
    const double t = glm::dot(e2, q) * inv;
    if (t < 0.0)
        return std::nullopt;
    return t;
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
