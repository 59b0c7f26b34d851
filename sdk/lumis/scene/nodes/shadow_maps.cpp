#include <lumis/scene/nodes/shadow_maps.hpp>

#include <lumis/core/error.hpp>
#include <lumis/scene/nodes/detail/shadow_fit.hpp>

#include <glm/geometric.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <osg/ColorMask>
#include <osg/ComputeBoundsVisitor>
#include <osg/NodeCallback>
#include <osg/PolygonOffset>
#include <osg/Program>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace lumis {
namespace {

double luminance(const glm::dvec3& rgb) { return 0.2126 * rgb.x + 0.7152 * rgb.y + 0.0722 * rgb.z; }

// Draws the maps after the rest of the update traversal (the rig applied its estimate above).
class UpdateShadowMaps : public osg::NodeCallback {
public:
    void operator()(osg::Node* node, osg::NodeVisitor* nv) override
    {
        traverse(node, nv);
        static_cast<ShadowMaps*>(node)->update();
    }
};

// What a shadow camera draws: the ShadowMaps' own children (the scene), through its cull mask.
class CastersProxy : public osg::Node {
public:
    explicit CastersProxy(osg::Group* maps) : maps_(maps) { setCullingActive(false); }
    void traverse(osg::NodeVisitor& nv) override
    {
        osg::ref_ptr<osg::Group> maps;
        if (!maps_.lock(maps))
            return;
        for (unsigned i = 0; i < maps->getNumChildren(); ++i)
            maps->getChild(i)->accept(nv);
    }
    osg::BoundingSphere computeBound() const override { return {}; }

private:
    osg::observer_ptr<osg::Group> maps_;
};

// Depth only: every caster's own program is replaced (PROTECTED: also under a parent's OVERRIDE,
// as the compositor's forced programs are).
osg::ref_ptr<osg::StateSet> depthPassState()
{
    osg::ref_ptr<osg::Program> program = new osg::Program;
    program->setName("lumis shadow depth");
    program->addShader(new osg::Shader(osg::Shader::VERTEX, "#version 120\nvoid main() { gl_Position = ftransform(); }\n"));
    program->addShader(new osg::Shader(osg::Shader::FRAGMENT, "#version 120\nvoid main() { gl_FragColor = vec4(1.0); }\n"));
    constexpr unsigned kForced = osg::StateAttribute::ON | osg::StateAttribute::OVERRIDE | osg::StateAttribute::PROTECTED;
    osg::ref_ptr<osg::StateSet> state = new osg::StateSet;
    state->setAttributeAndModes(program, kForced);
    state->setAttributeAndModes(new osg::ColorMask(false, false, false, false), kForced);
    // Slope-scaled offset: lit faces of a caster stay nearer than their own stored depth.
    state->setAttributeAndModes(new osg::PolygonOffset(1.5f, 4.0f), kForced);
    state->setMode(GL_CULL_FACE, osg::StateAttribute::OFF | osg::StateAttribute::OVERRIDE | osg::StateAttribute::PROTECTED);
    state->setMode(GL_BLEND, osg::StateAttribute::OFF | osg::StateAttribute::OVERRIDE | osg::StateAttribute::PROTECTED);
    return state;
}

detail::WorldBox boundsOf(osg::Group& group, unsigned mask, const osg::Matrix& world)
{
    osg::ComputeBoundsVisitor visitor(osg::NodeVisitor::TRAVERSE_ALL_CHILDREN);
    visitor.setTraversalMask(mask);
    osg::Matrix m = world;
    visitor.pushMatrix(m);
    for (unsigned i = 0; i < group.getNumChildren(); ++i)
        group.getChild(i)->accept(visitor);
    const osg::BoundingBox& b = visitor.getBoundingBox();
    detail::WorldBox box;
    box.valid = b.valid();
    if (box.valid) {
        box.min = {b.xMin(), b.yMin(), b.zMin()};
        box.max = {b.xMax(), b.yMax(), b.zMax()};
    }
    return box;
}

bool sameBox(const detail::WorldBox& a, const detail::WorldBox& b)
{
    if (a.valid != b.valid)
        return false;
    constexpr double kTolerance = 1e-5; // m: below float noise of a re-computed box
    return !a.valid || (glm::all(glm::lessThanEqual(glm::abs(a.min - b.min), glm::dvec3(kTolerance))) &&
                        glm::all(glm::lessThanEqual(glm::abs(a.max - b.max), glm::dvec3(kTolerance))));
}

double angleDeg(const glm::dvec3& a, const glm::dvec3& b)
{
    return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)) * 180.0 / 3.14159265358979323846;
}

