#include <lumis/scene/nodes/local_probe.hpp>

#include <lumis/core/error.hpp>

#include <cstring>

namespace lumis {

LocalProbe::LocalProbe(unsigned texture_unit) : unit_(texture_unit)
{
    texture_ = new osg::Texture2D;
    texture_->setFilter(osg::Texture::MIN_FILTER, osg::Texture::LINEAR);
    texture_->setFilter(osg::Texture::MAG_FILTER, osg::Texture::LINEAR);
    texture_->setWrap(osg::Texture::WRAP_S, osg::Texture::CLAMP_TO_EDGE);
    texture_->setWrap(osg::Texture::WRAP_T, osg::Texture::CLAMP_TO_EDGE);
    texture_->setResizeNonPowerOfTwoHint(false);
    texture_->setDataVariance(osg::Object::DYNAMIC);
    sampler_ = new osg::Uniform(kLocalSampleSampler, static_cast<int>(unit_));
}

void LocalProbe::update(const LocalSample* sample)
{
    if (!sample)
        return;
    const cv::Mat& t = sample->texture;
    if (t.empty() || (t.type() != CV_32FC3 && t.type() != CV_8UC3))
        throw Error("local probe: the sample must be a non-empty float or 8-bit RGB image");
    const bool floating = t.type() == CV_32FC3;
    const GLenum type = floating ? GL_FLOAT : GL_UNSIGNED_BYTE;
    const GLint internal = floating ? GL_RGB32F_ARB : GL_SRGB8;
    if (!image_ || image_->s() != t.cols || image_->t() != t.rows || image_->getDataType() != type) {
        image_ = new osg::Image;
        image_->allocateImage(t.cols, t.rows, 1, GL_RGB, type);
        image_->setInternalTextureFormat(internal);
        texture_->setImage(image_);
    }
    // OpenGL's first row is the bottom of the texture: the image's top row goes last.
    const std::size_t row = static_cast<std::size_t>(t.cols) * t.elemSize();
    for (int y = 0; y < t.rows; ++y)
        std::memcpy(image_->data(0, static_cast<unsigned>(t.rows - 1 - y)), t.ptr(y), row);
    image_->dirty();
}

void LocalProbe::apply(osg::StateSet& state) const
{
    state.setTextureAttributeAndModes(unit_, texture_.get(), osg::StateAttribute::ON);
    state.addUniform(sampler_.get());
}

} // namespace lumis
