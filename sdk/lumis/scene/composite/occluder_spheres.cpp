#include <lumis/scene/composite/occluder_spheres.hpp>

#include <lumis/scene/materials/shader_interface.hpp>

#include <osg/Geode>
#include <osg/Geometry>
#include <osg/NodeVisitor>
#include <osg/StateSet>
#include <osg/Transform>
#include <osg/Uniform>

#include <algorithm>
#include <cmath>
#include <string>

namespace lumis {
namespace {

// The albedo the nearest state on the path gives the leaf: its material's u_albedo, or a glTF
// model's u_base_color; 0.5 when neither is found.
double albedoOn(const osg::NodePath& path)
{
    const std::string albedo = std::string(kParameterUniformPrefix) + "albedo";
    for (auto it = path.rbegin(); it != path.rend(); ++it) {
        const osg::StateSet* state = (*it)->getStateSet();
        if (!state)
            continue;
        osg::Vec3 rgb;
        osg::Vec4 rgba;
        if (const osg::Uniform* u = state->getUniform(albedo); u && u->get(rgb))
            return 0.2126 * rgb.x() + 0.7152 * rgb.y() + 0.0722 * rgb.z();
        if (const osg::Uniform* u = state->getUniform(kBaseColorUniform); u && u->get(rgba))
            return 0.2126 * rgba.x() + 0.7152 * rgba.y() + 0.0722 * rgba.z();
    }
    return 0.5;
}

// OSG's bounds are spheres around bounding boxes (a sphere's is √3 too large): the sphere around
// the vertices' box centre through the farthest vertex instead.
osg::BoundingSphere tightSphere(const osg::Geode& geode)
{
    osg::BoundingBox box;
    for (unsigned i = 0; i < geode.getNumDrawables(); ++i)
        if (const osg::Geometry* g = geode.getDrawable(i)->asGeometry())
            if (const auto* v = dynamic_cast<const osg::Vec3Array*>(g->getVertexArray()))
                for (const osg::Vec3& p : *v)
                    box.expandBy(p);
    if (!box.valid())
        return geode.getBound();
    const osg::Vec3 centre = box.center();
    float radius2 = 0.0f;
    for (unsigned i = 0; i < geode.getNumDrawables(); ++i)
        if (const osg::Geometry* g = geode.getDrawable(i)->asGeometry())
            if (const auto* v = dynamic_cast<const osg::Vec3Array*>(g->getVertexArray()))
                for (const osg::Vec3& p : *v)
                    radius2 = std::max(radius2, (p - centre).length2());
    return {centre, std::sqrt(radius2)};
}

class CollectSpheres : public osg::NodeVisitor {
public:
    CollectSpheres() : osg::NodeVisitor(TRAVERSE_ACTIVE_CHILDREN) {}

    void apply(osg::Geode& geode) override
    {
        const osg::BoundingSphere local = tightSphere(geode);
        if (!local.valid() || local.radius() <= 0.0f)
            return;
        const osg::Matrix world = osg::computeLocalToWorld(getNodePath());
        const osg::Vec3d centre = osg::Vec3d(local.center()) * world;
        // The largest axis scale bounds the transformed radius.
        const double scale = std::max({osg::Vec3d(world(0, 0), world(0, 1), world(0, 2)).length(),
                                       osg::Vec3d(world(1, 0), world(1, 1), world(1, 2)).length(),
                                       osg::Vec3d(world(2, 0), world(2, 1), world(2, 2)).length()});
        OccluderSphere s;
        s.centre = {centre.x(), centre.y(), centre.z()};
        s.radius = local.radius() * scale;
        s.albedo = albedoOn(getNodePath());
        if (std::isfinite(s.radius) && std::isfinite(centre.x()) && std::isfinite(centre.y()) && std::isfinite(centre.z()))
            spheres.push_back(s);
    }

    std::vector<OccluderSphere> spheres;
};

} // namespace

std::vector<OccluderSphere> occluderSpheres(osg::Node& root, std::size_t max)
{
    CollectSpheres collect;
    root.accept(collect);
    std::vector<OccluderSphere>& s = collect.spheres;
    std::stable_sort(s.begin(), s.end(), [](const OccluderSphere& a, const OccluderSphere& b) { return a.radius > b.radius; });
    if (s.size() > max)
        s.resize(max);
    return s;
}

void setOccluderUniforms(osg::StateSet& state, const std::vector<OccluderSphere>& spheres)
{
    osg::Uniform* count = state.getUniform(kOccluderCountUniform);
    osg::Uniform* sphere = state.getUniform(kOccluderUniform);
    osg::Uniform* albedo = state.getUniform(kOccluderAlbedoUniform);
    if (!count || !sphere || !albedo) {
        count = new osg::Uniform(kOccluderCountUniform, 0);
        sphere = new osg::Uniform(osg::Uniform::FLOAT_VEC4, kOccluderUniform, kMaxOccluders);
        albedo = new osg::Uniform(osg::Uniform::FLOAT, kOccluderAlbedoUniform, kMaxOccluders);
        for (osg::Uniform* u : {count, sphere, albedo}) {
            u->setDataVariance(osg::Object::DYNAMIC);
            state.addUniform(u);
        }
    }
    const auto n = static_cast<int>(std::min(spheres.size(), static_cast<std::size_t>(kMaxOccluders)));
    count->set(n);
    for (int i = 0; i < kMaxOccluders; ++i) {
        const auto k = static_cast<unsigned>(i);
        if (i < n) {
            const OccluderSphere& s = spheres[k];
            sphere->setElement(k, osg::Vec4(static_cast<float>(s.centre.x), static_cast<float>(s.centre.y),
                                            static_cast<float>(s.centre.z), static_cast<float>(s.radius)));
            albedo->setElement(k, static_cast<float>(s.albedo));
        } else {
            sphere->setElement(k, osg::Vec4());
            albedo->setElement(k, 0.0f);
        }
    }
}

} // namespace lumis
