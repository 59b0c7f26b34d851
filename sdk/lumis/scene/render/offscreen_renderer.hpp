#pragma once
// Offscreen rendering with no display: an EGL surfaceless context (Mesa llvmpipe on a CPU-only
// machine) drives an OSG viewer whose camera renders into an FBO with an attached image
// (../shared/NOTES-deps.md explains why this path and not OSG's pbuffer).
#include <opencv2/core/mat.hpp>
#include <osg/Matrixd>
#include <osg/Node>
#include <osg/Vec4>
#include <osg/ref_ptr>

#include <memory>

namespace osgViewer {
class Viewer;
}

namespace lumis {

class HeadlessGlContext;

struct RenderTiming {
    double draw_ms = 0;     // OSG update + cull + draw, until the GPU (or llvmpipe) finished
    double readback_ms = 0; // copying the image out of the FBO into the returned cv::Mat
};

class OffscreenRenderer {
public:
    // Creates the context and the FBO camera. Throws lumis::Error with EGL's reason when no
    // context can be made (e.g. no EGL driver installed).
    OffscreenRenderer(int width, int height);
    ~OffscreenRenderer();
    OffscreenRenderer(const OffscreenRenderer&) = delete;
    OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

    int width() const;
    int height() const;

    void setScene(osg::Node* root);
    // World → eye and eye → clip matrices in OSG's conventions (row vectors, v * M).
    void setCamera(const osg::Matrixd& view, const osg::Matrixd& projection);
    void setClearColor(const osg::Vec4& rgba);
    // The float target starts every frame as `rgb` (CV_32FC3 linear of the renderer's size, top
    // row first: an AR camera frame) with this alpha, instead of the clear colour: a copy into the
    // colour buffer, no full-screen draw. An empty Mat goes back to clearing. renderRgba8 always
    // clears. Throws lumis::Error for another type or size.
    void setFloatBackground(const cv::Mat& rgb, float alpha = 0.0f);

    // Renders one frame. The image is top row first (as files and OpenCV expect). Throws
    // lumis::Error, and returns no image, when a GLSL program in the scene does not compile or
    // link (the message names the material and variant, see variantName, with the GLSL log).
    cv::Mat renderRgba8();   // CV_8UC4, R, G, B, A, what the framebuffer holds (sRGB-encoded if the
                             // shaders encode)
    cv::Mat renderRgbaFloat(); // CV_32FC4 from a float colour buffer (linear HDR shader output)

    const RenderTiming& lastTiming() const;
    osgViewer::Viewer& viewer();

    // The GL renderer string of the context ("llvmpipe (LLVM 15.0.6, 256 bits)" on CI).
    std::string glRenderer() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace lumis
