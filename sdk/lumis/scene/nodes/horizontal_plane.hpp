#pragma once
// A square, horizontal plane (normal +Z) centred on the Z axis: the floor the catcher and the
// differential composite model.
#include <osg/Geode>
#include <osg/ref_ptr>

namespace lumis {

osg::ref_ptr<osg::Geode> makeHorizontalPlane(double z, double size);

} // namespace lumis
