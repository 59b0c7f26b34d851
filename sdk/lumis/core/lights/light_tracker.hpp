#pragma once
// Temporal filtering of detected lights for the live pipeline: each real light keeps one id from
// frame to frame, its direction and values are smoothed within bounds, and lights appear and
// disappear with hysteresis, so a rig built from the lights neither flickers nor jitters nor
// renumbers.
//
//  - Identity: detections are matched to tracks on 3D unit vectors (no azimuth, so the seam and the
//    poles are ordinary places), greedily by the smallest angle to each track's predicted
//    direction, within a gate. Confirmed and coasting lights are matched before tentative ones.
//  - Direction: a predictive (alpha-beta, g-h) filter on the sphere. Each matched update first
//    moves the filtered direction along the great circle of its motion estimate by that motion ×
//    the frame-index gap (the prediction), then α of the way towards the measurement, and adds
//    β × the residual (per frame) to the motion; all on 3D unit and tangent vectors. So a light
//    moving at a constant angular velocity is followed without lag (the pure lag filter this
//    replaced trailed it by min(ω (1 − α) / α, max_lag_deg): 2° at 1.4°/frame), and a static
//    light's noise is cut by √((1 − θ)(1 + 4θ + 5θ²)) / (1 + θ)^1.5, θ = √(1 − α): 0.41 (2.4×)
//    for α = 0.25 (the lag filter's √(α / (2 − α)) = 0.38 was bought with its lag), as long as
//    max_lag_deg is well above the noise (≥ 4× its per-axis σ). β defaults to the critically
//    damped (1 − θ)² (0.018 for α = 0.25): the largest β whose response does not ring.
//    Bound: after every matched update the filtered direction is at most `max_lag_deg` from that
//    update's measurement (from the prediction it moves by max(α·φ, φ − max_lag) towards a
//    measurement φ away).
//    Start: a new track's gains are those of the least-squares line through its detections
//    (1 and 1, then 0.83 and 0.5, …) until they fall to α and β (~17 updates), so a light moving
//    from its first detection is followed exactly from its second.
//    Manoeuvres: a residual the motion does not explain (one the bound clips, or above 3× the
//    track's RMS residual and 0.01°) is suspect. When the detection is nearer the last filtered
//    direction than the prediction (the light stopped, slowed or turned), that update corrects
//    from the last filtered direction, keeping the motion, so a light that stops is not carried
//    past where it stopped; otherwise it is an ordinary update (an outlier moves the filter α of
//    the way, like any detection). A second suspect residual in a row on the same side restarts
//    the filter on the line through the last two detections (LightTrackerStats::manoeuvres). A
//    clean start thus trails by (1 − α) ω for one update, and a clean stop is not overshot. A
//    change of speed below ~3× the residual's RMS (a slow light in heavy noise) passes for noise
//    and gets the g-h response: a stop is overshot by up to ~2.2 ω, then settles.
//    Coasting tracks keep their last filtered values and are not extrapolated: a light that was
//    switched off or is hidden stays where it was last seen (only the prediction used to match it
//    moves, by at most half the gate).
//  - Photometry: exponential, every value with one weight, raised when needed to keep the filtered
//    irradiance within max_photometry_lag of the measurement.
//  - Hysteresis: a new light is reported after `confirm_frames` detections within its first
//    `confirm_window` updates. A reported light that is not detected is kept with its last values
//    (Coasting) and removed on its `drop_frames`-th consecutive miss: a light switched off is still
//    reported for drop_frames − 1 updates, then gone; a shorter gap keeps its id.
//
// "Frames" here are update() calls: a pipeline that runs detection every N frames calls update()
// every N frames and the hysteresis counts those calls. frame_index only scales motion (the
// direction prediction is per frame) and must increase from call to call.
#include <lumis/core/lights/light_estimate.hpp>

#include <glm/vec3.hpp>

#include <cstddef>
#include <optional>
#include <vector>

namespace lumis {

struct LightTrackerOptions {
    // A detection may continue a track when it lies within
    // max(match_angle_deg, match_radius_scale × the larger of their angular radii) of the track's
    // predicted direction: its filtered direction (its last measurement after a suspected
    // manoeuvre) moved by its motion per frame × the frame gap (by at most half the gate, so a
    // light that stopped while hidden is found where it was). Wide enough for a
    // light moving a few degrees per frame before its motion is known, and for the centroid of a
    // large window that shifts when part of it is occluded.
    double match_angle_deg = 5.0;
    double match_radius_scale = 1.0;

