#include <lumis/core/image/image_header.hpp>

#include <lumis/core/error.hpp>

#include <cctype>
#include <cstring>
#include <optional>
#include <vector>

namespace lumis {
namespace {

[[noreturn]] void malformed(const std::string& path, const char* format, const std::string& what)
{
    throw Error("cannot read image '" + path + "': corrupt " + format + " header (" + what + ")");
}

bool startsWith(std::string_view bytes, std::string_view prefix) { return bytes.substr(0, prefix.size()) == prefix; }

std::uint8_t byteAt(std::string_view b, std::size_t i) { return static_cast<std::uint8_t>(b[i]); }

std::uint32_t bigEndian32(std::string_view b, std::size_t i)
{
    return (std::uint32_t{byteAt(b, i)} << 24) | (std::uint32_t{byteAt(b, i + 1)} << 16) |
           (std::uint32_t{byteAt(b, i + 2)} << 8) | std::uint32_t{byteAt(b, i + 3)};
}

std::uint32_t littleEndian32(std::string_view b, std::size_t i)
{
    return (std::uint32_t{byteAt(b, i + 3)} << 24) | (std::uint32_t{byteAt(b, i + 2)} << 16) |
           (std::uint32_t{byteAt(b, i + 1)} << 8) | std::uint32_t{byteAt(b, i)};
}

ImageDimensions png(std::string_view b, const std::string& path)
{
    // Signature (8), IHDR length (4), "IHDR" (4), width (4), height (4).
    if (b.size() < 24 || b.substr(12, 4) != "IHDR")
        malformed(path, "PNG", "truncated or does not start with IHDR");
    return {bigEndian32(b, 16), bigEndian32(b, 20), "PNG"};
}

// Walks the marker segments to the first start-of-frame (SOF0..SOF15 except DHT, JPG, DAC).
ImageDimensions jpeg(std::string_view b, const std::string& path)
{
    std::size_t i = 2;
    while (i + 1 < b.size()) {
        if (byteAt(b, i) != 0xFF)
            malformed(path, "JPEG", "garbage at byte " + std::to_string(i));
        const std::uint8_t marker = byteAt(b, i + 1);
        if (marker == 0xFF) { // fill byte
            ++i;
            continue;
        }
        if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD8)) { // markers without a length
            i += 2;
            continue;
        }
        if (marker == 0xD9 || marker == 0xDA)
            malformed(path, "JPEG", "missing its start-of-frame segment");
        if (i + 4 > b.size())
            break;
        const std::size_t length = (std::size_t{byteAt(b, i + 2)} << 8) | byteAt(b, i + 3);
        if (length < 2)
            malformed(path, "JPEG", "a segment length below 2");
        const bool start_of_frame = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
        if (start_of_frame) {
            if (length < 7 || i + 9 > b.size())
                break;
            const std::uint64_t height = (std::uint64_t{byteAt(b, i + 5)} << 8) | byteAt(b, i + 6);
            const std::uint64_t width = (std::uint64_t{byteAt(b, i + 7)} << 8) | byteAt(b, i + 8);
            return {width, height, "JPEG"};
        }
        i += 2 + length;
    }
    malformed(path, "JPEG", "truncated before its start-of-frame segment");
}

// A decimal number of at most 19 digits at `i` (advanced past it); nullopt when there is none.
std::optional<std::uint64_t> decimal(std::string_view b, std::size_t& i)
{
    std::uint64_t v = 0;
    std::size_t digits = 0;
    while (i < b.size() && std::isdigit(static_cast<unsigned char>(b[i]))) {
        if (++digits > 19)
            return std::nullopt;
        v = v * 10 + static_cast<std::uint64_t>(b[i] - '0');
        ++i;
    }
    if (digits == 0)
        return std::nullopt;
    return v;
}

