#include "option_values.hpp"

#include <cmath>
#include <exception>

#ifdef LUMIS_HAVE_SCENE
#include <lumis/scene/ar/ar_scene.hpp>
static_assert(lumis::cli::kMaxFrameSide == lumis::kMaxArCameraSide && lumis::cli::kMaxFramePixels == lumis::kMaxArCameraPixels,
              "the command line's frame sizes are the scene layer's camera limit");
#endif

namespace lumis::cli {

bool parseNumber(const std::string& text, double& value)
{
    try {
        std::size_t used = 0;
        value = std::stod(text, &used);
        return used == text.size();
    } catch (const std::exception&) {
        return false;
    }
}

bool parseWholeNumber(const std::string& text, int& value)
{
    double v = 0.0;
    if (!parseNumber(text, v) || v < 0 || v > 1e9 || v != static_cast<int>(v))
        return false;
    value = static_cast<int>(v);
    return true;
}

bool parseFrameSize(const std::string& text, int& width, int& height)
{
    const auto x = text.find('x');
    int w = 0, h = 0;
    if (x == std::string::npos || !parseWholeNumber(text.substr(0, x), w) || !parseWholeNumber(text.substr(x + 1), h) ||
        w < kMinFrameSide || h < kMinFrameSide || w > kMaxFrameSide || h > kMaxFrameSide ||
        static_cast<long long>(w) * h > kMaxFramePixels)
        return false;
    width = w;
    height = h;
    return true;
}

std::string frameSizeLimit()
{
    return "each side " + std::to_string(kMinFrameSide) + " to " + std::to_string(kMaxFrameSide) + ", at most " +
           std::to_string(kMaxFramePixels >> 20) + " Mpx";
}

ReadValue readNumber(double& value)
{
    return [&value](const std::string& text) -> std::string {
        double v = 0.0;
        if (!parseNumber(text, v) || !std::isfinite(v))
            return "needs a number";
        value = v;
        return {};
    };
}

ReadValue readPositive(double& value, const std::string& what)
{
    return [&value, what](const std::string& text) -> std::string {
        double v = 0.0;
        if (!parseNumber(text, v) || !std::isfinite(v) || !(v > 0.0))
            return "needs a positive " + what;
        value = v;
        return {};
    };
}

ReadValue readWhole(int& value, int min, int max, const std::string& needs)
{
    return [&value, min, max, needs](const std::string& text) -> std::string {
        int v = 0;
        if (!parseWholeNumber(text, v) || v < min || v > max)
            return needs;
        value = v;
        return {};
    };
}

ReadValue readFrameSize(int& width, int& height)
{
    return [&width, &height](const std::string& text) -> std::string {
        if (!parseFrameSize(text, width, height))
            return "needs WxH, each side " + std::to_string(kMinFrameSide) + " to " + std::to_string(kMaxFrameSide) +
                   " and at most " + std::to_string(kMaxFramePixels) + " pixels";
        return {};
    };
}

} // namespace lumis::cli
