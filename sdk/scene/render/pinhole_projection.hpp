#pragma once
// lumis' pinhole camera (OpenCV convention: +Z forward, +Y down) as OSG view and projection
// matrices (row vectors, eye space looking along −Z with +Y up), for a viewport of any size.
#include "core/environment/local_sample.hpp"

#include <osg/Matrixd>

namespace lumis {

void cameraMatrices(const PinholeCamera& camera, int width, int height, osg::Matrixd& view, osg::Matrixd& projection);

} // namespace lumis
