#pragma once
// An OpenGL texture in the window's context holding an 8-bit RGB picture (the viewport, the
// preview, the 360° view) for ImGui::Image.
#include <opencv2/core/mat.hpp>

namespace lumis::editor {

class GlTexture {
public:
    GlTexture() = default;
    ~GlTexture();
    GlTexture(const GlTexture&) = delete;
    GlTexture& operator=(const GlTexture&) = delete;

    // CV_8UC3 RGB, top row first. Reallocates only when the size changes.
    void upload(const cv::Mat& rgb8);
    void clear(); // gives the texture back (the next upload makes a new one)
    // As ImGui wants it (ImTextureID).
    void* imguiId() const;
    int width() const { return width_; }
    int height() const { return height_; }
    bool empty() const { return id_ == 0; }

private:
    unsigned id_ = 0;
    int width_ = 0, height_ = 0;
};

} // namespace lumis::editor
