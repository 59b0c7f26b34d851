// PLY header and body decoding. The header is read line by line up to end_header; the counts are
// bounded before anything is reserved; the body is decoded from the file's bytes in memory.
#include <lumis/core/geometry/detail/ply_format.hpp>

#include <lumis/core/error.hpp>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>

namespace lumis::ply {
namespace {

bool parseScalar(std::string_view s, Scalar& out)
{
    static const std::pair<std::string_view, Scalar> names[] = {
        {"char", Scalar::Int8},     {"int8", Scalar::Int8},      {"uchar", Scalar::UInt8},
        {"uint8", Scalar::UInt8},   {"short", Scalar::Int16},    {"int16", Scalar::Int16},
        {"ushort", Scalar::UInt16}, {"uint16", Scalar::UInt16},  {"int", Scalar::Int32},
        {"int32", Scalar::Int32},   {"uint", Scalar::UInt32},    {"uint32", Scalar::UInt32},
        {"float", Scalar::Float32}, {"float32", Scalar::Float32}, {"double", Scalar::Float64},
        {"float64", Scalar::Float64}};
    for (const auto& [name, type] : names)
        if (s == name) {
            out = type;
            return true;
        }
    return false;
}

template <typename T> T loadAs(const unsigned char* p, bool swap)
{
    unsigned char b[sizeof(T)];
    std::memcpy(b, p, sizeof(T));
    if (swap) std::reverse(b, b + sizeof(T));
    T v;
    std::memcpy(&v, b, sizeof(T));
    return v;
}

double loadScalar(const unsigned char* p, Scalar t, bool swap)
{
    switch (t) {
    case Scalar::Int8: return loadAs<std::int8_t>(p, swap);
    case Scalar::UInt8: return loadAs<std::uint8_t>(p, swap);
    case Scalar::Int16: return loadAs<std::int16_t>(p, swap);
    case Scalar::UInt16: return loadAs<std::uint16_t>(p, swap);
    case Scalar::Int32: return loadAs<std::int32_t>(p, swap);
    case Scalar::UInt32: return loadAs<std::uint32_t>(p, swap);
    case Scalar::Float32: return static_cast<double>(loadAs<float>(p, swap));
    case Scalar::Float64: return loadAs<double>(p, swap);
    }
    return 0.0;
}

// The next line of `bytes` from `pos` (without its '\n' or "\r\n"); false at the end.
bool nextLine(std::string_view bytes, std::size_t& pos, std::string_view& line)
{
    if (pos >= bytes.size()) return false;
    const std::size_t end = bytes.find('\n', pos);
    const std::size_t stop = end == std::string_view::npos ? bytes.size() : end;
    line = bytes.substr(pos, stop - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos = end == std::string_view::npos ? bytes.size() : end + 1;
    return true;
}

// The fewest bytes one item of `e` takes in the body.
std::size_t minimumItemBytes(const Element& e, Format format)
{
    if (format == Format::Ascii) return 2 * e.properties.size(); // a value and a separator each
    std::size_t bytes = 0;
    for (const Property& p : e.properties) bytes += p.is_list ? scalarSize(p.count_type) : scalarSize(p.type);
    return bytes;
}

bool isWholeCount(double v) { return v >= 0.0 && v <= 4294967295.0 && std::floor(v) == v; }

} // namespace

std::size_t scalarSize(Scalar t)
{
    switch (t) {
    case Scalar::Int8: case Scalar::UInt8: return 1;
    case Scalar::Int16: case Scalar::UInt16: return 2;
    case Scalar::Int32: case Scalar::UInt32: case Scalar::Float32: return 4;
    case Scalar::Float64: return 8;
    }
    return 0;
}

double integerMax(Scalar t)
{
    switch (t) {
    case Scalar::Int8: return 127.0;
    case Scalar::UInt8: return 255.0;
    case Scalar::Int16: return 32767.0;
    case Scalar::UInt16: return 65535.0;
    case Scalar::Int32: return 2147483647.0;
    case Scalar::UInt32: return 4294967295.0;
    default: return 0.0;
    }
}

int Element::propertyIndex(std::string_view property_name) const
{
    for (std::size_t i = 0; i < properties.size(); ++i)
        if (properties[i].name == property_name) return static_cast<int>(i);
    return -1;
}

int Header::elementIndex(std::string_view element_name) const
{
    for (std::size_t i = 0; i < elements.size(); ++i)
        if (elements[i].name == element_name) return static_cast<int>(i);
    return -1;
}

std::vector<std::string_view> splitTokens(std::string_view line)
{
    std::vector<std::string_view> tokens;
    std::size_t start = std::string_view::npos;
    for (std::size_t i = 0; i <= line.size(); ++i) {
        const bool separator = i == line.size() || std::isspace(static_cast<unsigned char>(line[i])) || line[i] == ',';
        if (separator) {
            if (start != std::string_view::npos) tokens.push_back(line.substr(start, i - start));
            start = std::string_view::npos;
        } else if (start == std::string_view::npos) {
            start = i;
        }
    }
    return tokens;
}

bool parseDouble(std::string_view token, double& out)
{
    if (token.empty()) return false;
    std::string_view t = token;
    if (t.size() > 1 && t[0] == '+' && t[1] != '-' && t[1] != '+') t.remove_prefix(1);
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), out);
    if (ec == std::errc() && end == t.data() + t.size()) return true;
    if (ec != std::errc::result_out_of_range || end != t.data() + t.size()) return false;
    // Overflow becomes ±inf and underflow 0, as strtod has it.
    const std::string copy(token);
    out = std::strtod(copy.c_str(), nullptr);
    return true;
}

