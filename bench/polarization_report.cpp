// Precision and recall of the lights with and without polarization, over a sweep of reflection
// angles and noise levels, on the polarized test room (tests/support/polarized_scene.hpp): three
// unpolarized lamps (3300× the room) at one elevation above a glass-like floor (n = 1.5) that
// mirrors them, the white wall, noise σ² = read² + gain × signal per capture, the read noise given
// as a fraction of the reflection's radiance. Prints the table of
// docs/polarization.md. Usage: polarization_report [width]
#include <lumis/core/lights/detect_incident_lights.hpp>
#include <lumis/core/polarization/false_light.hpp>
#include <lumis/core/polarization/fresnel.hpp>
#include "support/polarized_scene.hpp"

#include <cstdio>
#include <string>

namespace {

struct Score {
    int lamps_found = 0, reported = 0, reflections_reported = 0;
};

Score score(const std::vector<lumis::Light>& lights, const lumis::test::PolarizedRoomTruth& truth)
{
    Score s;
    s.reported = static_cast<int>(lights.size());
    for (const lumis::Light& l : lights) {
        for (const glm::dvec3& d : truth.lamps)
            if (lumis::test::angleBetweenDeg(l.direction, d) < 0.5)
                ++s.lamps_found;
        for (const glm::dvec3& d : truth.reflections)
            if (lumis::test::angleBetweenDeg(l.direction, d) < 0.5)
                ++s.reflections_reported;
    }
    return s;
}

double ratio(int a, int b) { return b > 0 ? static_cast<double>(a) / b : 1.0; }

} // namespace

int main(int argc, char** argv)
{
    const int width = argc > 1 ? std::stoi(argv[1]) : 1024;
    const std::vector<double> angles{0.0, 45.0, 90.0, 135.0};
    const double noise_levels[] = {0.0, 0.03, 0.1, 0.3, 1.0}; // read σ per pixel ÷ the reflection's radiance
    std::printf("| incidence | reflection DoLP | noise σ / reflection | without: precision | recall | with: precision | recall | reflections rejected |\n");
    std::printf("| --- | --- | --- | --- | --- | --- | --- | --- |\n");
    int total_without_fp = 0, total_with_fp = 0, total_lamps = 0, total_found_with = 0;
    for (double elevation : {5.0, 15.0, 25.0, 35.0, 45.0, 55.0, 65.0, 75.0, 85.0}) {
        for (double noise : noise_levels) {
            lumis::test::PolarizedRoom room;
            room.width = width;
            for (double az : {-150.0, -60.0, 30.0}) // clear of the white wall (azimuth 90°)
                room.lamps.push_back({lumis::test::directionFromDegrees(az, elevation), 2.0, {1000.0, 970.0, 900.0}});
            const double reflection = 1000.0 * lumis::fresnelReflectance(1.5, 90.0 - elevation).unpolarized();
            room.read_sigma = noise * reflection;
            room.shot_gain = 0.002;
            room.seed = static_cast<std::uint32_t>(elevation * 10 + noise * 100);
            lumis::test::PolarizedRoomTruth truth;
            const auto captures = lumis::test::renderPolarizedRoom(room, angles, &truth);
            const lumis::StokesImage stokes = lumis::computeStokes(captures);
            // Without polarization: the same room as one unfiltered (noisy) capture sees it, S0.
            const lumis::LightEstimate without = lumis::detectIncidentLights(stokes.intensity("S0"));
            lumis::LightEstimate with = without;
            lumis::rejectFalseLights(with, stokes);
            const Score a = score(without.lights, truth), b = score(with.lights, truth);
            const int n = static_cast<int>(truth.lamps.size());
            std::printf("| %.0f° | %.3f | %.2f | %.2f | %.2f | %.2f | %.2f | %d of %d |\n", 90.0 - elevation, truth.reflection_dolp[0], noise,
                        ratio(a.lamps_found, a.reported), ratio(a.lamps_found, n), ratio(b.lamps_found, b.reported),
                        ratio(b.lamps_found, n), a.reflections_reported - b.reflections_reported, a.reflections_reported);
            total_without_fp += a.reported - a.lamps_found;
            total_with_fp += b.reported - b.lamps_found;
            total_lamps += n;
            total_found_with += b.lamps_found;
        }
    }
    std::printf("\nfalse lights without polarization: %d, with: %d; lamps kept with polarization: %d of %d\n", total_without_fp,
                total_with_fp, total_found_with, total_lamps);
    return 0;
}
