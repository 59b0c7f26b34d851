#include <lumis/scene/nodes/shadow_catcher.hpp>

#include <lumis/scene/materials/material_program.hpp>
#include <lumis/scene/nodes/horizontal_plane.hpp>
#include <lumis/scene/nodes/shadow_maps.hpp>

#include <osg/BlendFunc>

namespace lumis {

osg::ref_ptr<osg::Geode> makeShadowCatcher(const MaterialDefinition& catcher, double z, double size, double shadow_opacity)
{
    osg::ref_ptr<osg::Geode> geode = makeHorizontalPlane(z, size);
    geode->setName("lumis ShadowCatcher");
    geode->setNodeMask(kReceivesShadowMask);
    osg::StateSet* state = geode->getOrCreateStateSet();
    state->setAttributeAndModes(buildProgram(catcher, {"SHADOWS"}));
    applyParameters(*state, catcher, resolveParameters(catcher, {{"shadow_opacity", {shadow_opacity}}}, "shadow catcher"));
    state->setAttributeAndModes(new osg::BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA));
    state->setRenderingHint(osg::StateSet::TRANSPARENT_BIN);
    return geode;
}

} // namespace lumis
