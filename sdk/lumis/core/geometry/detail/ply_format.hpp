#pragma once
// The PLY format as point clouds and meshes both read it: the header parsed into elements and
// properties, every declared count checked against what the bytes after the header can hold, then
// the items decoded (ASCII, binary little or big endian). Internal to sdk/lumis/core/geometry.
#include <glm/vec3.hpp>

#include <cstddef>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace lumis::ply {

enum class Scalar { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };
enum class Format { Ascii, Little, Big };

std::size_t scalarSize(Scalar t);
// The largest value of an integer type (colour normalisation); 0 for floats.
double integerMax(Scalar t);

struct Property {
    std::string name;
    Scalar type = Scalar::Float32;
    bool is_list = false;
    Scalar count_type = Scalar::UInt8;
};

struct Element {
    std::string name;
    std::size_t count = 0;
    std::vector<Property> properties;
    int propertyIndex(std::string_view property_name) const; // -1 when absent
};

struct Header {
    Format format = Format::Ascii;
    std::vector<Element> elements;
    glm::dvec3 sensor{0.0}; // from a "comment sensor x y z" line
    bool has_sensor = false;
    std::size_t body_offset = 0; // where the data starts in the file's bytes
    int body_line = 0;           // the file's line number of the header's last line
    int elementIndex(std::string_view element_name) const; // -1 when absent
};

// Parses the header of `bytes` (the whole file, starting with "ply"). Throws lumis::Error naming
// `path` and the header line for anything malformed, and when an element's count is more than the
// bytes after the header can hold (a binary item takes at least its fixed-size properties and
// list counts, an ASCII item at least one line of two bytes per property), so no count read from
// a file reaches an allocation or a loop unchecked. An element with items but no properties is
// refused too (nothing to read, and no size bounds it).
Header parseHeader(std::string_view bytes, const std::string& path);

// One item of an element: values[p] is property p's value (a list's count for a list), lists[p]
// its items (only filled for the elements asked for with lists; empty otherwise).
struct Item {
    std::vector<double> values;
    std::vector<std::vector<double>> lists;
};

// Decodes every element's items in file order and calls on_item(element, item) for the elements
// `wanted` accepts (others are skipped, lists included). Throws lumis::Error naming `path` on
// truncated data, a bad ASCII value (with its line) or a list count that is not a whole number
// the data can hold.
void readBody(const Header& header, std::string_view bytes, const std::string& path,
              const std::function<bool(std::size_t element)>& wanted,
              const std::function<void(std::size_t element, const Item& item)>& on_item);

// Shared by the ASCII readers: tokens split on white space and commas; strtod that must take the
// whole token.
std::vector<std::string_view> splitTokens(std::string_view line);
bool parseDouble(std::string_view token, double& out);

} // namespace lumis::ply
