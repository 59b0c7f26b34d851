#include "support/polarized_scene.hpp"

#include <lumis/core/polarization/fresnel.hpp>
#include <lumis/core/sphere/equirect.hpp>

#include <opencv2/core.hpp>

#include <cmath>
#include <random>

namespace lumis::test {
namespace {

struct Layers {
    cv::Mat unpolarized;               // lamps, wall, room
    std::vector<cv::Mat> reflections;  // one per lamp
    PolarizedRoomTruth truth;
};

Layers renderLayers(const PolarizedRoom& room)
{
    Layers layers;
    SyntheticScene base;
    base.width = room.width;
    base.background_kind = Background::Uniform;
    base.background = room.background;
    base.lights = room.lamps;
    if (room.white_wall)
        base.lights.push_back({directionFromDegrees(90.0, 5.0), 25.0, room.background * room.wall_brightness});
    layers.unpolarized = renderSyntheticPanorama(base).rgb;
    for (const DiscLight& lamp : room.lamps) {
        layers.truth.lamps.push_back(lamp.direction);
        if (!room.mirror_lamps)
            continue;
        const glm::dvec3 mirrored(lamp.direction.x, lamp.direction.y, -lamp.direction.z);
        // The floor's normal is +Z: the angle of incidence is the angle from the zenith.
        const double incidence = equirect::degrees(std::acos(std::min(1.0, std::abs(lamp.direction.z))));
        const FresnelReflectance f = fresnelReflectance(room.floor_ior, incidence);
        SyntheticScene refl;
        refl.width = room.width;
        refl.background = glm::dvec3(0.0);
        refl.lights.push_back({mirrored, lamp.angular_radius_deg, lamp.radiance * f.unpolarized()});
        layers.reflections.push_back(renderSyntheticPanorama(refl).rgb);
        layers.truth.reflections.push_back(mirrored);
        layers.truth.reflection_dolp.push_back(reflectedDegreeOfPolarization(room.floor_ior, incidence));
        layers.truth.reflection_incidence_deg.push_back(incidence);
    }
    return layers;
}

} // namespace

std::vector<PolarizedCapture> renderPolarizedRoom(const PolarizedRoom& room, const std::vector<double>& analyser_deg,
                                                  PolarizedRoomTruth* truth)
{
    const Layers layers = renderLayers(room);
    std::mt19937 rng(room.seed);
    std::normal_distribution<float> gauss(0.0f, 1.0f);
    std::vector<PolarizedCapture> captures;
    for (double alpha : analyser_deg) {
        // I(α) = ½ S0 (1 + DoLP cos 2(α − AoLP)); a floor reflection's s-polarization is horizontal
        // (AoLP 90°), the rest is unpolarized.
        cv::Mat image = 0.5 * layers.unpolarized;
        for (std::size_t k = 0; k < layers.reflections.size(); ++k) {
            const double gain = 0.5 * (1.0 + layers.truth.reflection_dolp[k] * std::cos(2.0 * equirect::radians(alpha - 90.0)));
            image += gain * layers.reflections[k];
        }
        if (room.read_sigma > 0.0 || room.shot_gain > 0.0)
            for (int y = 0; y < image.rows; ++y)
                for (int x = 0; x < image.cols; ++x) {
                    cv::Vec3f& p = image.at<cv::Vec3f>(y, x);
                    for (int c = 0; c < 3; ++c) {
                        const double sigma = std::sqrt(room.read_sigma * room.read_sigma + room.shot_gain * std::max(0.0f, p[c]));
                        p[c] += static_cast<float>(sigma) * gauss(rng);
                    }
                }
        PolarizedCapture capture;
        capture.analyser_deg = alpha;
        capture.image = makePanorama(image, "polarized room at " + std::to_string(alpha) + "°");
        captures.push_back(std::move(capture));
    }
    if (truth)
        *truth = layers.truth;
    return captures;
}

Panorama renderUnpolarizedRoom(const PolarizedRoom& room)
{
    const Layers layers = renderLayers(room);
    cv::Mat image = layers.unpolarized.clone();
    for (const cv::Mat& r : layers.reflections)
        image += r;
    return makePanorama(image, "polarized room without a polarizer");
}

Panorama renderThroughFilterChain(const PolarizedRoom& room, const FilterChain& chain, double exposure)
{
    const Layers layers = renderLayers(room);
    cv::Mat image = chain.transmissionUnpolarized() * layers.unpolarized;
    for (std::size_t k = 0; k < layers.reflections.size(); ++k)
        image += chain.apply(partiallyPolarized(1.0, layers.truth.reflection_dolp[k], 90.0)).s0 * layers.reflections[k];
    return toLowDynamicRange(makePanorama(image, "polarized room through the films"), exposure);
}

} // namespace lumis::test
