// LightTracker: prediction, gated greedy matching in two tiers, the bounded-lag filter and the
// confirm/coast/drop bookkeeping (what and why: light_tracker.hpp).
#include "core/pipeline/light_tracker.hpp"

#include "core/error.hpp"
#include "core/sphere/equirect.hpp"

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
    fraction("velocity_smoothing", o.velocity_smoothing, true);
    if (!(o.max_lag_deg > 0.0 && o.max_lag_deg <= 180.0))
        invalidOption("max_lag_deg", "must be in (0, 180]", o.max_lag_deg);
    if (!finite(o.max_photometry_lag) || o.max_photometry_lag < 0.0)
        invalidOption("max_photometry_lag", "must be finite and >= 0", o.max_photometry_lag);
    if (o.max_tracks < 1)
        invalidOption("max_tracks", "must be >= 1", o.max_tracks);
}

LightTracker::LightTracker(LightTrackerOptions options) : options_(options) { validate(options_); }

void LightTracker::reset()
{
    tracks_.clear();
    saturated_weight_.clear();
    reported_.lights.clear();
    reported_.ids.clear();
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

    // Where each track should be now: its last measurement moved by its motion since then, by at
    // most half the gate, so a light that stopped while hidden is still found where it was.
    const double max_step = 0.5 * equirect::radians(options_.match_angle_deg);
    predicted_.resize(tracks_.size());
    for (std::size_t i = 0; i < tracks_.size(); ++i) {
        const TrackedLight& t = tracks_[i];
        glm::dvec3 step = t.motion_per_frame * static_cast<double>(frame_index - t.last_seen_frame);
        const double length = glm::length(step);
        if (length > max_step)
            step *= max_step / length;
        predicted_[i] = glm::normalize(t.measured_direction + step);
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
                saturated_weight_[kept] = saturated_weight_[i];
            }
            ++kept;
        }
    }
    tracks_.resize(kept);
    saturated_weight_.resize(kept);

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
        const int ida = tracks_[static_cast<std::size_t>(a.track)].id;
        const int idb = tracks_[static_cast<std::size_t>(b.track)].id;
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

    // Direction: move α of the way along the great circle, and at least far enough to end within
    // max_lag of the measurement.
    const glm::dvec3 before = f.direction;
    const double theta = angleRad(f.direction, direction);
    const double step = std::max(options_.direction_smoothing * theta, theta - equirect::radians(options_.max_lag_deg));
    f.direction = step >= theta ? direction : rotateTowards(f.direction, direction, step);
    setAnglesFromDirection(f);

    // Motion of the filtered direction per frame (smooth even for a noisy light), kept tangent.
    const double frames = static_cast<double>(std::max(1LL, frame_index - t.last_seen_frame));
    t.motion_per_frame += options_.velocity_smoothing * ((f.direction - before) / frames - t.motion_per_frame);
    t.motion_per_frame -= glm::dot(t.motion_per_frame, f.direction) * f.direction;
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
    double& clipped = saturated_weight_[slot];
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

void LightTracker::startTrack(const Light& detection, const glm::dvec3& direction, long long frame_index)
{
    TrackedLight t;
    t.id = next_id_;
    // Unique for 2^31 − 1 tracks (a year at 60 fps with a new spurious detection every frame).
    next_id_ = next_id_ == std::numeric_limits<int>::max() ? 1 : next_id_ + 1;
    t.light = detection;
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
    saturated_weight_.push_back(detection.saturated ? 1.0 : 0.0);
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
        return ta.light.irradiance != tb.light.irradiance ? ta.light.irradiance > tb.light.irradiance : ta.id < tb.id;
    });
    reported_.lights.clear();
    reported_.ids.clear();
    for (const int i : order_) {
        reported_.lights.push_back(tracks_[static_cast<std::size_t>(i)].light);
        reported_.ids.push_back(tracks_[static_cast<std::size_t>(i)].id);
    }
}

} // namespace lumis
