#include <lumis/core/image/panorama.hpp>

#include <lumis/core/error.hpp>

#include <opencv2/core.hpp>

namespace lumis {

Panorama makePanorama(cv::Mat rgb, std::string source, float clip_level)
{
    if (rgb.empty())
        throw Error("panorama '" + source + "' is empty (0 pixels)");
    if (rgb.type() != CV_32FC3)
        throw Error("panorama '" + source + "' must be 3-channel float (CV_32FC3), got " +
                    cv::typeToString(rgb.type()));
    if (rgb.cols != 2 * rgb.rows)
        throw Error("panorama '" + source + "' is " + std::to_string(rgb.cols) + "x" +
                    std::to_string(rgb.rows) +
                    ": an equirectangular panorama must be twice as wide as it is high");
    if (!(clip_level > 0.0f))
        throw Error("panorama '" + source + "': clip level must be positive");
    Panorama p;
    p.rgb = std::move(rgb);
    p.source = std::move(source);
    p.clip_level = clip_level;
    return p;
}

} // namespace lumis
