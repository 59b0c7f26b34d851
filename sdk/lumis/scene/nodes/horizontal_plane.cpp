#include <lumis/scene/nodes/horizontal_plane.hpp>

#include <osg/Geometry>

namespace lumis {

osg::ref_ptr<osg::Geode> makeHorizontalPlane(double z, double size)
{
    const auto h = static_cast<float>(size / 2), zf = static_cast<float>(z);
    osg::ref_ptr<osg::Geometry> plane = new osg::Geometry;
    osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array, n = new osg::Vec3Array;
    for (const osg::Vec3& p : {osg::Vec3(-h, -h, zf), osg::Vec3(h, -h, zf), osg::Vec3(h, h, zf), osg::Vec3(-h, h, zf)}) {
        v->push_back(p);
        n->push_back({0.0f, 0.0f, 1.0f});
    }
    plane->setVertexArray(v);
    plane->setNormalArray(n, osg::Array::BIND_PER_VERTEX);
    plane->addPrimitiveSet(new osg::DrawArrays(GL_QUADS, 0, 4));
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(plane);
    return geode;
}

} // namespace lumis
