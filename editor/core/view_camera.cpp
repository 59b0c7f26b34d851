#include <editor/core/view_camera.hpp>

#include <lumis/scene/render/pinhole_projection.hpp>

#include <glm/geometric.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/matrix.hpp>
#include <osg/Matrixd>

#include <algorithm>
#include <cmath>

namespace lumis::editor {

glm::dvec3 ViewCamera::eye() const { return glm::dvec3(glm::inverse(view)[3]); }

std::optional<glm::dvec2> ViewCamera::project(const glm::dvec3& world) const
{
    const glm::dvec4 clip = projection * view * glm::dvec4(world, 1.0);
    if (!(clip.w > 1e-12))
        return std::nullopt;
    const double x = clip.x / clip.w, y = clip.y / clip.w;
    const glm::dvec2 pixel((x + 1.0) * 0.5 * width, (1.0 - y) * 0.5 * height);
    if (!std::isfinite(pixel.x) || !std::isfinite(pixel.y))
        return std::nullopt;
    return pixel;
}

Ray ViewCamera::ray(const glm::dvec2& pixel) const
{
    const glm::dmat4 inverse = glm::inverse(projection * view);
    const glm::dvec4 ndc(2.0 * pixel.x / width - 1.0, 1.0 - 2.0 * pixel.y / height, -1.0, 1.0);
    const glm::dvec4 near_point = inverse * ndc;
    Ray r;
    r.origin = eye();
    r.direction = glm::normalize(glm::dvec3(near_point) / near_point.w - r.origin);
    return r;
}

double ViewCamera::worldPerPixel(const glm::dvec3& world) const
{
    // At depth d a pixel spans 2 d / (P[1][1] · height) metres (P[1][1] = cot(fov_y / 2)).
    const double depth = std::max(std::abs((view * glm::dvec4(world, 1.0)).z), 1e-6);
    return 2.0 * depth / (std::abs(projection[1][1]) * height);
}

ViewCamera arViewCamera(const PinholeCamera& camera, double width, double height)
{
    osg::Matrixd view, projection;
    cameraMatrices(camera, static_cast<int>(std::lround(width)), static_cast<int>(std::lround(height)), view,
                   projection);
    ViewCamera c;
    c.view = glm::make_mat4(view.ptr());
    c.projection = glm::make_mat4(projection.ptr());
    c.width = width;
    c.height = height;
    return c;
}

osg::Matrixd toOsgMatrix(const glm::dmat4& m) { return osg::Matrixd(glm::value_ptr(m)); }

} // namespace lumis::editor
