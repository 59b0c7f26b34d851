#pragma once
// The light panel's edits of the document's estimate settings: the detection parameters
// (threshold, minimum power, working width) and the user's light pins (light_pins.hpp), with
// their distances (docs/lights.md, "Positions"). Every
// edit is a SetSettings command; beginEdit() … endEdit() around a slider drag makes the drag one
// undo step (SetSettings commands merge inside a gesture).
#include <lumis/core/lights/light_pins.hpp>
#include <lumis/scene/document/commands.hpp>

#include <cstddef>
#include <optional>
#include <vector>

namespace lumis::editor {

// The sliders' ranges. The document allows more (detection_ratio (1, 1000], detection_width 16 to
// 8192); the panel offers the useful part.
inline constexpr double kDetectionRatioSliderMin = 1.5, kDetectionRatioSliderMax = 100.0; // log scale
inline constexpr double kMinPowerFractionSliderMax = 0.1;
inline constexpr int kDetectionWidthSliderMin = 64, kDetectionWidthSliderMax = 4096;
// A detection width no panorama the document allows exceeds: the detector works at full
// resolution (LightDetectionOptions::working_width at or above the map's width).
inline constexpr int kFullResolutionDetectionWidth = 8192;

// The values the editor's estimate uses (a still frame's: FramePipelineOptions::stillFrame) where
// the document leaves a parameter unset.
double effectiveDetectionRatio(const EstimateSettings& settings);
double effectiveMinPowerFraction(const EstimateSettings& settings);
int effectiveDetectionWidth(const EstimateSettings& settings); // kFullResolutionDetectionWidth: full

// The pin that holds `light` (a non-suppressing pin whose held direction is the light's), or none.
std::optional<std::size_t> pinHolding(const std::vector<LightPin>& pins, const Light& light);
// The suppressing pin that removed `rejected` (the nearest within kLightPinMatchDeg), or none.
std::optional<std::size_t> pinSuppressing(const std::vector<LightPin>& pins, const RejectedLight& rejected);

// The light (index into estimate.lights) drawn nearest to `point` on an equirectangular view of
// `width` × `height` pixels whose top-left is (0, 0), within `reach_px` of its centre or of its
// disc's edge; none when no light is that near. Wraps around the azimuth seam.
std::optional<std::size_t> lightAtViewPoint(const LightEstimate& estimate, double x, double y, double width, double height,
                                            double reach_px);

// Holds no state of its own (the gesture is the stack's), so a panel can make one per frame.
class LightPinEdit {
public:
    LightPinEdit(CommandStack& stack, const SceneDocument& document) : stack_(stack), document_(document) {}

    // A slider drag: beginEdit() on its activation, set*() each frame it changes, endEdit() on
    // release (CommandStack::beginGesture / endGesture). Outside one each set*() is one undo step.
    void beginEdit() { stack_.beginGesture(); }
    void endEdit() { stack_.endGesture(); }

    // Clamped to the slider's range; nullopt (or 0 for the width) = back to the default.
    void setDetectionRatio(std::optional<double> ratio);
    void setMinPowerFraction(std::optional<double> fraction);
    void setDetectionWidth(int width); // kFullResolutionDetectionWidth: full resolution

    // Pins `light` with its current values; returns the pin's index. A light a pin holds already
    // returns that pin's index and changes nothing.
    std::size_t pin(const Light& light);
    // Pins a rejected candidate where it is (the detector's measurement as the values): it becomes a light.
    std::size_t promote(const RejectedLight& candidate);
    // A suppressing pin at `light`: the detector's light is not a light.
    std::size_t suppress(const Light& light);
    // Removes the pin (the detector decides again). Throws lumis::Error for an index out of range.
    void unpin(std::size_t index);
    // The pin's held values (direction, colour, irradiance, size; its match direction and suppress
    // flag are kept). Throws lumis::Error naming the field for a value out of range.
    void setPinValues(std::size_t index, const LightPin& values);
    // The pin's distance from the panorama's position (LightPin::distance_m), metres: 0 or
    // nullopt takes it away (the light is a direction only). Throws lumis::Error naming the pin
    // and distance_m, the document unchanged, for a value that is not finite, negative or beyond
    // kMaxLightDistance; and for an index out of range or a suppressing pin (it holds no light).
    void setPinDistance(std::size_t index, std::optional<double> distance_m);

private:
    std::size_t addPin(const LightPin& pin);
    void run(SceneSettings settings);
    CommandStack& stack_;
    const SceneDocument& document_;
};

} // namespace lumis::editor
