#include "gl_texture.hpp"

#include <GL/gl.h>

#include <cstdint>

namespace lumis::editor {

GlTexture::~GlTexture() { clear(); }

void GlTexture::clear()
{
    if (id_ != 0)
        glDeleteTextures(1, &id_);
    id_ = 0;
    width_ = height_ = 0;
}

void GlTexture::upload(const cv::Mat& rgb8)
{
    if (rgb8.empty() || rgb8.type() != CV_8UC3)
        return;
    const cv::Mat pixels = rgb8.isContinuous() ? rgb8 : rgb8.clone();
    if (id_ == 0) {
        glGenTextures(1, &id_);
        glBindTexture(GL_TEXTURE_2D, id_);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    }
    glBindTexture(GL_TEXTURE_2D, id_);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
    if (pixels.cols != width_ || pixels.rows != height_) {
        width_ = pixels.cols;
        height_ = pixels.rows;
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, width_, height_, 0, GL_RGB, GL_UNSIGNED_BYTE, pixels.data);
    } else {
        glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, width_, height_, GL_RGB, GL_UNSIGNED_BYTE, pixels.data);
    }
}

void* GlTexture::imguiId() const { return reinterpret_cast<void*>(static_cast<std::uintptr_t>(id_)); }

} // namespace lumis::editor
