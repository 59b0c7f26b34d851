#pragma once
// The AR camera frame behind everything: a full-view quad drawn first (its own orthographic
// camera, no depth writes) with one texture that update() refreshes in place. For on-screen AR
// views; the offscreen compositor copies the frame into its colour buffer instead (ArCompositor).
#include <opencv2/core/mat.hpp>
#include <osg/Camera>
#include <osg/Texture2D>

namespace lumis {

inline constexpr int kVideoBackgroundBin = -10; // the render bin its quad is drawn in

class VideoBackground : public osg::Camera {
public:
    // `alpha` is what the quad writes to the framebuffer's alpha.
    explicit VideoBackground(float alpha = 1.0f);

    // 8-bit sRGB RGB (or float linear RGB) frame, top row first.
    void update(const cv::Mat& frame);

private:
    osg::ref_ptr<osg::Texture2D> texture_;
    osg::ref_ptr<osg::Image> image_;
};

} // namespace lumis