Header parseHeader(std::string_view bytes, const std::string& path)
{
    auto fail = [&](const std::string& what) { return Error(path + ": " + what); };
    Header h;
    std::size_t pos = 0;
    std::string_view line;
    if (!nextLine(bytes, pos, line) || line != "ply") throw fail("not a PLY file (no 'ply' magic line)");
    int line_no = 1;
    bool have_format = false, have_end = false;
    while (nextLine(bytes, pos, line)) {
        ++line_no;
        const std::vector<std::string_view> t = splitTokens(line);
        if (t.empty()) continue;
        const std::string where = "PLY header line " + std::to_string(line_no) + ": ";
        if (t[0] == "end_header") {
            have_end = true;
            break;
        }
        if (t[0] == "comment" || t[0] == "obj_info") {
            if (t.size() == 5 && t[1] == "sensor") {
                glm::dvec3 s;
                bool ok = true;
                for (int i = 0; i < 3; ++i) ok = ok && parseDouble(t[static_cast<std::size_t>(2 + i)], s[i]);
                if (ok && std::isfinite(s.x) && std::isfinite(s.y) && std::isfinite(s.z)) h.sensor = s, h.has_sensor = true;
            }
        } else if (t[0] == "format") {
            if (t.size() < 2) throw fail(where + "format without a name");
            if (t[1] == "ascii") h.format = Format::Ascii;
            else if (t[1] == "binary_little_endian") h.format = Format::Little;
            else if (t[1] == "binary_big_endian") h.format = Format::Big;
            else throw fail(where + "unknown format '" + std::string(t[1]) + "'");
            have_format = true;
        } else if (t[0] == "element") {
            unsigned long long count = 0;
            bool ok = t.size() == 3 && !t[2].empty() && t[2][0] != '-';
            if (ok) {
                const auto [end, ec] = std::from_chars(t[2].data(), t[2].data() + t[2].size(), count);
                ok = ec == std::errc() && end == t[2].data() + t[2].size();
            }
            if (!ok) throw fail(where + "bad element line '" + std::string(line) + "' (want: element NAME COUNT)");
            if (count > bytes.size()) // a cheap first bound; the exact one follows end_header
                throw fail(where + "element '" + std::string(t[1]) + "' declares " + std::string(t[2]) +
                           " items, more than the whole file (" + std::to_string(bytes.size()) + " bytes) can hold");
            h.elements.push_back({std::string(t[1]), static_cast<std::size_t>(count), {}});
        } else if (t[0] == "property") {
            if (h.elements.empty()) throw fail(where + "property before any element");
            Property prop;
            bool ok = false;
            if (t.size() == 5 && t[1] == "list") {
                prop.is_list = true;
                ok = parseScalar(t[2], prop.count_type) && parseScalar(t[3], prop.type) && integerMax(prop.count_type) > 0.0;
                prop.name = std::string(t[4]);
            } else if (t.size() == 3) {
                ok = parseScalar(t[1], prop.type);
                prop.name = std::string(t[2]);
            }
            if (!ok)
                throw fail(where + "bad property '" + std::string(line) + "' of element '" + h.elements.back().name + "'");
            h.elements.back().properties.push_back(std::move(prop));
        } else {
            throw fail(where + "unknown keyword '" + std::string(t[0]) + "'");
        }
    }
    if (!have_end) throw fail("PLY header has no end_header");
    if (!have_format) throw fail("PLY header has no format line");
    h.body_offset = pos;
    h.body_line = line_no;

    // An ASCII file may lack its last newline: one byte of slack.
    std::size_t left = bytes.size() - pos + (h.format == Format::Ascii ? 1 : 0);
    for (const Element& e : h.elements) {
        if (e.count == 0) continue;
        const std::size_t each = minimumItemBytes(e, h.format);
        if (each == 0)
            throw fail("element '" + e.name + "' declares " + std::to_string(e.count) + " items but no properties");
        if (e.count > left / each)
            throw fail("element '" + e.name + "' declares " + std::to_string(e.count) + " items of at least " +
                       std::to_string(each) + " bytes, more than the " + std::to_string(left) +
                       " bytes left after the header can hold (truncated file or bad count)");
        left -= e.count * each;
    }
    return h;
}

