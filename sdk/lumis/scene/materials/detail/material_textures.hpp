#pragma once
// Texture slots' images (docs/materials.md, "Texture slots"): read with lumis' own image reader,
// made OSG textures the way the glTF loader makes its own, and bound on a node's StateSet over
// the glTF model's textures.
#include <lumis/scene/materials/material_definition.hpp>

#include <osg/StateSet>
#include <osg/Texture2D>
#include <osg/ref_ptr>

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <utility>

namespace lumis::material_detail {

// Texels (1–4 components: luminance, luminance-alpha, RGB, RGBA; 8 or 16 bits each), rows top
// first, as a texture: uv (0, 0) is the image's top-left corner (glTF's convention, which lumis'
// models use), so neither the image nor the UVs are flipped. `srgb` marks colour texels: 8-bit
// RGB(A) gets GL_SRGB8(_ALPHA8), which GL decodes to linear when sampled. Copies the pixels;
// the caller sets wrap and filters (trilinear, repeat by default). Shared by the glTF loader.
osg::ref_ptr<osg::Texture2D> makeTexture2D(int width, int height, int components, int bits,
                                           const unsigned char* pixels, bool srgb, const std::string& file_name);

// An image file as a slot's texture, read by readLinearImage (PNG, JPEG, EXR, HDR, ...; its
// checks and errors). 8-bit RGB texels: an sRGB slot gets the file's sRGB values as GL_SRGB8;
// a linear slot (normal maps) the values as stored, GL_RGB8 (an 8-bit file's bytes exactly; a
// float file's values clipped to [0, 1]). Alpha is dropped. Repeat, trilinear.
// Throws lumis::Error naming the file.
osg::ref_ptr<osg::Texture2D> readSlotTexture(const std::string& path, TextureColorSpace space);

// Slot textures by file and colour space, shared by every node that uses them; a file whose
// modification time or size changed is read again.
class SlotTextureCache {
public:
    // `loaded` counts the files read. Throws lumis::Error from readSlotTexture.
    osg::ref_ptr<osg::Texture2D> get(const std::string& path, TextureColorSpace space, int& loaded);
    std::size_t size() const { return entries_.size(); }
    void clear() { entries_.clear(); }

private:
    struct Entry {
        osg::ref_ptr<osg::Texture2D> texture;
        std::filesystem::file_time_type time;
        std::uintmax_t bytes = 0;
    };
    std::map<std::pair<std::string, TextureColorSpace>, Entry> entries_;
};

// Binds `texture` on the slot's unit and its sampler uniform, ON | OVERRIDE | PROTECTED as the
// parameters' uniforms: the node's texture beats the glTF model's own below it, and a child
// node's material still beats its parent's.
void applySlotTexture(osg::StateSet& state, const MaterialTextureSlot& slot, osg::Texture2D* texture);

} // namespace lumis::material_detail
