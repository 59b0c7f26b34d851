#pragma once
// Temporal filtering of detected lights for the live pipeline: each real light keeps one id from
// frame to frame, its values are smoothed with a bounded lag, and lights appear and disappear with
// hysteresis, so a rig built from the lights neither flickers nor jitters nor renumbers.
//
//  - Identity: detections are matched to tracks on 3D unit vectors (no azimuth, so the seam and the
//    poles are ordinary places), greedily by the smallest angle to each track's predicted
//    direction, within a gate. Confirmed and coasting lights are matched before tentative ones.
//  - Smoothing: exponential, on the great circle for the direction. After every matched update the
//    filtered direction is at most `max_lag_deg` from that update's measurement (exactly: the filter
//    moves by max(α·θ, θ − max_lag) towards a measurement θ away), so for a light moving at ω per
//    frame the lag is min(ω (1 − α) / α, max_lag_deg), and it decays by (1 − α) per frame after the
//    light stops. For a static light with independent noise the spread falls by √(α / (2 − α))
//    (0.38 for α = 0.25), as long as max_lag_deg is well above the noise (≥ 4× its per-axis σ).
//  - Hysteresis: a new light is reported after `confirm_frames` detections within its first
//    `confirm_window` updates. A reported light that is not detected is kept with its last values
//    (Coasting) and removed on its `drop_frames`-th consecutive miss: a light switched off is still
//    reported for drop_frames − 1 updates, then gone; a shorter gap keeps its id.
//
// "Frames" here are update() calls: a pipeline that runs detection every N frames calls update()
// every N frames and the hysteresis counts those calls. frame_index only scales motion (the
// direction prediction is per frame) and must increase from call to call.
#include "core/lights/light_estimate.hpp"

#include <glm/vec3.hpp>

#include <cstddef>
#include <vector>

namespace lumis {

struct LightTrackerOptions {
    // A detection may continue a track when it lies within
    // max(match_angle_deg, match_radius_scale × the larger of their angular radii) of the track's
    // predicted direction: its last measurement moved by its smoothed motion per frame (by at most
    // half the gate, so a light that stopped while hidden is found where it was). Wide enough for a
    // light moving a few degrees per frame before its motion is known, and for the centroid of a
    // large window that shifts when part of it is occluded.
    double match_angle_deg = 5.0;
    double match_radius_scale = 1.0;

    // Hysteresis, in update() calls. 3 detections = 0.1 s at 30 fps before a light is shown; a
    // light missed for up to 9 updates (0.3 s: a person walking past it) keeps its id.
    int confirm_frames = 3;  // detections needed before a new light is reported (1 = at once)
    int confirm_window = 5;  // within this many updates of its first detection, else it is dropped
    int drop_frames = 10;    // consecutive misses that remove a reported light (1 = no coasting)

    // Smoothing: the fraction α by which each update moves towards the measurement. 0.25 is a time
    // constant of ~3.5 frames and cuts the jitter of a static light by 2.6×.
    double direction_smoothing = 0.25;
    double max_lag_deg = 2.0;          // the filtered direction stays this close to the measurement
    double photometry_smoothing = 0.25; // intensity, irradiance, colour, size, softness
    double max_photometry_lag = 0.2;   // the filtered irradiance stays within this fraction of the
                                       // measured one (a dimmer turned up is followed at once);
                                       // the other photometric values move with the same weight
    double velocity_smoothing = 0.5;   // of the per-frame motion used to predict where a track goes

    int max_tracks = 64; // bounds the work and memory on pathological input (strongest kept)
};

// Throws lumis::Error naming the option when one is out of range.
void validate(const LightTrackerOptions& options);

enum class LightTrackState {
    Tentative, // seen, not yet confirmed: not reported
    Confirmed, // reported, detected in the last update
    Coasting,  // reported, missed in the last update(s): keeps its last values
};

struct TrackedLight {
    int id = 0;                         // stable, never reused by this tracker (even after reset())
    Light light;                        // the filtered light (azimuth/elevation follow its direction)
    LightTrackState state = LightTrackState::Tentative;
    int frames_seen = 0;                // updates in which a detection matched it
    int frames_missed = 0;              // consecutive updates without one (0 when matched)
    int age = 0;                        // updates since it was created, counting that one
    long long first_frame = 0;          // frame_index of its first and of its last detection
    long long last_seen_frame = 0;
    glm::dvec3 measured_direction{0.0, 0.0, 1.0}; // its last matched detection (unit)
    glm::dvec3 motion_per_frame{0.0};   // smoothed tangent motion of the filtered direction
};

// The lights to show, strongest (by filtered irradiance) first, with their ids: Confirmed and
// Coasting tracks. `lights` can replace LightEstimate::lights.
struct ReportedLights {
    std::vector<Light> lights;
    std::vector<int> ids;
};

struct LightTrackerStats {
    int detections = 0;         // lights in the last input
    int invalid_detections = 0; // of those, skipped: non-finite or zero direction, non-finite values
    int matched = 0;            // continued a track
    int created = 0;            // started a tentative track
    int unassigned = 0;         // valid, unmatched, and no room for a new track (max_tracks)
    int confirmed = 0;          // tracks that became reported in the last update
    int dropped = 0;            // reported lights removed after drop_frames misses
    int discarded = 0;          // tentative tracks given up (not confirmed within the window)
    long long total_invalid = 0; // invalid detections since construction or reset()
};

class LightTracker {
public:
    // Throws lumis::Error for invalid options (see validate()).
    explicit LightTracker(LightTrackerOptions options = {});

    // Feeds one frame's detections (any order; invalid ones are skipped and counted) and returns
    // every track, tentative ones included, in order of id. Throws lumis::Error when frame_index
    // is not greater than the previous call's (call reset() when a stream restarts).
    const std::vector<TrackedLight>& update(const LightEstimate& detections, long long frame_index);

    const std::vector<TrackedLight>& tracks() const { return tracks_; }
    const ReportedLights& reportedLights() const { return reported_; }
    const LightTrackerStats& lastStats() const { return stats_; }
    const LightTrackerOptions& options() const { return options_; }

    // Forgets every track (the next update starts afresh); ids keep increasing.
    void reset();

private:
    struct Candidate {
        double angle_deg;
        int track;     // index into tracks_
        int detection; // index into valid_
    };
    void matchTier(bool established);
    void correct(std::size_t slot, const Light& detection, const glm::dvec3& direction, long long frame_index);
    void startTrack(const Light& detection, const glm::dvec3& direction, long long frame_index);
    void buildReport();

    LightTrackerOptions options_;
    std::vector<TrackedLight> tracks_;
    std::vector<double> saturated_weight_; // per track: weight of clipped measurements in its values
    ReportedLights reported_;
    LightTrackerStats stats_;
    int next_id_ = 1;
    long long last_frame_ = 0;
    bool has_frame_ = false;

    // Per-update buffers, reused.
    std::vector<const Light*> valid_;
    std::vector<glm::dvec3> valid_direction_;
    std::vector<glm::dvec3> predicted_;
    std::vector<int> match_;        // per track: index into valid_, −1 when unmatched
    std::vector<char> taken_;       // per valid detection
    std::vector<Candidate> candidates_;
    std::vector<int> order_;
};

} // namespace lumis