    // Hysteresis, in update() calls. 3 detections = 0.1 s at 30 fps before a light is shown; a
    // light missed for up to 9 updates (0.3 s: a person walking past it) keeps its id.
    int confirm_frames = 3;  // detections needed before a new light is reported (1 = at once)
    int confirm_window = 5;  // within this many updates of its first detection, else it is dropped
    int drop_frames = 10;    // consecutive misses that remove a reported light (1 = no coasting)

    // Smoothing: the fraction α by which each update moves from the prediction towards the
    // measurement. 0.25 cuts the jitter of a static light by 2.4× (with the default β).
    double direction_smoothing = 0.25;
    double max_lag_deg = 2.0;          // the filtered direction stays this close to the measurement
    double photometry_smoothing = 0.25; // intensity, irradiance, colour, size, softness
    double max_photometry_lag = 0.2;   // the filtered irradiance stays within this fraction of the
                                       // measured one (a dimmer turned up is followed at once);
                                       // the other photometric values move with the same weight
    // β: the fraction of the residual (per frame) added to the motion estimate, which predicts the
    // direction and where to match. Unset: critically damped for α, (1 − √(1 − α))² (0.018 for
    // 0.25). Any larger β rings (Benedict–Bordner's α² / (2 − α) = 0.036 follows a change of speed
    // sooner, overshoots a little and cuts the jitter only 2.25×); a smaller one is more sluggish.
    std::optional<double> velocity_smoothing;

    int max_tracks = 64; // bounds the work and memory on pathological input (strongest kept)
};

// Throws lumis::Error naming the option when one is out of range.
void validate(const LightTrackerOptions& options);

enum class LightTrackState {
    Tentative, // seen, not yet confirmed: not reported
    Confirmed, // reported, detected in the last update
    Coasting,  // reported, missed in the last update(s): keeps its last values (not extrapolated)
};

struct TrackedLight {
    Light light;                        // the filtered light (azimuth/elevation follow its direction);
                                        // light.id: stable, never reused by this tracker (even after reset())
    LightTrackState state = LightTrackState::Tentative;
    int frames_seen = 0;                // updates in which a detection matched it
    int frames_missed = 0;              // consecutive updates without one (0 when matched)
    int age = 0;                        // updates since it was created, counting that one
    long long first_frame = 0;          // frame_index of its first and of its last detection
    long long last_seen_frame = 0;
    glm::dvec3 measured_direction{0.0, 0.0, 1.0}; // its last matched detection (unit)
    glm::dvec3 motion_per_frame{0.0};   // the filter's motion estimate: radians per frame, tangent at
                                        // light.direction (kept, not applied, while coasting)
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
    int manoeuvres = 0;         // matched tracks whose motion filter restarted (started, stopped, turned)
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
    // The lights to show, strongest (by filtered irradiance) first, each with its id: Confirmed and
    // Coasting tracks. They can replace LightEstimate::lights.
    const std::vector<Light>& reportedLights() const { return reported_; }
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
    void correctDirection(std::size_t slot, const glm::dvec3& direction, long long frame_index);
    void startTrack(const Light& detection, const glm::dvec3& direction, long long frame_index);
    void buildReport();

    // Per track, beside tracks_: the filter state that is not part of TrackedLight.
    struct FilterState {
        double saturated_weight = 0.0; // weight of clipped measurements in its values
        int memory = 0;                // updates since the motion estimate (re)started: start-up gains
        int residual_count = 0;        // residuals in residual_ms (capped)
        double residual_ms = 0.0;      // mean square residual angle, rad² (a running mean, then EWMA)
        bool suspect = false;          // the last update's residual was a suspected manoeuvre
        glm::dvec3 suspect_residual{0.0}; // that residual (tangent at its prediction)
    };

    LightTrackerOptions options_;
    double motion_gain_ = 0.0; // β (options_.velocity_smoothing or the critically damped value)
    std::vector<TrackedLight> tracks_;
    std::vector<FilterState> filter_;
    std::vector<Light> reported_;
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
