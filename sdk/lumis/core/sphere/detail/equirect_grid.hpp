#pragma once
// Per-row and per-column trigonometry of an equirectangular grid, computed once per size and
// reused every frame: a pixel's direction is (sin_az[i] cos_el[j], cos_az[i] cos_el[j], sin_el[j]).
#include <glm/vec3.hpp>

#include <vector>

namespace lumis {

class EquirectGrid {
public:
    EquirectGrid() = default;
    EquirectGrid(int width, int height) { resize(width, height); }

    // Recomputes the tables only when the size changes.
    void resize(int width, int height);

    int width() const { return width_; }
    int height() const { return height_; }

    glm::dvec3 direction(int i, int j) const
    {
        return {sin_az_[i] * cos_el_[j], cos_az_[i] * cos_el_[j], sin_el_[j]};
    }
    double solidAngle(int j) const { return solid_angle_[j]; }
    double sinElevation(int j) const { return sin_el_[j]; }
    double cosElevation(int j) const { return cos_el_[j]; }
    double sinAzimuth(int i) const { return sin_az_[i]; }
    double cosAzimuth(int i) const { return cos_az_[i]; }

private:
    int width_ = 0;
    int height_ = 0;
    std::vector<double> sin_el_, cos_el_, sin_az_, cos_az_, solid_angle_;
};

} // namespace lumis