osg::Matrixd toOsg(const glm::dmat4& m) { return osg::Matrixd(glm::value_ptr(m)); }

} // namespace

struct ShadowMaps::Map {
    osg::ref_ptr<osg::Camera> camera;
    ShadowMapStats stats;
    // What the depths in the tile were drawn for (valid: the tile holds them).
    bool valid = false;
    int slot = -1, id = 0, tile = 0;
    detail::ShadowLight light;
    unsigned long long casters_version = 0;
    detail::WorldBox casters, receivers;
    double texel_size = 0.0;
};

ShadowMaps::ShadowMaps(LightRig* rig) : rig_(rig)
{
    setName("lumis ShadowMaps");
    for (auto& map : maps_)
        map = std::make_unique<Map>();
    osg::StateSet* state = getOrCreateStateSet();
    light_shadow_ = new osg::Uniform(osg::Uniform::FLOAT, kLightShadowUniform, kMaxLights);
    matrix_ = new osg::Uniform(osg::Uniform::FLOAT_MAT4, kShadowMatrixUniform, kMaxMaps);
    tile_rect_ = new osg::Uniform(osg::Uniform::FLOAT_VEC4, kShadowTileUniform, kMaxMaps);
    depth_ = new osg::Uniform(osg::Uniform::FLOAT_VEC4, kShadowDepthUniform, kMaxMaps);
    source_ = new osg::Uniform(osg::Uniform::FLOAT, kShadowSourceUniform, kMaxMaps);
    texel_ = new osg::Uniform(kShadowTexelUniform, 1.0f / kFullAtlasSize);
    for (int k = 0; k < kMaxLights; ++k)
        light_shadow_->setElement(static_cast<unsigned>(k), 0.0f);
    for (unsigned i = 0; i < kMaxMaps; ++i) {
        matrix_->setElement(i, osg::Matrixf());
        tile_rect_->setElement(i, osg::Vec4());
        depth_->setElement(i, osg::Vec4(0.0f, 1.0f, 0.0f, 1.0f));
        source_->setElement(i, 0.0f);
    }
    for (osg::Uniform* u : {light_shadow_.get(), matrix_.get(), tile_rect_.get(), depth_.get(), source_.get(), texel_.get()}) {
        u->setDataVariance(osg::Object::DYNAMIC);
        state->addUniform(u);
    }
    state->addUniform(new osg::Uniform(kShadowMapSampler, static_cast<int>(kShadowMapTextureUnit)));
    rebuildAtlas(kFullAtlasSize);
    setUpdateCallback(new UpdateShadowMaps);
}

ShadowMaps::~ShadowMaps() = default;

void ShadowMaps::setMaxShadowedLights(int n) { max_lights_ = std::clamp(n, 0, kMaxMaps); }

void ShadowMaps::setTileSize(int texels)
{
    if (texels != 0 && (texels < 64 || texels > 8192))
        throw Error("ShadowMaps::setTileSize: " + std::to_string(texels) +
                    " texels is not a tile size (0 for the Full quality's, or 64 … 8192)");
    tile_setting_ = texels;
}

int ShadowMaps::slotOfMap(int map) const
{
    return map >= 0 && map < map_count_ ? maps_[static_cast<std::size_t>(map)]->slot : -1;
}

osg::Camera* ShadowMaps::camera(int map) const
{
    return map >= 0 && map < kMaxMaps ? maps_[static_cast<std::size_t>(map)]->camera.get() : nullptr;
}

double ShadowMaps::texelSize(int map) const
{
    return map >= 0 && map < map_count_ ? maps_[static_cast<std::size_t>(map)]->texel_size : 0.0;
}

ShadowMapStats ShadowMaps::stats(int map) const
{
    return map >= 0 && map < kMaxMaps ? maps_[static_cast<std::size_t>(map)]->stats : ShadowMapStats{};
}

ShadowMapStats ShadowMaps::totalStats() const
{
    ShadowMapStats total;
    for (const auto& map : maps_) {
        total.rendered += map->stats.rendered;
        total.reused += map->stats.reused;
    }
    return total;
}