void readBody(const Header& h, std::string_view bytes, const std::string& path,
              const std::function<bool(std::size_t element)>& wanted,
              const std::function<void(std::size_t element, const Item& item)>& on_item)
{
    auto fail = [&](const std::string& what) { return Error(path + ": " + what); };
    Item item;
    std::size_t pos = h.body_offset;
    if (h.format == Format::Ascii) {
        int line_no = h.body_line;
        std::string_view row;
        for (std::size_t e = 0; e < h.elements.size(); ++e) {
            const Element& el = h.elements[e];
            const bool want = wanted(e);
            for (std::size_t i = 0; i < el.count; ++i) {
                do {
                    if (!nextLine(bytes, pos, row))
                        throw fail("truncated data: element '" + el.name + "' ends after " + std::to_string(i) + " of " +
                                   std::to_string(el.count) + " items");
                    ++line_no;
                } while (row.find_first_not_of(" \t\r") == std::string_view::npos);
                if (!want) continue;
                const std::vector<std::string_view> t = splitTokens(row);
                auto where = [&] { return "line " + std::to_string(line_no) + ": "; }; // built only for an error
                item.values.assign(el.properties.size(), 0.0);
                item.lists.resize(el.properties.size());
                std::size_t k = 0;
                for (std::size_t p = 0; p < el.properties.size(); ++p) {
                    const Property& prop = el.properties[p];
                    double v = 0.0;
                    if (k >= t.size() || !parseDouble(t[k++], v))
                        throw fail(where() + "bad or missing value for " + el.name + " property '" + prop.name + "'");
                    item.values[p] = v;
                    item.lists[p].clear();
                    if (!prop.is_list) continue;
                    if (!isWholeCount(v) || v > static_cast<double>(t.size() - k))
                        throw fail(where() + "list count '" + std::string(t[k - 1]) + "' of " + el.name + " property '" +
                                   prop.name + "' is not a whole number of the values on the line");
                    const auto n = static_cast<std::size_t>(v);
                    for (std::size_t j = 0; j < n; ++j) {
                        double x = 0.0;
                        if (!parseDouble(t[k++], x))
                            throw fail(where() + "bad list value '" + std::string(t[k - 1]) + "' of " + el.name +
                                       " property '" + prop.name + "'");
                        item.lists[p].push_back(x);
                    }
                }
                on_item(e, item);
            }
        }
        return;
    }

    const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
    const std::size_t size = bytes.size();
    const bool swap = (h.format == Format::Big) != (std::endian::native == std::endian::big);
    for (std::size_t e = 0; e < h.elements.size(); ++e) {
        const Element& el = h.elements[e];
        const bool want = wanted(e);
        auto truncated = [&](std::size_t i) {
            return fail("truncated data: element '" + el.name + "' ends after " + std::to_string(i) + " of " +
                        std::to_string(el.count) + " items");
        };
        item.values.assign(el.properties.size(), 0.0);
        item.lists.resize(el.properties.size());
        for (std::size_t i = 0; i < el.count; ++i) {
            for (std::size_t p = 0; p < el.properties.size(); ++p) {
                const Property& prop = el.properties[p];
                if (!prop.is_list) {
                    const std::size_t s = scalarSize(prop.type);
                    if (size - pos < s) throw truncated(i);
                    item.values[p] = loadScalar(data + pos, prop.type, swap);
                    pos += s;
                    continue;
                }
                const std::size_t cs = scalarSize(prop.count_type);
                if (size - pos < cs) throw truncated(i);
                const double n = loadScalar(data + pos, prop.count_type, swap);
                pos += cs;
                if (n < 0.0)
                    throw fail(el.name + " " + std::to_string(i) + ": negative list count " + std::to_string(n) +
                               " for property '" + prop.name + "'");
                const auto count = static_cast<std::size_t>(n); // integer types only: at most 2^32 − 1
                const std::size_t s = scalarSize(prop.type);
                if ((size - pos) / s < count) throw truncated(i);
                item.values[p] = n;
                item.lists[p].clear();
                if (want)
                    for (std::size_t j = 0; j < count; ++j) item.lists[p].push_back(loadScalar(data + pos + j * s, prop.type, swap));
                pos += count * s;
            }
            if (want) on_item(e, item);
        }
    }
}

} // namespace lumis::ply
