#pragma once
// The estimated lights as a live OSG node: one osg::LightSource per light slot plus the uniforms
// the material library reads (u_light_*, u_sh: shader_interface.hpp).
// setEstimate() may be called from any thread; the rig applies the latest estimate in its update
// traversal.
//
// Identity comes from the estimate: a light with an id (Light::id > 0, from the LightTracker)
// keeps its slot for as long as it is reported, whatever it crosses or however its strength
// changes; a new id takes the lowest free slot; the slots of ids no longer reported switch off.
// Lights without an id (0: a one-shot detection) take free slots in order. Only the
// kMaxLights strongest lights are drawn. Nothing is allocated per estimate: the rig keeps a
// fixed-size copy of what it draws, not the estimate.
//
// A light with a position (Light::placement not None, a distance_m > 0 and a finite position) is
// drawn as a point light at Light::position: u_light_position = (position, 1) and
// u_light_irradiance its intensity I = irradiance_rgb · distance_m², the irradiance at 1 m, so
// that the shaders' E(p) = I / |position − p|² (lights.glsl) gives back irradiance_rgb at
// distance_m from it, i.e. at the panorama's position (for a virtual lamp: at the lit centre, see
// virtual_lights.hpp). Every other light is directional: u_light_position = (direction, 0) and
// u_light_irradiance = irradiance_rgb. u_light_angular_radius is the light's radius as seen from
// the panorama (radians), for both kinds.
#include <lumis/core/environment/spherical_harmonics.hpp>
#include <lumis/core/lights/light_estimate.hpp>
#include <lumis/scene/materials/shader_interface.hpp>

#include <glm/vec3.hpp>
#include <osg/Group>
#include <osg/LightSource>
#include <osg/Uniform>

#include <array>
#include <cstddef>
#include <mutex>

namespace lumis {

class LightRig : public osg::Group {
public:
    static constexpr int kMaxLights = lumis::kMaxLights; // shader_interface.hpp (LUMIS_MAX_LIGHTS)

    LightRig();

    // Lights the rig with this estimate (its strongest `max_lights` lights, at most kMaxLights,
    // and its ambient_sh) from the next update traversal on. 0 lights: the ambient only (a scene
    // whose materials read no direct light).
    void setEstimate(const LightEstimate& estimate, int max_lights = kMaxLights);

    // Of the last applied estimate: the slot of its light `index` (strongest first), −1 when it
    // has none (beyond kMaxLights, or no such light).
    int slotOfLight(std::size_t index) const;
    // The slot a tracked light holds, −1 when no light with this id is drawn (ids are > 0).
    int slotOfId(int id) const;
    bool slotActive(int slot) const { return drawn_[static_cast<std::size_t>(slot)].active; }
    int slotId(int slot) const { return drawn_[static_cast<std::size_t>(slot)].id; }
    glm::dvec3 slotDirection(int slot) const { return drawn_[static_cast<std::size_t>(slot)].direction; }
    // What a slot's light is, for whoever draws its shadow (ShadowMaps): colour × ∫ L dω as seen
    // from the panorama, its angular radius there (radians), and its position when it has one
    // (Light::placement not None, with a distance: see above; otherwise a distant direction).
    glm::dvec3 slotIrradiance(int slot) const { return drawn_[static_cast<std::size_t>(slot)].irradiance_rgb; }
    double slotAngularRadius(int slot) const { return drawn_[static_cast<std::size_t>(slot)].angular_radius_rad; }
    bool slotPositioned(int slot) const { return drawn_[static_cast<std::size_t>(slot)].positioned; }
    glm::dvec3 slotPosition(int slot) const { return drawn_[static_cast<std::size_t>(slot)].position; }
    // How far from a positioned light its slotIrradiance was measured (Light::distance_m: the
    // panorama's distance, the lit centre's for a virtual lamp), 0 for a directional one. The
    // light's own radius is slotDistance · tan(slotAngularRadius).
    double slotDistance(int slot) const { return drawn_[static_cast<std::size_t>(slot)].distance_m; }
    // What u_light_irradiance holds for the slot: a positioned light's intensity I = E · d² (the
    // irradiance at 1 m), a directional light's irradiance E.
    glm::dvec3 slotShaderIrradiance(int slot) const { return drawn_[static_cast<std::size_t>(slot)].shader_irradiance_rgb; }
    // The ambient radiance SH of the last applied estimate.
    const SphericalHarmonics& ambientSh() const { return ambient_sh_; }
    osg::LightSource* lightSource(int slot) { return sources_[static_cast<std::size_t>(slot)].get(); }
    // The slot of the strongest light: the one shadows are cast from (−1 without lights).
    int mainSlot() const { return main_slot_; }

    // Applies a pending estimate now (the update callback calls this).
    void applyPending();

private:
    struct RigLight {
        int id = 0;
        glm::dvec3 direction{0.0, 0.0, 1.0};
        glm::dvec3 irradiance_rgb{0.0};
        double shadow_softness = 0.0;
        double angular_radius_rad = 0.0;
        bool positioned = false;
        glm::dvec3 position{0.0};
        double distance_m = 0.0; // where irradiance_rgb was measured, from `position`
    };
    // What the rig draws of one estimate: trivially copyable, so handing it over allocates nothing.
    struct Snapshot {
        std::array<RigLight, kMaxLights> lights{}; // the strongest, in the estimate's order
        int count = 0;
        SphericalHarmonics ambient_sh;
    };
    struct Slot {
        bool active = false;
        int id = 0;
        glm::dvec3 direction{0.0, 0.0, 1.0};
        glm::dvec3 irradiance_rgb{0.0};
        double angular_radius_rad = 0.0;
        bool positioned = false;
        glm::dvec3 position{0.0};
        glm::dvec3 shader_irradiance_rgb{0.0};
        double distance_m = 0.0;
    };
    void assignSlots(const Snapshot& snapshot);

    std::array<osg::ref_ptr<osg::LightSource>, kMaxLights> sources_;
    std::array<Slot, kMaxLights> drawn_{};
    std::array<int, kMaxLights> slot_of_light_{}; // per light of the last applied snapshot
    int lights_applied_ = 0;
    osg::ref_ptr<osg::Uniform> count_, direction_, irradiance_, shadowed_, sh_, softness_;
    osg::ref_ptr<osg::Uniform> position_, angular_radius_;
    int main_slot_ = -1;
    SphericalHarmonics ambient_sh_;
    std::mutex mutex_;
    Snapshot pending_;
    bool has_pending_ = false;
};

} // namespace lumis