// A new atlas of side² texels and a camera per tile drawing into it; every map is drawn again.
void ShadowMaps::rebuildAtlas(int side)
{
    atlas_ = new osg::Texture2D;
    atlas_->setName("lumis shadow atlas");
    atlas_->setTextureSize(side, side);
    atlas_->setInternalFormat(GL_DEPTH_COMPONENT24);
    atlas_->setSourceFormat(GL_DEPTH_COMPONENT);
    atlas_->setSourceType(GL_UNSIGNED_INT);
    atlas_->setShadowComparison(false); // shadows.glsl reads raw depths and compares itself
    atlas_->setFilter(osg::Texture::MIN_FILTER, osg::Texture::NEAREST);
    atlas_->setFilter(osg::Texture::MAG_FILTER, osg::Texture::NEAREST);
    atlas_->setWrap(osg::Texture::WRAP_S, osg::Texture::CLAMP_TO_EDGE);
    atlas_->setWrap(osg::Texture::WRAP_T, osg::Texture::CLAMP_TO_EDGE);
    atlas_size_ = side;
    getOrCreateStateSet()->setTextureAttributeAndModes(kShadowMapTextureUnit, atlas_, osg::StateAttribute::ON);
    texel_->set(1.0f / static_cast<float>(side));

    for (std::size_t i = 0; i < maps_.size(); ++i) {
        const auto& map = maps_[i];
        osg::ref_ptr<osg::Camera> camera = new osg::Camera;
        camera->setName("lumis shadow map");
        camera->setRenderOrder(osg::Camera::PRE_RENDER, static_cast<int>(i) - kMaxMaps);
        camera->setReferenceFrame(osg::Transform::ABSOLUTE_RF);
        camera->setRenderTargetImplementation(osg::Camera::FRAME_BUFFER_OBJECT);
        camera->attach(osg::Camera::DEPTH_BUFFER, atlas_.get());
        camera->setImplicitBufferAttachmentMask(0, 0);
        camera->setDrawBuffer(GL_NONE);
        camera->setReadBuffer(GL_NONE);
        // Clearing is scissored to the viewport: the other tiles keep their depths.
        camera->setClearMask(GL_DEPTH_BUFFER_BIT);
        camera->setClearDepth(1.0);
        camera->setComputeNearFarMode(osg::CullSettings::DO_NOT_COMPUTE_NEAR_FAR);
        camera->setCullingMode(camera->getCullingMode() & ~osg::CullSettings::SMALL_FEATURE_CULLING);
        camera->setCullMask(kCastsShadowMask);
        // A state set and a proxy of its own: with one shared by all cameras, only the last
        // camera's tile held casters (the others were cleared and left empty).
        camera->setStateSet(depthPassState());
        camera->addChild(new CastersProxy(this));
        camera->setNodeMask(0);
        map->camera = camera;
        map->valid = false;
    }
}

