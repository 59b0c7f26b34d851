#pragma once
// The scene every light benchmark measures: a textured room with a sun, a softbox and a lamp
// (the hard case of issue #2), rendered at any width.
#include "support/synthetic_panorama.hpp"

namespace lumis::bench {

inline test::SyntheticScene benchmarkScene(int width)
{
    test::SyntheticScene s;
    s.width = width;
    s.background_kind = test::Background::Textured;
    s.background = {0.5, 0.5, 0.5};
    s.lights = {{test::directionFromDegrees(30.0, 60.0), 0.5, {2e4, 1.9e4, 1.8e4}},
                {test::directionFromDegrees(-100.0, 25.0), 20.0, {10, 10, 10}},
                {test::directionFromDegrees(140.0, 10.0), 3.0, {300, 250, 200}},
                {test::directionFromDegrees(180.0, -20.0), 1.5, {200, 200, 250}}}; // on the seam
    return s;
}

} // namespace lumis::bench
