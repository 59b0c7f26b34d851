#include <lumis/scene/nodes/light_rig.hpp>

#include <glm/geometric.hpp>
#include <osg/NodeCallback>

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

} // namespace

LightRig::LightRig()
{
    setName("lumis LightRig");
    osg::StateSet* state = getOrCreateStateSet();
    count_ = new osg::Uniform("u_light_count", 0);
    direction_ = new osg::Uniform(osg::Uniform::FLOAT_VEC3, "u_light_direction", kMaxLights);
    irradiance_ = new osg::Uniform(osg::Uniform::FLOAT_VEC3, "u_light_irradiance", kMaxLights);
    shadowed_ = new osg::Uniform(osg::Uniform::FLOAT, "u_light_shadowed", kMaxLights);
    sh_ = new osg::Uniform(osg::Uniform::FLOAT_VEC3, "u_sh", 9);
    softness_ = new osg::Uniform("u_shadow_softness", 0.0f);
    for (osg::Uniform* u : {count_.get(), direction_.get(), irradiance_.get(), shadowed_.get(), sh_.get(), softness_.get()}) {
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
    }
    for (unsigned k = 0; k < 9; ++k)
        sh_->setElement(k, osg::Vec3());
    setUpdateCallback(new ApplyEstimate);
}

void LightRig::setEstimate(const LightEstimate& estimate)
{
    std::lock_guard<std::mutex> lock(mutex_);
    pending_ = estimate;
}

void LightRig::applyPending()
{
    std::optional<LightEstimate> estimate;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        estimate.swap(pending_);
    }
    if (!estimate)
        return;

    // Keep identities: each light (strongest first) takes the free active slot whose light was
    // nearest (within 20°), else a free slot.
    std::array<bool, kMaxLights> taken{};
    slots_of_last_.assign(estimate->lights.size(), -1);
    for (std::size_t i = 0; i < estimate->lights.size(); ++i) {
        const glm::dvec3 d = estimate->lights[i].direction;
        int best = -1;
        double best_cos = std::cos(20.0 * 3.14159265358979 / 180.0);
        for (int k = 0; k < kMaxLights; ++k) {
            const auto ks = static_cast<std::size_t>(k);
            if (taken[ks] || !active_[ks])
                continue;
            const double c = glm::dot(directions_[ks], d);
            if (c > best_cos) {
                best_cos = c;
                best = k;
            }
        }
        for (int k = 0; best < 0 && k < kMaxLights; ++k)
            if (!taken[static_cast<std::size_t>(k)] && !active_[static_cast<std::size_t>(k)])
                best = k;
        for (int k = 0; best < 0 && k < kMaxLights; ++k) // a vanished light's slot
            if (!taken[static_cast<std::size_t>(k)])
                best = k;
        if (best >= 0) {
            taken[static_cast<std::size_t>(best)] = true;
            slots_of_last_[i] = best;
        }
    }

    main_slot_ = slots_of_last_.empty() ? -1 : slots_of_last_[0];
    int highest = -1;
    for (int k = 0; k < kMaxLights; ++k) {
        const auto ks = static_cast<std::size_t>(k);
        active_[ks] = taken[ks];
        if (!taken[ks]) {
            sources_[ks]->setNodeMask(0);
            irradiance_->setElement(static_cast<unsigned>(k), osg::Vec3());
            shadowed_->setElement(static_cast<unsigned>(k), 0.0f);
            continue;
        }
        highest = k;
        sources_[ks]->setNodeMask(~0u);
    }
    for (std::size_t i = 0; i < estimate->lights.size(); ++i) {
        const int k = slots_of_last_[i];
        if (k < 0)
            continue;
        const Light& l = estimate->lights[i];
        const auto ks = static_cast<std::size_t>(k);
        directions_[ks] = l.direction;
        const osg::Vec3 irradiance = toOsg(l.irradiance_rgb);
        osg::Light* light = sources_[ks]->getLight();
        light->setPosition(osg::Vec4(toOsg(l.direction), 0.0f));
        light->setDiffuse(osg::Vec4(irradiance, 1.0f));
        light->setSpecular(osg::Vec4(irradiance, 1.0f));
        light->setAmbient(osg::Vec4(0.0f, 0.0f, 0.0f, 1.0f));
        direction_->setElement(static_cast<unsigned>(k), toOsg(l.direction));
        irradiance_->setElement(static_cast<unsigned>(k), irradiance);
        shadowed_->setElement(static_cast<unsigned>(k), k == main_slot_ ? 1.0f : 0.0f);
    }
    // Lights are looped up to the highest active slot (inactive ones below it carry zero).
    count_->set(highest + 1);
    softness_->set(main_slot_ >= 0 ? static_cast<float>(estimate->lights[0].shadow_softness) : 0.0f);
    for (unsigned k = 0; k < 9; ++k)
        sh_->setElement(k, toOsg(estimate->ambient_sh.coefficients[k]));
}

} // namespace lumis
