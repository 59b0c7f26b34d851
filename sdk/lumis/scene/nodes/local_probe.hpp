#pragma once
// An object's local sample (the AR image around it, lumis/core/environment/local_sample.hpp) as a live
// texture for the materials' IBL_LOCAL mode (u_local_sample). update() copies into the same image.
#include <lumis/core/environment/local_sample.hpp>
#include <lumis/scene/materials/shader_interface.hpp>

#include <osg/StateSet>
#include <osg/Texture2D>
#include <osg/Uniform>

namespace lumis {

class LocalProbe {
public:
    explicit LocalProbe(unsigned texture_unit = kLocalSampleTextureUnit);

    // Float RGB (linear) or 8-bit RGB (sRGB) samples. Nothing (nullptr) keeps the last one.
    void update(const LocalSample* sample);
    void apply(osg::StateSet& state) const; // on the object's StateSet

    osg::Texture2D* texture() const { return texture_.get(); }

private:
    unsigned unit_;
    osg::ref_ptr<osg::Texture2D> texture_;
    osg::ref_ptr<osg::Image> image_;
    osg::ref_ptr<osg::Uniform> sampler_;
};

} // namespace lumis