// Header lines up to an empty line, then the resolution line "-Y h +X w" (any signs, either order).
ImageDimensions radiance(std::string_view b, const std::string& path)
{
    const std::size_t end_of_header = b.find("\n\n");
    if (end_of_header == std::string_view::npos)
        malformed(path, "Radiance HDR", "truncated (no blank line ends it)");
    std::size_t i = end_of_header + 2;
    std::uint64_t size[2] = {0, 0}; // X, Y
    bool seen[2] = {false, false};
    for (int k = 0; k < 2; ++k) {
        while (i < b.size() && b[i] == ' ')
            ++i;
        if (i + 2 > b.size() || (b[i] != '+' && b[i] != '-') || (b[i + 1] != 'X' && b[i + 1] != 'Y'))
            malformed(path, "Radiance HDR", "missing its resolution line (\"-Y height +X width\")");
        const int axis = b[i + 1] == 'X' ? 0 : 1;
        i += 2;
        while (i < b.size() && b[i] == ' ')
            ++i;
        const std::optional<std::uint64_t> v = decimal(b, i);
        if (!v || seen[axis])
            malformed(path, "Radiance HDR", "malformed resolution line");
        size[axis] = *v;
        seen[axis] = true;
    }
    return {size[0], size[1], "Radiance HDR"};
}

// Attributes (name\0 type\0 size value) up to an empty name; the size is the dataWindow box2i.
ImageDimensions openExr(std::string_view b, const std::string& path)
{
    std::size_t i = 8; // magic (4) and version (4)
    while (i < b.size()) {
        const std::size_t name_end = b.find('\0', i);
        if (name_end == std::string_view::npos)
            break;
        const std::string_view name = b.substr(i, name_end - i);
        if (name.empty())
            malformed(path, "OpenEXR", "missing its dataWindow attribute");
        const std::size_t type_end = b.find('\0', name_end + 1);
        if (type_end == std::string_view::npos || type_end + 5 > b.size())
            break;
        const std::string_view type = b.substr(name_end + 1, type_end - name_end - 1);
        const std::uint32_t size = littleEndian32(b, type_end + 1);
        const std::size_t value = type_end + 5;
        if (size > b.size() - value)
            break;
        if (name == "dataWindow") {
            if (type != "box2i" || size != 16)
                malformed(path, "OpenEXR", "dataWindow is not a box2i");
            const auto coordinate = [&](std::size_t k) {
                return static_cast<std::int64_t>(static_cast<std::int32_t>(littleEndian32(b, value + 4 * k)));
            };
            const std::int64_t width = coordinate(2) - coordinate(0) + 1;
            const std::int64_t height = coordinate(3) - coordinate(1) + 1;
            if (width <= 0 || height <= 0)
                malformed(path, "OpenEXR", "its dataWindow is empty or inverted");
            return {static_cast<std::uint64_t>(width), static_cast<std::uint64_t>(height), "OpenEXR"};
        }
        i = value + size;
    }
    malformed(path, "OpenEXR", "truncated");
}

// The first image file directory: ImageWidth (256) and ImageLength (257), SHORT or LONG.
ImageDimensions tiff(std::string_view b, const std::string& path)
{
    if (b.size() < 8)
        malformed(path, "TIFF", "truncated");
    const bool little = b[0] == 'I';
    const auto u16 = [&](std::size_t k) {
        return little ? static_cast<std::uint32_t>(byteAt(b, k) | (byteAt(b, k + 1) << 8))
                      : static_cast<std::uint32_t>((byteAt(b, k) << 8) | byteAt(b, k + 1));
    };
    const auto u32 = [&](std::size_t k) { return little ? littleEndian32(b, k) : bigEndian32(b, k); };
    const std::size_t ifd = u32(4);
    if (ifd > b.size() || b.size() - ifd < 2)
        malformed(path, "TIFF", "truncated (its first directory lies past the end)");
    const std::uint32_t entries = u16(ifd);
    std::optional<std::uint64_t> width, height;
    for (std::uint32_t k = 0; k < entries; ++k) {
        const std::size_t e = ifd + 2 + 12 * std::size_t{k};
        if (e + 12 > b.size())
            malformed(path, "TIFF", "truncated in its first directory");
        const std::uint32_t tag = u16(e), type = u16(e + 2);
        if (tag != 256 && tag != 257)
            continue;
        const std::uint64_t v = type == 3 ? u16(e + 8) : type == 4 ? u32(e + 8) : 0;
        (tag == 256 ? width : height) = v;
    }
    if (!width || !height)
        malformed(path, "TIFF", "missing ImageWidth or ImageLength");
    return {*width, *height, "TIFF"};
}

