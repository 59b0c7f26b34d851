#include <lumis/core/composite/shadow_ratio.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <numbers>

namespace lumis {

const char* toString(CompositeForm form)
{
    return form == CompositeForm::Ratio ? "ratio" : "differential";
}

glm::dvec3 shadowFactor(CompositeForm form, const glm::dvec3& unoccluded, const glm::dvec3& occluded,
                        const glm::dvec3& catcher_albedo, const glm::dvec3& camera_radiance)
{
    glm::dvec3 factor{1.0};
    for (int c = 0; c < 3; ++c) {
        const double change = unoccluded[c] - occluded[c];
        double f = 1.0;
        if (form == CompositeForm::Ratio && unoccluded[c] > 0.0)
            f = 1.0 - change / unoccluded[c];
        else if (form == CompositeForm::Differential && camera_radiance[c] > 0.0)
            f = 1.0 - catcher_albedo[c] / std::numbers::pi * change / camera_radiance[c];
        factor[c] = std::clamp(f, 0.0, 1.0);
    }
    return factor;
}

double sphereFormFactor(const glm::dvec3& p, const glm::dvec3& n, const glm::dvec3& centre, double radius)
{
    const glm::dvec3 d = centre - p;
    const double dist = glm::length(d);
    if (!(dist > radius * kOwnSphereTolerance))
        return 0.0; // on or in the sphere: the surface of the object it stands for
    const double s = radius / dist;
    const double c = glm::dot(n, d) / dist;
    if (c >= s)
        return s * s * c;
    if (c <= -s)
        return 0.0;
    return s * s * (c + s) * (c + s) / (4.0 * s);
}

} // namespace lumis