void ShadowMaps::update()
{
    osg::ref_ptr<LightRig> rig;
    rig_.lock(rig);
    if (rig)
        rig->applyPending();

    // 1. Which lights cast: a share of the light on an up-facing surface, strongest first.
    std::vector<std::pair<double, int>> chosen;
    if (rig) {
        double total = luminance(shIrradiance(rig->ambientSh(), glm::dvec3(0.0, 0.0, 1.0)));
        for (int k = 0; k < kMaxLights; ++k)
            if (rig->slotActive(k)) {
                const double e = luminance(rig->slotIrradiance(k));
                total += std::max(e, 0.0);
                chosen.emplace_back(e, k);
            }
        std::erase_if(chosen, [&](const auto& c) { return !(c.first > 0.0 && c.first >= kMinShadowShare * total); });
        std::stable_sort(chosen.begin(), chosen.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
        if (chosen.size() > static_cast<std::size_t>(max_lights_))
            chosen.resize(static_cast<std::size_t>(max_lights_));
    }

    // 2. What casts and what receives, in world coordinates.
    const osg::MatrixList worlds = getWorldMatrices();
    const osg::Matrix world = worlds.empty() ? osg::Matrix() : worlds.front();
    const detail::WorldBox casters = boundsOf(*this, kCastsShadowMask, world);
    const detail::WorldBox receivers = boundsOf(*this, kReceivesShadowMask, world);
    if (!casters.valid)
        chosen.clear();
    const int count = static_cast<int>(chosen.size());

    // 3. The atlas' layout.
    const int tile = tile_setting_ > 0 ? tile_setting_ : (count <= 1 ? kFullAtlasSize : kFullAtlasSize / 2);
    const int side = tile_setting_ > 0 ? 2 * tile_setting_ : kFullAtlasSize;
    if (side != atlas_size_)
        rebuildAtlas(side);
    tile_ = tile;

    // 4. Each map: drawn again, or kept.
    for (int k = 0; k < kMaxLights; ++k)
        light_shadow_->setElement(static_cast<unsigned>(k), 0.0f);
    for (int i = 0; i < kMaxMaps; ++i) {
        Map& map = *maps_[static_cast<std::size_t>(i)];
        if (i >= count) {
            map.camera->setNodeMask(0);
            map.valid = false;
            continue;
        }
        const int slot = chosen[static_cast<std::size_t>(i)].second;
        detail::ShadowLight light;
        const glm::dvec3 direction = rig->slotDirection(slot);
        light.direction = glm::length(direction) > 0.0 ? glm::normalize(direction) : glm::dvec3(0.0, 0.0, 1.0);
        light.positioned = rig->slotPositioned(slot);
        light.position = rig->slotPosition(slot);
        light.angular_radius = std::max(rig->slotAngularRadius(slot), 0.0);
        light.distance = rig->slotDistance(slot);
        light_shadow_->setElement(static_cast<unsigned>(slot), static_cast<float>(i + 1));

        const bool same_light =
            map.slot == slot && map.id == rig->slotId(slot) && map.light.positioned == light.positioned &&
            (light.positioned ? glm::length(light.position - map.light.position) <= kPositionToleranceM
                              : angleDeg(light.direction, map.light.direction) <= kDirectionToleranceDeg) &&
            std::abs(light.angular_radius - map.light.angular_radius) <=
                kAngularRadiusTolerance * std::max(map.light.angular_radius, 1e-3);
        if (map.valid && same_light && map.tile == tile && map.casters_version == casters_version_ &&
            sameBox(map.casters, casters) && sameBox(map.receivers, receivers)) {
            map.camera->setNodeMask(0);
            ++map.stats.reused;
            continue;
        }
        const detail::ShadowFit fit = detail::fitShadow(casters, receivers, light, tile);
        const double x0 = (i % 2) * tile, y0 = (i / 2) * tile;
        map.camera->setViewport(static_cast<int>(x0), static_cast<int>(y0), tile, tile);
        map.camera->setViewMatrix(toOsg(fit.view));
        map.camera->setProjectionMatrix(toOsg(fit.projection));
        map.camera->setNodeMask(~0u);
        // Clip → the tile's atlas uv, depth → [0, 1].
        const double scale = 0.5 * tile / side;
        const osg::Matrixd to_tile = osg::Matrixd::scale(scale, scale, 0.5) *
                                     osg::Matrixd::translate((x0 + 0.5 * tile) / side, (y0 + 0.5 * tile) / side, 0.5);
        const auto u = static_cast<unsigned>(i);
        matrix_->setElement(u, osg::Matrixf(toOsg(fit.view) * toOsg(fit.projection) * to_tile));
        tile_rect_->setElement(u, osg::Vec4(static_cast<float>(x0 / side), static_cast<float>(y0 / side),
                                            static_cast<float>((x0 + tile) / side), static_cast<float>((y0 + tile) / side)));
        // Metres per atlas uv: the tile spans 2·half (ortho, m) or 2·tan(half angle) per metre of depth.
        const double metres_per_uv = 2.0 * fit.half_extent * side / tile;
        depth_->setElement(u, osg::Vec4(static_cast<float>(fit.near_m), static_cast<float>(fit.far_m),
                                        fit.perspective ? 1.0f : 0.0f, static_cast<float>(metres_per_uv)));
        source_->setElement(u, static_cast<float>(fit.source));
        map.valid = true;
        map.texel_size = 2.0 * fit.half_extent / tile;
        map.slot = slot;
        map.id = rig->slotId(slot);
        map.tile = tile;
        map.light = light;
        map.casters_version = casters_version_;
        map.casters = casters;
        map.receivers = receivers;
        ++map.stats.rendered;
    }
    map_count_ = count;
}

void ShadowMaps::traverse(osg::NodeVisitor& nv)
{
    // The cull traversal meets the maps' cameras first: their PRE_RENDER stages fill the atlas
    // before the scene below reads it.
    if (nv.getVisitorType() == osg::NodeVisitor::CULL_VISITOR)
        for (int i = 0; i < map_count_; ++i)
            maps_[static_cast<std::size_t>(i)]->camera->accept(nv);
    osg::Group::traverse(nv);
}

} // namespace lumis
