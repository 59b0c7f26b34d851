#pragma once
// Spherical harmonics as JSON: [[r, g, b] × 9] in the documented order.
#include <lumis/core/environment/spherical_harmonics.hpp>

#include <nlohmann/json.hpp>

namespace lumis::cli {

inline nlohmann::json shToJson(const SphericalHarmonics& sh)
{
    nlohmann::json out = nlohmann::json::array();
    for (const glm::dvec3& c : sh.coefficients)
        out.push_back({c.r, c.g, c.b});
    return out;
}

} // namespace lumis::cli
