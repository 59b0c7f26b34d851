#pragma once
// The AR camera frame behind everything: a full-view quad drawn first (its own orthographic
// camera, no depth writes) with one texture that update() refreshes in place. For on-screen AR
// views; the offscreen compositor uses the frame directly.
#include <opencv2/core/mat.hpp>
#include <osg/Camera>
#include <osg/Texture2D>

namespace lumis {

class VideoBackground : public osg::Camera {
public:
    VideoBackground();

    // 8-bit sRGB RGB (or float linear RGB) frame, top row first.
    void update(const cv::Mat& frame);

private:
    osg::ref_ptr<osg::Texture2D> texture_;
    osg::ref_ptr<osg::Image> image_;
};

} // namespace lumis
