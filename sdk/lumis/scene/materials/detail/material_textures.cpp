#include <lumis/scene/materials/detail/material_textures.hpp>

#include <lumis/core/error.hpp>
#include <lumis/core/image/color.hpp>
#include <lumis/core/image/image_io.hpp>

#include <osg/Image>
#include <osg/Uniform>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

namespace lumis::material_detail {

osg::ref_ptr<osg::Texture2D> makeTexture2D(int width, int height, int components, int bits,
                                           const unsigned char* pixels, bool srgb, const std::string& file_name)
{
    static constexpr GLenum kFormats[] = {GL_LUMINANCE, GL_LUMINANCE_ALPHA, GL_RGB, GL_RGBA};
    const GLenum format = kFormats[components - 1];
    const GLenum type = bits == 8 ? GL_UNSIGNED_BYTE : GL_UNSIGNED_SHORT;
    const std::size_t bytes = static_cast<std::size_t>(width) * static_cast<std::size_t>(height) *
                              static_cast<std::size_t>(components * bits / 8);
    auto* copy = new unsigned char[bytes];
    std::memcpy(copy, pixels, bytes);
    osg::ref_ptr<osg::Image> image = new osg::Image;
    image->setImage(width, height, 1, static_cast<GLint>(format), format, type, copy, osg::Image::USE_NEW_DELETE);
    image->setFileName(file_name);
    osg::ref_ptr<osg::Texture2D> texture = new osg::Texture2D(image);
    if (srgb && bits == 8 && components >= 3) {
        texture->setInternalFormatMode(osg::Texture::USE_USER_DEFINED_FORMAT);
        texture->setInternalFormat(components == 4 ? GL_SRGB8_ALPHA8 : GL_SRGB8);
    }
    return texture;
}

osg::ref_ptr<osg::Texture2D> readSlotTexture(const std::string& path, TextureColorSpace space)
{
    const LinearImage read = readLinearImage(path);
    const cv::Mat& rgb = read.rgb;
    // readLinearImage decoded 8/16-bit files from sRGB: encoding again gives the stored values
    // back (exactly, for 8-bit files), which is what both kinds of slot upload. A float file is
    // linear data: an sRGB slot encodes it, a linear slot takes it as it is.
    const bool encode = space == TextureColorSpace::Srgb || !read.high_dynamic_range;
    std::vector<unsigned char> texels(static_cast<std::size_t>(rgb.rows) * static_cast<std::size_t>(rgb.cols) * 3);
    std::size_t at = 0;
    for (int y = 0; y < rgb.rows; ++y) {
        const float* row = rgb.ptr<float>(y);
        for (int x = 0; x < rgb.cols * 3; ++x) {
            const float v = std::clamp(row[x], 0.0f, 1.0f);
            texels[at++] = static_cast<unsigned char>(std::lround((encode ? color::linearToSrgb(v) : v) * 255.0f));
        }
    }
    osg::ref_ptr<osg::Texture2D> texture =
        makeTexture2D(rgb.cols, rgb.rows, 3, 8, texels.data(), space == TextureColorSpace::Srgb, path);
    texture->setWrap(osg::Texture::WRAP_S, osg::Texture::REPEAT);
    texture->setWrap(osg::Texture::WRAP_T, osg::Texture::REPEAT);
    texture->setFilter(osg::Texture::MIN_FILTER, osg::Texture::LINEAR_MIPMAP_LINEAR);
    texture->setFilter(osg::Texture::MAG_FILTER, osg::Texture::LINEAR);
    return texture;
}

osg::ref_ptr<osg::Texture2D> SlotTextureCache::get(const std::string& path, TextureColorSpace space, int& loaded)
{
    std::error_code ec;
    const auto time = std::filesystem::last_write_time(path, ec);
    const std::uintmax_t bytes = ec ? 0 : std::filesystem::file_size(path, ec);
    Entry& entry = entries_[{path, space}];
    if (entry.texture && !ec && entry.time == time && entry.bytes == bytes)
        return entry.texture;
    try {
        entry.texture = readSlotTexture(path, space); // says why when the file is missing (ec)
    } catch (...) {
        entries_.erase({path, space});
        throw;
    }
    ++loaded;
    entry.time = time;
    entry.bytes = bytes;
    return entry.texture;
}

void applySlotTexture(osg::StateSet& state, const MaterialTextureSlot& slot, osg::Texture2D* texture)
{
    constexpr unsigned mode = osg::StateAttribute::ON | osg::StateAttribute::OVERRIDE | osg::StateAttribute::PROTECTED;
    state.setTextureAttributeAndModes(slot.unit, texture, mode);
    osg::Uniform* sampler = state.getOrCreateUniform(slot.sampler, osg::Uniform::SAMPLER_2D);
    sampler->set(static_cast<int>(slot.unit));
    state.addUniform(sampler, mode);
}

} // namespace lumis::material_detail
