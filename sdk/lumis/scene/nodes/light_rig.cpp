#include <lumis/scene/nodes/light_rig.hpp>

#include <glm/trigonometric.hpp>
#include <osg/NodeCallback>

#include <algorithm>
#include <cmath>

namespace lumis {
namespace {

// Applies the rig's pending estimate during the update traversal.
class ApplyEstimate : public osg::NodeCallback {
public:
    void operator()(osg::Node* node, osg::NodeVisitor* nv) override
    {
        static_cast<LightRig*>(node)->applyPending();
        traverse(node, nv);
    }
};

osg::Vec3 toOsg(const glm::dvec3& v) { return {static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z)}; }

bool finite(const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// The light is drawn at its position only when that position means something: a placement, a
// distance the irradiance can be carried back over, and finite numbers.
bool drawnPositioned(const Light& l)
{
    return l.placement != LightPlacement::None && std::isfinite(l.distance_m) && l.distance_m > 0.0 && finite(l.position);
}

} // namespace

LightRig::LightRig()
{
    setName("lumis LightRig");
    osg::StateSet* state = getOrCreateStateSet();
    count_ = new osg::Uniform(kLightCountUniform, 0);
    direction_ = new osg::Uniform(osg::Uniform::FLOAT_VEC3, kLightDirectionUniform, kMaxLights);
    irradiance_ = new osg::Uniform(osg::Uniform::FLOAT_VEC3, kLightIrradianceUniform, kMaxLights);
    shadowed_ = new osg::Uniform(osg::Uniform::FLOAT, kLightShadowUniform, kMaxLights);
    sh_ = new osg::Uniform(osg::Uniform::FLOAT_VEC3, kShUniform, kShCoefficientCount);
    softness_ = new osg::Uniform(kShadowSoftnessUniform, 0.0f);
    position_ = new osg::Uniform(osg::Uniform::FLOAT_VEC4, kLightPositionUniform, kMaxLights);
    angular_radius_ = new osg::Uniform(osg::Uniform::FLOAT, kLightAngularRadiusUniform, kMaxLights);
    for (osg::Uniform* u : {count_.get(), direction_.get(), irradiance_.get(), shadowed_.get(), sh_.get(), softness_.get(),
                            position_.get(), angular_radius_.get()}) {
        u->setDataVariance(osg::Object::DYNAMIC);
        state->addUniform(u);
    }
    for (int k = 0; k < kMaxLights; ++k) {
        osg::ref_ptr<osg::LightSource> source = new osg::LightSource;
        source->getLight()->setLightNum(k);
        source->getLight()->setPosition(osg::Vec4(0.0f, 0.0f, 1.0f, 0.0f)); // directional
        source->setDataVariance(osg::Object::DYNAMIC);
        source->setNodeMask(0); // off until a light is assigned
        addChild(source);
        sources_[static_cast<std::size_t>(k)] = source;
        direction_->setElement(static_cast<unsigned>(k), osg::Vec3(0.0f, 0.0f, 1.0f));
        irradiance_->setElement(static_cast<unsigned>(k), osg::Vec3());
        shadowed_->setElement(static_cast<unsigned>(k), 0.0f);
        position_->setElement(static_cast<unsigned>(k), osg::Vec4(0.0f, 0.0f, 1.0f, 0.0f));
        angular_radius_->setElement(static_cast<unsigned>(k), 0.0f);
    }
    for (unsigned k = 0; k < kShCoefficientCount; ++k)
        sh_->setElement(k, osg::Vec3());
    setUpdateCallback(new ApplyEstimate);
}

void LightRig::setEstimate(const LightEstimate& estimate, int max_lights)
{
    Snapshot snapshot;
    const int drawn = std::clamp(max_lights, 0, kMaxLights);
    snapshot.count = static_cast<int>(std::min(estimate.lights.size(), static_cast<std::size_t>(drawn)));
    for (int i = 0; i < snapshot.count; ++i) {
        const Light& l = estimate.lights[static_cast<std::size_t>(i)];
        snapshot.lights[static_cast<std::size_t>(i)] = {l.id,
                                                        l.direction,
                                                        l.irradiance_rgb,
                                                        l.shadow_softness,
                                                        glm::radians(l.angular_radius_deg),
                                                        drawnPositioned(l),
                                                        l.position,
                                                        l.distance_m};
    }
    snapshot.ambient_sh = estimate.ambient_sh;
    std::lock_guard<std::mutex> lock(mutex_);
    pending_ = snapshot;
    has_pending_ = true;
}

int LightRig::slotOfLight(std::size_t index) const
{
    return index < static_cast<std::size_t>(lights_applied_) ? slot_of_light_[index] : -1;
}

int LightRig::slotOfId(int id) const
{
    for (int k = 0; id > 0 && k < kMaxLights; ++k)
        if (drawn_[static_cast<std::size_t>(k)].active && drawn_[static_cast<std::size_t>(k)].id == id)
            return k;
    return -1;
}

// Tracked lights keep the slot their id holds; the rest take the lowest free slots, in order.
void LightRig::assignSlots(const Snapshot& snapshot)
{
    std::array<bool, kMaxLights> taken{};
    for (int i = 0; i < snapshot.count; ++i) {
        int slot = slotOfId(snapshot.lights[static_cast<std::size_t>(i)].id);
        if (slot >= 0 && taken[static_cast<std::size_t>(slot)])
            slot = -1; // an id given twice: the second is a light of its own
        slot_of_light_[static_cast<std::size_t>(i)] = slot;
        if (slot >= 0)
            taken[static_cast<std::size_t>(slot)] = true;
    }
    int next_free = 0;
    for (int i = 0; i < snapshot.count; ++i) {
        int& slot = slot_of_light_[static_cast<std::size_t>(i)];
        if (slot >= 0)
            continue;
        while (taken[static_cast<std::size_t>(next_free)]) // count ≤ kMaxLights: a free slot exists
            ++next_free;
        slot = next_free;
        taken[static_cast<std::size_t>(slot)] = true;
    }
    for (int k = 0; k < kMaxLights; ++k)
        drawn_[static_cast<std::size_t>(k)].active = taken[static_cast<std::size_t>(k)];
    lights_applied_ = snapshot.count;
}

void LightRig::applyPending()
{
    Snapshot snapshot;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        if (!has_pending_)
            return;
        snapshot = pending_;
        has_pending_ = false;
    }
    assignSlots(snapshot);
    main_slot_ = snapshot.count > 0 ? slot_of_light_[0] : -1;

