// LightTracker: prediction, gated greedy matching in two tiers, the bounded predictive (g-h)
// direction filter with its manoeuvre restart, the photometry filter and the confirm/coast/drop
// bookkeeping (what and why: light_tracker.hpp).
#include <lumis/core/lights/light_tracker.hpp>

#include <lumis/core/error.hpp>
#include <lumis/core/sphere/equirect.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace lumis {

namespace {

// Angle between unit vectors in radians, accurate near 0 and π (acos of the dot is not).
double angleRad(const glm::dvec3& a, const glm::dvec3& b)
{
    return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

// `a` moved by `angle` radians along the great circle towards `b` (both unit, angle below theirs).
glm::dvec3 rotateTowards(const glm::dvec3& a, const glm::dvec3& b, double angle)
{
    const glm::dvec3 t = b - glm::dot(a, b) * a; // b's part orthogonal to a
    const double tl = glm::length(t);
    if (!(tl > 0.0))
        return b; // antipodal to rounding: no preferred great circle
    return glm::normalize(std::cos(angle) * a + (std::sin(angle) / tl) * t);
}

// The point reached from unit `p` along the great circle of tangent `w`, |w| radians away; in
// `w_there` (when given) `w` carried along with it, tangent there.
glm::dvec3 expMap(const glm::dvec3& p, const glm::dvec3& w, glm::dvec3* w_there = nullptr)
{
    const double a = glm::length(w);
    if (!(a > 0.0)) {
        if (w_there)
            *w_there = w;
        return p;
    }
    const double c = std::cos(a), s = std::sin(a);
    if (w_there)
        *w_there = c * w - (s * a) * p;
    return glm::normalize(c * p + (s / a) * w);
}

// The tangent at unit `p` pointing to unit `q`, of length their angle (also in `angle`); zero when
// they coincide or are antipodal to rounding (angle π).
glm::dvec3 logMap(const glm::dvec3& p, const glm::dvec3& q, double& angle)
{
    const glm::dvec3 t = q - glm::dot(p, q) * p;
    const double tl = glm::length(t);
    angle = std::atan2(tl, glm::dot(p, q));
    if (!(tl > 0.0))
        return glm::dvec3(0.0);
    return (angle / tl) * t;
}

// Tangent `v` at unit `from` carried to unit `to` along their great circle (parallel transport:
// the part along the circle turns with it, the part across is unchanged), tangent at `to`.
glm::dvec3 transport(const glm::dvec3& v, const glm::dvec3& from, const glm::dvec3& to)
{
    glm::dvec3 out = v;
    const glm::dvec3 t = to - glm::dot(from, to) * from;
    const double tl = glm::length(t);
    if (tl > 0.0) {
        const glm::dvec3 u = t / tl; // unit tangent at `from` towards `to`
        const double a = std::atan2(tl, glm::dot(from, to));
        out += glm::dot(v, u) * ((std::cos(a) - 1.0) * u - std::sin(a) * from);
    }
    return out - glm::dot(out, to) * to; // exactly tangent despite rounding
}

// Suspected manoeuvre: a residual beyond the bound, or beyond kSuspectRatio × the track's RMS
// residual and kSuspectFloorDeg (so noise-free input is not judged by its rounding error). For
// Gaussian noise a residual exceeds 3× its RMS once in e^9 ≈ 8000 updates, and the restart needs
// two such in a row on the same side.
constexpr double kSuspectRatio = 3.0;
constexpr double kSuspectFloorDeg = 0.01;
constexpr double kResidualWeight = 0.02; // EWMA weight of the residual power (~50 updates)
constexpr double kPowerCapRatio = 2.0;   // residuals count in the power up to this × the RMS
constexpr int kResidualMinCount = 6;     // residuals needed before the noise test is used
constexpr int kMaxMemory = 1 << 20;      // caps the counters (the start-up gains reach α, β by ~17)

// Gains of the least-squares straight line through n + 1 equally spaced samples (the expanding
// memory polynomial filter of degree 1), n >= 1: g = 2(2n + 1) / ((n + 1)(n + 2)),
// h = 6 / ((n + 1)(n + 2)); 1 and 1 at n = 1 (the line through two detections).
double lineGainG(int n)
{
    const double m = static_cast<double>(n);
    return 2.0 * (2.0 * m + 1.0) / ((m + 1.0) * (m + 2.0));
}
double lineGainH(int n)
{
    const double m = static_cast<double>(n);
    return 6.0 / ((m + 1.0) * (m + 2.0));
}

bool finite(double v) { return std::isfinite(v); }
bool finite(const glm::dvec3& v) { return finite(v.x) && finite(v.y) && finite(v.z); }

// The detection's unit direction in `direction`, or false when it cannot be used: a non-finite or
// zero direction, or non-finite values that would poison the filter.
bool usableDetection(const Light& l, glm::dvec3& direction)
{
    if (!finite(l.direction) || !finite(l.color) || !finite(l.irradiance_rgb) || !finite(l.intensity) ||
        !finite(l.relative_intensity) || !finite(l.irradiance) || !finite(l.solid_angle_sr) ||
        !finite(l.angular_radius_deg) || !finite(l.shadow_softness))
        return false;
    const double peak = std::max({std::abs(l.direction.x), std::abs(l.direction.y), std::abs(l.direction.z)});
    if (!(peak > 0.0))
        return false;
    direction = glm::normalize(l.direction / peak); // scaled first: huge vectors do not overflow
    return true;
}

void setAnglesFromDirection(Light& l)
{
    l.azimuth_deg = equirect::degrees(equirect::azimuthOf(l.direction));
    l.elevation_deg = equirect::degrees(equirect::elevationOf(l.direction));
}

[[noreturn]] void invalidOption(const std::string& name, const std::string& rule, double value)
{
    throw Error("LightTrackerOptions: " + name + " " + rule + " (got " + std::to_string(value) + ")");
}

} // namespace

void validate(const LightTrackerOptions& o)
{
    const auto fraction = [](const char* name, double v, bool zero_allowed) {
        if (!finite(v) || v > 1.0 || v < 0.0 || (!zero_allowed && v == 0.0))
            invalidOption(name, zero_allowed ? "must be in [0, 1]" : "must be in (0, 1]", v);
    };
    if (!(o.match_angle_deg > 0.0 && o.match_angle_deg <= 180.0))
        invalidOption("match_angle_deg", "must be in (0, 180]", o.match_angle_deg);
    if (!finite(o.match_radius_scale) || o.match_radius_scale < 0.0)
        invalidOption("match_radius_scale", "must be finite and >= 0", o.match_radius_scale);
    if (o.confirm_frames < 1)
        invalidOption("confirm_frames", "must be >= 1", o.confirm_frames);
    if (o.confirm_window < o.confirm_frames)
        invalidOption("confirm_window", "must be >= confirm_frames (" + std::to_string(o.confirm_frames) + ")",
                      o.confirm_window);
    if (o.drop_frames < 1)
        invalidOption("drop_frames", "must be >= 1", o.drop_frames);
    fraction("direction_smoothing", o.direction_smoothing, false);
    fraction("photometry_smoothing", o.photometry_smoothing, false);
    if (o.velocity_smoothing)
        fraction("velocity_smoothing", *o.velocity_smoothing, true);
    if (!(o.max_lag_deg > 0.0 && o.max_lag_deg <= 180.0))
        invalidOption("max_lag_deg", "must be in (0, 180]", o.max_lag_deg);
    if (!finite(o.max_photometry_lag) || o.max_photometry_lag < 0.0)
        invalidOption("max_photometry_lag", "must be finite and >= 0", o.max_photometry_lag);
    if (o.max_tracks < 1)
        invalidOption("max_tracks", "must be >= 1", o.max_tracks);
}

LightTracker::LightTracker(LightTrackerOptions options) : options_(options)
{
    validate(options_);
    // β: critically damped g-h, g = 1 − θ², h = (1 − θ)², both poles of the error dynamics at θ:
    // the largest h (the shortest motion memory) whose response to a change of speed does not
    // ring. Its noise factor √((1 − θ)(1 + 4θ + 5θ²)) / (1 + θ)^1.5 is 2.43× for α = 0.25 (and
    // stays ≥ 2× up to α = 0.35); Benedict–Bordner's α² / (2 − α), twice as large, would give
    // 2.25× and overshoot. A smaller h cuts more noise but follows a change of speed later.
    const double theta = std::sqrt(1.0 - options_.direction_smoothing);
    motion_gain_ = options_.velocity_smoothing.value_or((1.0 - theta) * (1.0 - theta));
}

void LightTracker::reset()
{
    tracks_.clear();
    filter_.clear();
    reported_.clear();
    stats_ = {};
    has_frame_ = false;
}

const std::vector<TrackedLight>& LightTracker::update(const LightEstimate& detections, long long frame_index)
{
    if (has_frame_ && frame_index <= last_frame_)
        throw Error("LightTracker::update: frame_index " + std::to_string(frame_index) +
                    " is not after the previous one (" + std::to_string(last_frame_) +
                    "); call reset() when a stream restarts");
    has_frame_ = true;
    last_frame_ = frame_index;

    const long long total_invalid = stats_.total_invalid;
    stats_ = {};
    stats_.detections = static_cast<int>(detections.lights.size());
    valid_.clear();
    valid_direction_.clear();
    for (const Light& l : detections.lights) {
        glm::dvec3 direction;
        if (!usableDetection(l, direction)) {
            ++stats_.invalid_detections;
            continue;
        }
        valid_.push_back(&l);
        valid_direction_.push_back(direction);
    }
    stats_.total_invalid = total_invalid + stats_.invalid_detections;

    // Where each track should be now: its filtered direction moved by its motion since then, by at
    // most half the gate, so a light that stopped while hidden is still found where it was. From
    // its last measurement instead after a suspected manoeuvre, when the filter trails the light
    // (one that just started): the filtered direction is steadier for a noisy light, and two noisy
    // lights 2° apart keep their ids.
    const double max_step = 0.5 * equirect::radians(options_.match_angle_deg);
    predicted_.resize(tracks_.size());
    for (std::size_t i = 0; i < tracks_.size(); ++i) {
        const TrackedLight& t = tracks_[i];
        glm::dvec3 step = t.motion_per_frame * static_cast<double>(frame_index - t.last_seen_frame);
        const double length = glm::length(step);
        if (length > max_step)
            step *= max_step / length;
        const glm::dvec3& from = filter_[i].suspect ? t.measured_direction : t.light.direction;
        predicted_[i] = expMap(from, transport(step, t.light.direction, from));
    }

    // Reported lights first, so a nearby tentative track (a reflection, a spurious blob) cannot
    // take a real light's detection.
    match_.assign(tracks_.size(), -1);
    taken_.assign(valid_.size(), 0);
    matchTier(true);
    matchTier(false);

    for (std::size_t i = 0; i < tracks_.size(); ++i) {
        TrackedLight& t = tracks_[i];
        ++t.age;
        const int m = match_[i];
        if (m >= 0) {
            const auto k = static_cast<std::size_t>(m);
            correct(i, *valid_[k], valid_direction_[k], frame_index);
            ++stats_.matched;
        } else {
            ++t.frames_missed;
            if (t.state == LightTrackState::Confirmed)
                t.state = LightTrackState::Coasting;
        }
    }

    // Remove lights missed drop_frames times and tentative tracks that can no longer be confirmed.
    std::size_t kept = 0;
    for (std::size_t i = 0; i < tracks_.size(); ++i) {
        const TrackedLight& t = tracks_[i];
        bool keep = true;
        if (t.state == LightTrackState::Tentative) {
            if (t.frames_seen + (options_.confirm_window - t.age) < options_.confirm_frames) {
                keep = false;
                ++stats_.discarded;
            }
        } else if (t.frames_missed >= options_.drop_frames) {
            keep = false;
            ++stats_.dropped;
        }
        if (keep) {
            if (kept != i) {
                tracks_[kept] = tracks_[i];
                filter_[kept] = filter_[i];
            }
            ++kept;
        }
    }
    tracks_.resize(kept);
    filter_.resize(kept);

    // Unmatched detections start tracks, strongest first while there is room.
    order_.clear();
    for (std::size_t k = 0; k < valid_.size(); ++k)
        if (!taken_[k])
            order_.push_back(static_cast<int>(k));
    std::stable_sort(order_.begin(), order_.end(), [this](int a, int b) {
        return valid_[static_cast<std::size_t>(a)]->irradiance > valid_[static_cast<std::size_t>(b)]->irradiance;
    });
    for (const int k : order_) {
        const auto slot = static_cast<std::size_t>(k);
        if (tracks_.size() >= static_cast<std::size_t>(options_.max_tracks)) {
            ++stats_.unassigned;
            continue;
        }
        startTrack(*valid_[slot], valid_direction_[slot], frame_index);
        ++stats_.created;
    }

    buildReport();
    return tracks_;
}

// Greedy assignment on the smallest angles among the tracks of one tier and the detections still
// free: each track and each detection is used at most once. Ties go to the older track.
void LightTracker::matchTier(bool established)
{
    candidates_.clear();
    const double cos_match = std::cos(equirect::radians(options_.match_angle_deg));
    for (std::size_t i = 0; i < tracks_.size(); ++i) {
        const TrackedLight& t = tracks_[i];
        if ((t.state != LightTrackState::Tentative) != established || match_[i] >= 0)
            continue;
        for (std::size_t k = 0; k < valid_.size(); ++k) {
            if (taken_[k])
                continue;
            const double radius = std::max(t.light.angular_radius_deg, valid_[k]->angular_radius_deg);
            const double gate = std::min(180.0, std::max(options_.match_angle_deg, options_.match_radius_scale * radius));
            // Most pairs are far apart: a dot product rejects them before the exact angle (atan2).
            const double cos_gate = gate == options_.match_angle_deg ? cos_match : std::cos(equirect::radians(gate));
            if (glm::dot(predicted_[i], valid_direction_[k]) < cos_gate - 1e-12)
                continue;
            const double angle = equirect::degrees(angleRad(predicted_[i], valid_direction_[k]));
            if (angle <= gate)
                candidates_.push_back({angle, static_cast<int>(i), static_cast<int>(k)});
        }
    }
    std::sort(candidates_.begin(), candidates_.end(), [this](const Candidate& a, const Candidate& b) {
        if (a.angle_deg != b.angle_deg)
            return a.angle_deg < b.angle_deg;
        const int ida = tracks_[static_cast<std::size_t>(a.track)].light.id;
        const int idb = tracks_[static_cast<std::size_t>(b.track)].light.id;
        return ida != idb ? ida < idb : a.detection < b.detection;
    });
    for (const Candidate& c : candidates_) {
        const auto i = static_cast<std::size_t>(c.track);
        const auto k = static_cast<std::size_t>(c.detection);
        if (match_[i] < 0 && !taken_[k]) {
            match_[i] = c.detection;
            taken_[k] = 1;
        }
    }
}

// One filter step of a matched track towards its detection.
void LightTracker::correct(std::size_t slot, const Light& m, const glm::dvec3& direction, long long frame_index)
{
    TrackedLight& t = tracks_[slot];
    Light& f = t.light;

    correctDirection(slot, direction, frame_index);
    t.measured_direction = direction;

    // Photometry: one weight for every value, raised when needed to keep the irradiance within
    // max_photometry_lag of the measurement.
    double w = options_.photometry_smoothing;
    const double difference = std::abs(m.irradiance - f.irradiance);
    const double bound = options_.max_photometry_lag * std::abs(m.irradiance);
    if (difference > bound)
        w = std::max(w, 1.0 - bound / difference);
    const auto blend = [w](auto a, auto b) { return a + w * (b - a); };
    f.intensity = blend(f.intensity, m.intensity);
    f.relative_intensity = blend(f.relative_intensity, m.relative_intensity);
    f.irradiance_rgb = blend(f.irradiance_rgb, m.irradiance_rgb);
    f.irradiance = blend(f.irradiance, m.irradiance);
    f.solid_angle_sr = blend(f.solid_angle_sr, m.solid_angle_sr);
    f.angular_radius_deg = blend(f.angular_radius_deg, m.angular_radius_deg);
    f.shadow_softness = blend(f.shadow_softness, m.shadow_softness);
    f.color = blend(f.color, m.color);
    const double peak = std::max({f.color.r, f.color.g, f.color.b});
    if (peak > 0.0)
        f.color /= peak; // largest component 1, like a detection
    // Saturated while clipped measurements carry at least half the weight of the values: a
    // smoothed vote, so the flag does not flicker with a light hovering at the clip level.
    double& clipped = filter_[slot].saturated_weight;
    clipped = blend(clipped, m.saturated ? 1.0 : 0.0);
    f.saturated = clipped >= 0.5;

    ++t.frames_seen;
    t.frames_missed = 0;
    t.last_seen_frame = frame_index;
    if (t.state == LightTrackState::Coasting) {
        t.state = LightTrackState::Confirmed;
    } else if (t.state == LightTrackState::Tentative && t.frames_seen >= options_.confirm_frames) {
        t.state = LightTrackState::Confirmed;
        ++stats_.confirmed;
    }
}

// The direction filter of a matched track: predict, test the residual, correct (or hold, or
// restart), keep the bound.
void LightTracker::correctDirection(std::size_t slot, const glm::dvec3& z, long long frame_index)
{
    TrackedLight& t = tracks_[slot];
    FilterState& s = filter_[slot];
    const double frames = static_cast<double>(std::max(1LL, frame_index - t.last_seen_frame));
    const double max_lag = equirect::radians(options_.max_lag_deg);
    const glm::dvec3 p = t.light.direction;
    const glm::dvec3 v = t.motion_per_frame;

    const int memory = s.memory = std::min(s.memory + 1, kMaxMemory);
    const double g = std::max(options_.direction_smoothing, lineGainG(memory));
    const double h = std::max(motion_gain_, lineGainH(memory));

    // Prediction: along the great circle of the motion, for the whole gap since the last detection.
    glm::dvec3 v_predicted;
    const glm::dvec3 predicted = expMap(p, v * frames, &v_predicted);
    double phi = 0.0;
    const glm::dvec3 residual = logMap(predicted, z, phi);

    const double rms = std::sqrt(s.residual_ms);
    const bool beyond_bound = phi - max_lag > g * phi;
    const bool beyond_noise = memory >= 3 && s.residual_count >= kResidualMinCount &&
                              phi > kSuspectRatio * std::max(rms, equirect::radians(kSuspectFloorDeg));
    const bool suspect = memory >= 2 && (beyond_bound || beyond_noise);

    glm::dvec3 direction, motion;
    const double from_last = suspect ? angleRad(p, z) : 0.0;
    if (suspect && s.suspect && glm::dot(s.suspect_residual, residual) > 0.0) {
        // Restart: the line through the last two detections, then the start-up gains again.
        double angle = 0.0;
        glm::dvec3 travel; // from the last detection to this one, carried to this one
        expMap(t.measured_direction, logMap(t.measured_direction, z, angle), &travel);
        direction = z;
        motion = travel / frames;
        motion -= glm::dot(motion, z) * z;
        s.memory = 1;
        s.suspect = false;
        ++stats_.manoeuvres;
    } else if (suspect && from_last < phi) {
        // Hold: the detection is nearer where the light was than where its motion takes it (it
        // stopped, slowed or turned): correct from the last filtered direction, keep the motion.
        const double step = std::max(g * from_last, from_last - max_lag);
        direction = step >= from_last ? z : rotateTowards(p, z, step);
        motion = transport(v, p, direction);
        s.suspect = true;
        s.suspect_residual = residual;
    } else {
        // The g-h step (also for a suspect residual ahead of the prediction: an outlier of a moving
        // light is smoothed, and a light that sped up is restarted by the next one).
        const double step = std::max(g * phi, phi - max_lag);
        direction = step >= phi ? z : rotateTowards(predicted, z, step);
        motion = transport(v_predicted / frames + (h / frames) * residual, predicted, direction);
        s.suspect = suspect;
        s.suspect_residual = residual;
    }

    // The residual power, from the first residual the motion could predict (a running mean, then
    // an EWMA of ~50 updates), each capped at 2× the RMS so that the residuals of a manoeuvre do
    // not raise the level it is judged by (by at most 6 % per update; a light whose noise grows
    // 10× is learnt within ~50 updates, restarting now and then meanwhile).
    if (memory >= 2) {
        s.residual_count = std::min(s.residual_count + 1, kMaxMemory);
        double power = phi * phi;
        if (s.residual_count > kResidualMinCount) {
            const double cap = kPowerCapRatio * std::max(rms, equirect::radians(kSuspectFloorDeg));
            power = std::min(power, cap * cap);
        }
        const double w = std::max(kResidualWeight, 1.0 / static_cast<double>(s.residual_count));
        s.residual_ms += w * (power - s.residual_ms);
    }

    t.light.direction = direction;
    t.motion_per_frame = motion;
    setAnglesFromDirection(t.light);
}

void LightTracker::startTrack(const Light& detection, const glm::dvec3& direction, long long frame_index)
{
    TrackedLight t;
    t.light = detection;
    t.light.id = next_id_;
    // Unique for 2^31 − 1 tracks (a year at 60 fps with a new spurious detection every frame).
    next_id_ = next_id_ == std::numeric_limits<int>::max() ? 1 : next_id_ + 1;
    t.light.direction = direction;
    setAnglesFromDirection(t.light);
    t.frames_seen = 1;
    t.age = 1;
    t.first_frame = frame_index;
    t.last_seen_frame = frame_index;
    t.measured_direction = direction;
    if (options_.confirm_frames <= 1) {
        t.state = LightTrackState::Confirmed;
        ++stats_.confirmed;
    }
    tracks_.push_back(t);
    FilterState state;
    state.saturated_weight = detection.saturated ? 1.0 : 0.0;
    filter_.push_back(state);
}

void LightTracker::buildReport()
{
    order_.clear();
    for (std::size_t i = 0; i < tracks_.size(); ++i)
        if (tracks_[i].state != LightTrackState::Tentative)
            order_.push_back(static_cast<int>(i));
    std::sort(order_.begin(), order_.end(), [this](int a, int b) {
        const TrackedLight& ta = tracks_[static_cast<std::size_t>(a)];
        const TrackedLight& tb = tracks_[static_cast<std::size_t>(b)];
        return ta.light.irradiance != tb.light.irradiance ? ta.light.irradiance > tb.light.irradiance : ta.light.id < tb.light.id;
    });
    reported_.clear();
    for (const int i : order_)
        reported_.push_back(tracks_[static_cast<std::size_t>(i)].light);
}

} // namespace lumis
