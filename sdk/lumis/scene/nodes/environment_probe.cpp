#include <lumis/scene/nodes/environment_probe.hpp>

#include <lumis/core/error.hpp>

#include <cstring>

namespace lumis {

EnvironmentProbe::EnvironmentProbe(unsigned texture_unit) : unit_(texture_unit)
{
    texture_ = new osg::TextureCubeMap;
    texture_->setInternalFormat(GL_RGB32F_ARB);
    texture_->setSourceFormat(GL_RGB);
    texture_->setSourceType(GL_FLOAT);
    texture_->setWrap(osg::Texture::WRAP_S, osg::Texture::CLAMP_TO_EDGE);
    texture_->setWrap(osg::Texture::WRAP_T, osg::Texture::CLAMP_TO_EDGE);
    texture_->setWrap(osg::Texture::WRAP_R, osg::Texture::CLAMP_TO_EDGE);
    texture_->setFilter(osg::Texture::MAG_FILTER, osg::Texture::LINEAR);
    texture_->setResizeNonPowerOfTwoHint(false);
    texture_->setUseHardwareMipMapGeneration(false);
    texture_->setDataVariance(osg::Object::DYNAMIC);
    sampler_ = new osg::Uniform(kEnvironmentSampler, static_cast<int>(unit_));
    max_lod_ = new osg::Uniform(kEnvironmentMaxLodUniform, 0.0f);
    max_lod_->setDataVariance(osg::Object::DYNAMIC);
}

void EnvironmentProbe::update(const CubeMap& cube, const PrefilteredCubeMap* prefiltered)
{
    const std::vector<CubeMap> single{cube};
    const std::vector<CubeMap>& levels = prefiltered && !prefiltered->levels.empty() ? prefiltered->levels : single;
    const int n = levels[0].size;
    for (std::size_t k = 0; k < levels.size(); ++k) {
        const int expected = n >> k;
        for (const cv::Mat& f : levels[k].faces)
            if (f.type() != CV_32FC3 || f.rows != expected || f.cols != expected)
                throw Error("environment probe: level " + std::to_string(k) + " must have " + std::to_string(expected) +
                            "x" + std::to_string(expected) + " float RGB faces");
    }
    const int count = static_cast<int>(levels.size());
    // Byte offsets of the mip levels inside one image per face (OSG's mipmap layout).
    osg::Image::MipmapDataType offsets;
    std::size_t total = 0;
    for (int k = 0; k < count; ++k) {
        if (k > 0)
            offsets.push_back(static_cast<unsigned>(total));
        const auto side = static_cast<std::size_t>(n >> k);
        total += side * side * 3 * sizeof(float);
    }
    const bool reallocate = n != size_ || count != levels_;
    for (int f = 0; f < kCubeFaces; ++f) {
        osg::ref_ptr<osg::Image>& image = images_[static_cast<std::size_t>(f)];
        if (reallocate || !image) {
            image = new osg::Image;
            auto* data = new unsigned char[total];
            image->setImage(n, n, 1, GL_RGB32F_ARB, GL_RGB, GL_FLOAT, data, osg::Image::USE_NEW_DELETE);
            image->setMipmapLevels(offsets);
            texture_->setImage(static_cast<unsigned>(f), image);
        }
        unsigned char* data = image->data();
        std::size_t at = 0;
        for (int k = 0; k < count; ++k) {
            const cv::Mat& face = levels[static_cast<std::size_t>(k)].faces[static_cast<std::size_t>(f)];
            const std::size_t bytes = face.total() * face.elemSize();
            // Row 0 of a face is t = 0, which is also the first row OpenGL receives.
            std::memcpy(data + at, face.ptr(), bytes);
            at += bytes;
        }
        image->dirty();
    }
    texture_->setFilter(osg::Texture::MIN_FILTER, count > 1 ? osg::Texture::LINEAR_MIPMAP_LINEAR : osg::Texture::LINEAR);
    size_ = n;
    levels_ = count;
    max_lod_->set(static_cast<float>(count - 1));
}

void EnvironmentProbe::apply(osg::StateSet& state) const
{
    state.setTextureAttributeAndModes(unit_, texture_.get(), osg::StateAttribute::ON);
    state.addUniform(sampler_.get());
    state.addUniform(max_lod_.get());
}

} // namespace lumis
