// The usage example of README.md and docs/lights.md, compiled and run by the tests so that it
// cannot rot. Usage: lights_usage PANO
#include <lumis/core/error.hpp>
#include <lumis/core/image/image_io.hpp>
#include <lumis/core/lights/detect_incident_lights.hpp>

#include <cstdio>

int main(int argc, char** argv)
{
    if (argc != 2) {
        std::fprintf(stderr, "usage: lights_usage PANO\n");
        return 2;
    }
    try {
        // [usage]
        lumis::Panorama pano = lumis::loadPanorama(argv[1]); // throws lumis::Error with the reason
        lumis::LightDetectionOptions options;                // defaults: sphere mode, working width 1024
        lumis::LightDetector detector;                       // keeps its buffers between frames
        lumis::LightEstimate estimate = detector.detect(pano, options);
        for (const lumis::Light& light : estimate.lights)    // strongest (by irradiance) first
            std::printf("towards (%.4f, %.4f, %.4f), colour (%.3f, %.3f, %.3f), irradiance %.4g, softness %.2f%s\n",
                        light.direction.x, light.direction.y, light.direction.z, light.color.r, light.color.g,
                        light.color.b, light.irradiance, light.shadow_softness,
                        light.saturated ? " (clipped: a lower bound)" : "");
        // [usage]
        return estimate.lights.empty() ? 1 : 0;
    } catch (const lumis::Error& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 1;
    }
}
