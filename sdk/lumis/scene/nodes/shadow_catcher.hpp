#pragma once
// The shadow catcher: a horizontal plane that is invisible except for the shadows the virtual
// objects cast on it (materials/shadow_catcher: black with the shadow's opacity as alpha, blended
// over what is behind — the video). For the differential composite the real floor is modelled
// with a lit material instead (docs/rendering.md).
#include <lumis/scene/materials/material_definition.hpp>

#include <osg/Geode>
#include <osg/ref_ptr>

namespace lumis {

// A size × size plane at height z (world, Z up), receiving shadows (kReceivesShadowMask), drawn
// with `catcher` (the shadow_catcher definition) in its SHADOWS variant, blended, after the
// opaque objects.
osg::ref_ptr<osg::Geode> makeShadowCatcher(const MaterialDefinition& catcher, double z, double size,
                                           double shadow_opacity = 1.0);

} // namespace lumis
