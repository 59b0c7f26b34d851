#include <lumis/core/sphere/detail/equirect_grid.hpp>

#include <lumis/core/sphere/equirect.hpp>

namespace lumis {

void EquirectGrid::resize(int width, int height)
{
    if (width == width_ && height == height_)
        return;
    width_ = width;
    height_ = height;
    const auto w = static_cast<std::size_t>(width);
    const auto h = static_cast<std::size_t>(height);
    sin_el_.resize(h);
    cos_el_.resize(h);
    solid_angle_.resize(h);
    sin_az_.resize(w);
    cos_az_.resize(w);
    for (int j = 0; j < height; ++j) {
        const double el = equirect::kPi * (0.5 - (j + 0.5) / height);
        sin_el_[j] = std::sin(el);
        cos_el_[j] = std::cos(el);
        solid_angle_[j] = equirect::pixelSolidAngle(j, width, height);
    }
    for (int i = 0; i < width; ++i) {
        const double az = 2.0 * equirect::kPi * ((i + 0.5) / width - 0.5);
        sin_az_[i] = std::sin(az);
        cos_az_[i] = std::cos(az);
    }
}

} // namespace lumis
