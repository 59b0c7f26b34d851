#pragma once
// Shadows from every light of a LightRig that matters: an osg::Group that goes under the rig,
// with the scene under it. Each update it picks the rig slots that cast (a light's share
// E_k ÷ (Σ E + E_sh(up)) ≥ kMinShadowShare, strongest first, at most maxShadowedLights()),
// fits each one's map to the shadow casters' world box (an orthographic box for a directional
// light, a perspective frustum from a positioned light: detail/shadow_fit.hpp) and renders the
// maps into tiles of one depth atlas on kShadowMapTextureUnit with PRE_RENDER cameras. A map is
// rendered again only when its light, its tile or the casters changed (setCastersVersion, or the
// casters' box moving); otherwise its camera is off and the atlas keeps its depths.
//
// Its StateSet carries u_light_shadow (overriding the rig's value below it) and the u_shadow_*
// uniforms of materials/shaders/shadows.glsl (PCSS, soft by each light's angular radius).
// Materials draw shadows in their SHADOWS variant.
//
// Which nodes take part is chosen by node masks: a node casts when its mask has
// kCastsShadowMask, receives when it has kReceivesShadowMask (OSG's default mask ~0 has both). A
// ground plane that only catches shadows should get kReceivesShadowMask alone: it then never
// shadows itself, and it is not what the maps are fitted to. Receivers outside every map are lit
// (each map holds all casters, widened by the widest penumbra).
#include <lumis/scene/materials/shader_interface.hpp>
#include <lumis/scene/nodes/light_rig.hpp>

#include <osg/Camera>
#include <osg/Group>
#include <osg/Texture2D>
#include <osg/Uniform>
#include <osg/observer_ptr>

#include <array>
#include <memory>

namespace lumis {

inline constexpr unsigned kCastsShadowMask = 0x1;
inline constexpr unsigned kReceivesShadowMask = 0x2;

struct ShadowMapStats {
    unsigned long long rendered = 0; // frames the map was drawn
    unsigned long long reused = 0;   // frames it kept the depths of an earlier one
};

class ShadowMaps : public osg::Group {
public:
    static constexpr int kMaxMaps = kMaxShadowMaps;  // LUMIS_MAX_SHADOWS
    static constexpr double kMinShadowShare = 0.05;  // of Σ E + E_sh(up), luminance
    static constexpr int kFullAtlasSize = 2048;      // Full: one 2048² tile, or 2×2 of 1024²
    static constexpr int kInteractiveTileSize = 512; // LiveArScene's Interactive quality
    // What makes a map be drawn again.
    static constexpr double kDirectionToleranceDeg = 0.02;
    static constexpr double kPositionToleranceM = 0.001;
    static constexpr double kAngularRadiusTolerance = 0.05; // relative

    explicit ShadowMaps(LightRig* rig);

    // At most n lights cast (clamped to [0, kMaxMaps]); default 2.
    void setMaxShadowedLights(int n);
    int maxShadowedLights() const { return max_lights_; }
    // 0 (the default): Full quality, one 2048² tile or 1024² tiles for 2–4 maps. n > 0: n² tiles
    // whatever the count, in a 2n² atlas (kInteractiveTileSize for an interactive picture).
    // Throws lumis::Error for any other n than 0 or 64 … 8192.
    void setTileSize(int texels);
    int tileSizeSetting() const { return tile_setting_; }
    // The scene's counter of changes to what casts (transforms, visibility, models): a new value
    // draws every map again.
    void setCastersVersion(unsigned long long version) { casters_version_ = version; }

    // Picks, fits and caches the maps now, after the rig applied its latest estimate (the update
    // traversal calls it; call it yourself when you drive the scene without one).
    void update();

    // Of the last update: maps in use, the rig slot of map i, its tile size, the atlas' side.
    int mapCount() const { return map_count_; }
    int slotOfMap(int map) const;
    int tileSize() const { return tile_; }
    int atlasSize() const { return atlas_size_; }
    osg::Texture2D* atlas() const { return atlas_.get(); }
    osg::Camera* camera(int map) const;
    // Map i's texel on the ground it was fitted to: metres (a directional light's box) or
    // metres per metre of distance (a positioned light's frustum); 0 for a map not in use.
    double texelSize(int map) const;
    ShadowMapStats stats(int map) const;
    ShadowMapStats totalStats() const;

    void traverse(osg::NodeVisitor& nv) override;

protected:
    ~ShadowMaps() override;

private:
    struct Map;
    void rebuildAtlas(int side);

    osg::observer_ptr<LightRig> rig_;
    int max_lights_ = 2;
    int tile_setting_ = 0;
    unsigned long long casters_version_ = 0;
    int map_count_ = 0;
    int tile_ = kFullAtlasSize;
    int atlas_size_ = 0;
    osg::ref_ptr<osg::Texture2D> atlas_;
    std::array<std::unique_ptr<Map>, kMaxMaps> maps_;
    osg::ref_ptr<osg::Uniform> light_shadow_, matrix_, tile_rect_, depth_, source_, texel_;
};

} // namespace lumis
