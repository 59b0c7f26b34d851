#pragma once
// The estimated lights as a live OSG node: one directional osg::LightSource per light slot plus
// the uniforms the material library reads (u_light_*, u_sh; materials/shaders/common.glsl).
// setEstimate() may be called from any thread; the rig applies the latest estimate in its update
// traversal. Slots keep their identity as lights move (a light is matched to the slot whose
// light was nearest), and the slots of lights that vanished are switched off. Nothing is
// allocated per frame.
#include <lumis/core/lights/light_estimate.hpp>

#include <osg/Group>
#include <osg/LightSource>
#include <osg/Uniform>

#include <array>
#include <mutex>
#include <optional>

namespace lumis {

class LightRig : public osg::Group {
public:
    static constexpr int kMaxLights = 8; // MAX_LIGHTS in common.glsl

    LightRig();

    // Lights the rig with this estimate from the next update traversal on.
    void setEstimate(const LightEstimate& estimate);

    // Slot of each light in the last applied estimate (same order as its lights), −1 if it found
    // no slot (more than kMaxLights lights).
    const std::vector<int>& slotsOfLastEstimate() const { return slots_of_last_; }
    bool slotActive(int slot) const { return active_[static_cast<std::size_t>(slot)]; }
    glm::dvec3 slotDirection(int slot) const { return directions_[static_cast<std::size_t>(slot)]; }
    osg::LightSource* lightSource(int slot) { return sources_[static_cast<std::size_t>(slot)].get(); }
    // The slot of the strongest light: the one shadows are cast from (−1 without lights).
    int mainSlot() const { return main_slot_; }

    // Applies a pending estimate now (the update callback calls this).
    void applyPending();

private:
    std::array<osg::ref_ptr<osg::LightSource>, kMaxLights> sources_;
    std::array<bool, kMaxLights> active_{};
    std::array<glm::dvec3, kMaxLights> directions_{};
    osg::ref_ptr<osg::Uniform> count_, direction_, irradiance_, shadowed_, sh_, softness_;
    std::vector<int> slots_of_last_;
    int main_slot_ = -1;
    std::mutex mutex_;
    std::optional<LightEstimate> pending_;
};

} // namespace lumis
