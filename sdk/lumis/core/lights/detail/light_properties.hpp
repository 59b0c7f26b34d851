#pragma once
// Derived light quantities shared by both detection modes.
#include <lumis/core/lights/light_estimate.hpp>

namespace lumis {

// Radius of the spherical cap with this solid angle: Ω = 2π (1 − cos r). Degrees.
double angularRadiusDegFromSolidAngle(double solid_angle_sr);

// Penumbra width grows with tan(r) of the light's angular radius r; softness is that width
// relative to a 15° light's (and clamped to [0, 1]): the sun (0.27°) ≈ 0.02, a 3° lamp ≈ 0.2,
// a 15° softbox or larger = 1.
double shadowSoftnessFromAngularRadius(double angular_radius_deg);

// Fills azimuth/elevation, angular radius, softness and the normalised colour from direction,
// solid angle and irradiance_rgb (the fields detection measures).
void completeLight(Light& light);

} // namespace lumis
