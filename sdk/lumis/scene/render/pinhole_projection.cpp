#include <lumis/scene/render/pinhole_projection.hpp>

namespace lumis {

void cameraMatrices(const PinholeCamera& c, int width, int height, osg::Matrixd& view, osg::Matrixd& projection)
{
    const double flip[3] = {1.0, -1.0, -1.0};
    view.makeIdentity();
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j)
            view(j, i) = flip[i] * c.rotation[j][i]; // glm is column-major: rotation[col][row]
        view(3, i) = flip[i] * c.translation[i];
    }
    const double sx = static_cast<double>(width) / c.width, sy = static_cast<double>(height) / c.height;
    const double fx = c.fx * sx, fy = c.fy * sy, cx = (c.cx + 0.5) * sx, cy = (c.cy + 0.5) * sy;
    const double n = 0.02, f = 100.0;
    const double p[4][4] = {{2 * fx / width, 0, 1 - 2 * cx / width, 0},
                            {0, 2 * fy / height, 2 * cy / height - 1, 0},
                            {0, 0, -(f + n) / (f - n), -2 * f * n / (f - n)},
                            {0, 0, -1, 0}};
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
            projection(j, i) = p[i][j];
}

} // namespace lumis
