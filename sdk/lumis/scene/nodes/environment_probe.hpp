#pragma once
// The environment cube map (and its prefiltered specular mips) as a live osg::TextureCubeMap for
// the material library (u_environment, u_environment_max_lod; materials/shaders/common.glsl).
// update() copies new faces into the same images (no reallocation while the size is unchanged).
#include <lumis/core/environment/cube_map.hpp>
#include <lumis/core/environment/specular_prefilter.hpp>
#include <lumis/scene/materials/shader_interface.hpp>

#include <osg/StateSet>
#include <osg/TextureCubeMap>
#include <osg/Uniform>

#include <array>

namespace lumis {

class EnvironmentProbe {
public:
    explicit EnvironmentProbe(unsigned texture_unit = kEnvironmentTextureUnit);

    // A float cube map (CV_32FC3 faces), with or without its prefiltered chain (levels[0] is the
    // cube itself). Throws lumis::Error for 8-bit faces or mismatched levels.
    void update(const CubeMap& cube, const PrefilteredCubeMap* prefiltered = nullptr);

    // Binds the texture and the uniforms on `state` (typically the scene root).
    void apply(osg::StateSet& state) const;

    osg::TextureCubeMap* texture() const { return texture_.get(); }
    int levels() const { return levels_; }

private:
    unsigned unit_;
    osg::ref_ptr<osg::TextureCubeMap> texture_;
    std::array<osg::ref_ptr<osg::Image>, kCubeFaces> images_;
    osg::ref_ptr<osg::Uniform> sampler_, max_lod_;
    int size_ = 0, levels_ = 0;
};

} // namespace lumis