    int highest = -1;
    for (int k = 0; k < kMaxLights; ++k) {
        const auto ks = static_cast<std::size_t>(k);
        if (!drawn_[ks].active) {
            drawn_[ks] = Slot{};
            sources_[ks]->setNodeMask(0);
            irradiance_->setElement(static_cast<unsigned>(k), osg::Vec3());
            shadowed_->setElement(static_cast<unsigned>(k), 0.0f);
            position_->setElement(static_cast<unsigned>(k), osg::Vec4(0.0f, 0.0f, 1.0f, 0.0f));
            angular_radius_->setElement(static_cast<unsigned>(k), 0.0f);
            continue;
        }
        highest = k;
        sources_[ks]->setNodeMask(~0u);
    }
    for (int i = 0; i < snapshot.count; ++i) {
        const RigLight& l = snapshot.lights[static_cast<std::size_t>(i)];
        const int k = slot_of_light_[static_cast<std::size_t>(i)];
        const auto ks = static_cast<std::size_t>(k);
        drawn_[ks].id = l.id;
        drawn_[ks].direction = l.direction;
        drawn_[ks].irradiance_rgb = l.irradiance_rgb;
        drawn_[ks].angular_radius_rad = l.angular_radius_rad;
        drawn_[ks].positioned = l.positioned;
        drawn_[ks].position = l.position;
        drawn_[ks].distance_m = l.positioned ? l.distance_m : 0.0;
        // A positioned light's shaders divide by |x − p|²: they get E at distance_m times distance_m².
        drawn_[ks].shader_irradiance_rgb = l.positioned ? l.irradiance_rgb * (l.distance_m * l.distance_m) : l.irradiance_rgb;
        const osg::Vec3 irradiance = toOsg(drawn_[ks].shader_irradiance_rgb);
        const osg::Vec4 position = l.positioned ? osg::Vec4(toOsg(l.position), 1.0f) : osg::Vec4(toOsg(l.direction), 0.0f);
        osg::Light* light = sources_[ks]->getLight();
        light->setPosition(position); // w = 1: osgShadow draws a positioned light's map in perspective
        light->setDiffuse(osg::Vec4(irradiance, 1.0f));
        light->setSpecular(osg::Vec4(irradiance, 1.0f));
        light->setAmbient(osg::Vec4(0.0f, 0.0f, 0.0f, 1.0f));
        direction_->setElement(static_cast<unsigned>(k), toOsg(l.direction));
        irradiance_->setElement(static_cast<unsigned>(k), irradiance);
        position_->setElement(static_cast<unsigned>(k), position);
        angular_radius_->setElement(static_cast<unsigned>(k), static_cast<float>(l.angular_radius_rad));
        shadowed_->setElement(static_cast<unsigned>(k), k == main_slot_ ? 1.0f : 0.0f); // map 0: the main light's
    }
    // Lights are looped up to the highest active slot (inactive ones below it carry zero).
    count_->set(highest + 1);
    softness_->set(main_slot_ >= 0 ? static_cast<float>(snapshot.lights[0].shadow_softness) : 0.0f);
    ambient_sh_ = snapshot.ambient_sh;
    for (unsigned k = 0; k < kShCoefficientCount; ++k)
        sh_->setElement(k, toOsg(snapshot.ambient_sh.coefficients[k]));
}

} // namespace lumis
