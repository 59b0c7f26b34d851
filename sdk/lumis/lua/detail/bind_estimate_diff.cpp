#include <lumis/lua/detail/bind_estimate_diff.hpp>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include <algorithm>
#include <cmath>
#include <map>

namespace lumis::lua_detail {
namespace {

// Tracked lights by id; untracked ones by −(place + 1), so the two never collide.
std::map<long long, const Light*> byKey(const LightEstimate& estimate)
{
    std::map<long long, const Light*> lights;
    for (std::size_t k = 0; k < estimate.lights.size(); ++k) {
        const Light& light = estimate.lights[k];
        lights[light.id > 0 ? light.id : -static_cast<long long>(k + 1)] = &light;
    }
    return lights;
}

double angleDeg(const glm::dvec3& a, const glm::dvec3& b)
{
    const double la = glm::length(a), lb = glm::length(b);
    if (!(la > 0.0) || !(lb > 0.0))
        return 0.0;
    return glm::degrees(std::acos(std::clamp(glm::dot(a, b) / (la * lb), -1.0, 1.0)));
}

} // namespace

bool lightsChanged(const LightEstimate& before, const LightEstimate& now, double moved_deg, double irradiance_change)
{
    const auto a = byKey(before), b = byKey(now);
    if (a.size() != b.size())
        return true;
    for (const auto& [key, light] : b) {
        const auto it = a.find(key);
        if (it == a.end() || angleDeg(it->second->direction, light->direction) > moved_deg)
            return true;
    }
    const double reference = std::max(std::abs(before.total_irradiance), 1e-12);
    return std::abs(now.total_irradiance - before.total_irradiance) > irradiance_change * reference;
}

void appendLightEvents(const LightEstimate& before, const LightEstimate& now, std::vector<BehaviourEvent>& events)
{
    const auto a = byKey(before), b = byKey(now);
    for (const auto& [key, light] : a)
        if (!b.count(key)) {
            BehaviourEvent e;
            e.type = BehaviourEventType::LightOff;
            e.light = *light;
            events.push_back(std::move(e));
        }
    for (const auto& [key, light] : b)
        if (!a.count(key)) {
            BehaviourEvent e;
            e.type = BehaviourEventType::LightOn;
            e.light = *light;
            events.push_back(std::move(e));
        }
}

void appendPlaneEvents(const std::vector<TrackedPlane>& before, const std::vector<TrackedPlane>& now,
                       std::vector<BehaviourEvent>& events)
{
    const auto has = [](const std::vector<TrackedPlane>& planes, int id) {
        return std::any_of(planes.begin(), planes.end(), [id](const TrackedPlane& p) { return p.id == id; });
    };
    for (const TrackedPlane& p : before)
        if (!has(now, p.id)) {
            BehaviourEvent e;
            e.type = BehaviourEventType::PlaneLost;
            e.plane = p;
            events.push_back(std::move(e));
        }
    for (const TrackedPlane& p : now)
        if (!has(before, p.id)) {
            BehaviourEvent e;
            e.type = BehaviourEventType::PlaneFound;
            e.plane = p;
            events.push_back(std::move(e));
        }
}

} // namespace lumis::lua_detail
