#pragma once
// Prefiltered specular environment: a mip chain of the cube map convolved with the GGX lobe of
// increasing roughness (split-sum approximation, n = v = r), for glossy materials
// (docs/environment.md gives the roughness ↔ Blinn-Phong exponent mapping and the cost).
#include <lumis/core/environment/cube_map.hpp>

#include <vector>

namespace lumis {

struct SpecularPrefilterOptions {
    int levels = 5;        // level k has size base >> k and roughness k / (levels − 1)
    int samples = 16;      // GGX importance samples per texel (filtered: each reads a source mip
                           // matched to its solid angle, so few samples suffice)
};

struct PrefilteredCubeMap {
    std::vector<CubeMap> levels;     // levels[0] is the radiance cube itself (roughness 0)
    std::vector<double> roughness;   // perceptual roughness r of each level; GGX α = r²

    // Blinn-Phong exponent whose lobe matches GGX of roughness r: n = 2 / α² − 2.
    static double blinnPhongExponent(double roughness);
};

class SpecularPrefilter {
public:
    // Builds the chain from a float cube map (CV_32FC3 faces) whose size is a power of two
    // ≥ 2^(levels−1). Buffers are reused between calls. Work is split across OpenCV's thread
    // pool. Throws lumis::Error for an unsuitable cube or options.
    void build(const CubeMap& radiance, const SpecularPrefilterOptions& options, PrefilteredCubeMap& out);

private:
    std::vector<CubeMap> source_mips_; // box-filtered copies of the radiance cube, 1× … 1×1
};

} // namespace lumis