ImageDimensions bmp(std::string_view b, const std::string& path)
{
    if (b.size() < 26)
        malformed(path, "BMP", "truncated");
    if (littleEndian32(b, 14) == 12) { // OS/2 BITMAPCOREHEADER: 16-bit sizes
        const auto u16 = [&](std::size_t k) { return std::uint64_t{byteAt(b, k)} | (std::uint64_t{byteAt(b, k + 1)} << 8); };
        return {u16(18), u16(20), "BMP"};
    }
    const auto s32 = [&](std::size_t k) { return static_cast<std::int64_t>(static_cast<std::int32_t>(littleEndian32(b, k))); };
    const std::int64_t width = s32(18), height = s32(22); // height < 0: rows stored top-down
    return {static_cast<std::uint64_t>(width < 0 ? -width : width), static_cast<std::uint64_t>(height < 0 ? -height : height), "BMP"};
}

// P1..P6 and PF/Pf: whitespace-separated width and height after the magic, '#' comments allowed.
// P7 (PAM): WIDTH and HEIGHT lines.
ImageDimensions netpbm(std::string_view b, const std::string& path)
{
    std::size_t i = 2;
    if (b[1] == '7') {
        std::optional<std::uint64_t> width, height;
        const std::size_t end = b.find("ENDHDR");
        const std::string_view header = b.substr(0, end);
        for (const char* key : {"WIDTH", "HEIGHT"}) {
            std::size_t at = header.find(key);
            if (at == std::string_view::npos)
                continue;
            at += std::strlen(key);
            while (at < header.size() && (header[at] == ' ' || header[at] == '\t'))
                ++at;
            (key[0] == 'W' ? width : height) = decimal(header, at);
        }
        if (!width || !height)
            malformed(path, "PAM", "missing WIDTH or HEIGHT");
        return {*width, *height, "PAM"};
    }
    std::uint64_t size[2] = {0, 0};
    for (std::uint64_t& v : size) {
        for (;;) {
            while (i < b.size() && std::isspace(static_cast<unsigned char>(b[i])))
                ++i;
            if (i < b.size() && b[i] == '#') {
                while (i < b.size() && b[i] != '\n')
                    ++i;
                continue;
            }
            break;
        }
        const std::optional<std::uint64_t> parsed = decimal(b, i);
        if (!parsed)
            malformed(path, "Netpbm", "missing its width or height");
        v = *parsed;
    }
    return {size[0], size[1], "Netpbm"};
}

} // namespace

ImageDimensions readImageDimensions(std::string_view b, const std::string& path)
{
    if (startsWith(b, "\x89PNG\r\n\x1a\n"))
        return png(b, path);
    if (startsWith(b, "\xFF\xD8"))
        return jpeg(b, path);
    if (startsWith(b, "#?RADIANCE") || startsWith(b, "#?RGBE"))
        return radiance(b, path);
    if (startsWith(b, std::string_view("\x76\x2f\x31\x01", 4)))
        return openExr(b, path);
    if (startsWith(b, std::string_view("II*\0", 4)) || startsWith(b, std::string_view("MM\0*", 4)))
        return tiff(b, path);
    if (startsWith(b, "BM"))
        return bmp(b, path);
    if (b.size() >= 2 && b[0] == 'P' && ((b[1] >= '1' && b[1] <= '7') || b[1] == 'F' || b[1] == 'f'))
        return netpbm(b, path);
    throw Error("cannot read image '" + path +
                "': not a supported image format (EXR, Radiance HDR, PNG, JPEG, TIFF, BMP, PNM/PFM) or the file is corrupt");
}

void checkImageDimensions(const ImageDimensions& d, const std::string& path)
{
    const std::string size = std::to_string(d.width) + "x" + std::to_string(d.height);
    if (d.width == 0 || d.height == 0)
        throw Error("cannot read image '" + path + "': its " + d.format + " header declares an empty image (" + size + ")");
    // Each factor is checked first, so the product (below 2^52) cannot overflow.
    if (d.width > kMaxImagePixels || d.height > kMaxImagePixels || d.width * d.height > kMaxImagePixels)
        throw Error("cannot read image '" + path + "': its " + d.format + " header declares " + size + " = " +
                    std::to_string(d.width * d.height) + " pixels, more than lumis reads (kMaxImagePixels = " +
                    std::to_string(kMaxImagePixels) + ")");
}

} // namespace lumis
