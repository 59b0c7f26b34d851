#pragma once
// lumis' pinhole camera (OpenCV convention: +Z forward, +Y down) as OSG view and projection
// matrices (row vectors, eye space looking along −Z with +Y up), for a viewport of any size.
#include <lumis/core/spatial/pinhole_camera.hpp>

#include <osg/Matrixd>

namespace lumis {

void cameraMatrices(const PinholeCamera& camera, int width, int height, osg::Matrixd& view, osg::Matrixd& projection);

} // namespace lumis
