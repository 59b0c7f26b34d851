#include <lumis/scene/nodes/shadowed_scene.hpp>

#include <osg/NodeCallback>
#include <osg/Uniform>
#include <osg/observer_ptr>
#include <osgShadow/ShadowSettings>
#include <osgShadow/ViewDependentShadowMap>

namespace lumis {
namespace {

// After the update traversal below (where the rig applies its pending estimate), points the shadow
// settings at the rig's main slot: light number k is slot k (LightRig).
class FollowMainLight : public osg::NodeCallback {
public:
    explicit FollowMainLight(LightRig* rig) : rig_(rig) {}

    void operator()(osg::Node* node, osg::NodeVisitor* nv) override
    {
        traverse(node, nv);
        osg::ref_ptr<LightRig> rig;
        if (!rig_.lock(rig))
            return;
        osgShadow::ShadowSettings* settings = static_cast<osgShadow::ShadowedScene*>(node)->getShadowSettings();
        if (settings && settings->getLightNum() != rig->mainSlot())
            settings->setLightNum(rig->mainSlot());
    }

private:
    osg::observer_ptr<LightRig> rig_;
};

} // namespace

osg::ref_ptr<osgShadow::ShadowedScene> makeShadowedScene(LightRig* rig, int map_size)
{
    osg::ref_ptr<osgShadow::ShadowSettings> settings = new osgShadow::ShadowSettings;
    settings->setShaderHint(osgShadow::ShadowSettings::NO_SHADERS);
    settings->setBaseShadowTextureUnit(kShadowTextureUnit);
    const auto size = static_cast<short>(map_size);
    settings->setTextureSize(osg::Vec2s(size, size));
    settings->setCastsShadowTraversalMask(kCastsShadowMask);
    settings->setReceivesShadowTraversalMask(kReceivesShadowMask);
    settings->setNumShadowMapsPerLight(1); // common.glsl samples kShadowMapSampler only
    settings->setLightNum(rig ? rig->mainSlot() : -1);

    osg::ref_ptr<osgShadow::ShadowedScene> scene = new osgShadow::ShadowedScene;
    scene->setName("lumis ShadowedScene");
    scene->setShadowSettings(settings.get());
    scene->setShadowTechnique(new osgShadow::ViewDependentShadowMap);
    scene->getOrCreateStateSet()->addUniform(new osg::Uniform(kShadowMapSampler, static_cast<int>(kShadowTextureUnit)));
    if (rig) {
        scene->addChild(rig);
        scene->addUpdateCallback(new FollowMainLight(rig));
    }
    return scene;
}

} // namespace lumis
