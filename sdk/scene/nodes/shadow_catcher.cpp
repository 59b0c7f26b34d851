#include "scene/nodes/shadow_catcher.hpp"

#include "scene/materials/material_program.hpp"
#include "scene/nodes/shadowed_scene.hpp"

#include <osg/BlendFunc>
#include <osg/Geometry>

namespace lumis {

osg::ref_ptr<osg::Geode> makeShadowCatcher(const MaterialDefinition& catcher, double z, double size, double shadow_opacity)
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
    geode->setName("lumis ShadowCatcher");
    geode->addDrawable(plane);
    geode->setNodeMask(kReceivesShadowMask);
    osg::StateSet* state = geode->getOrCreateStateSet();
    state->setAttributeAndModes(buildProgram(catcher, {"SHADOWS"}));
    applyParameters(*state, catcher, resolveParameters(catcher, {{"shadow_opacity", {shadow_opacity}}}, "shadow catcher"));
    state->setAttributeAndModes(new osg::BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA));
    state->setRenderingHint(osg::StateSet::TRANSPARENT_BIN);
    return geode;
}

} // namespace lumis
