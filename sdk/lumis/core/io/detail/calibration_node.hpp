#pragma once
// The tree a calibration file (camera intrinsics, dual-fisheye lenses) is read into: lumis parses
// YAML, XML and JSON itself (calibration_text.hpp) instead of OpenCV's FileStorage, whose parsers
// hang or crash on hostile text (docs/reliability.md). The accessors follow cv::FileNode's, so the
// readers read like the FileStorage code they replaced.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

namespace lumis {

class CalibrationNode {
public:
    enum class Kind { None, Map, Sequence, Integer, Real, String };

    CalibrationNode() = default;
    static CalibrationNode map(int line);
    static CalibrationNode sequence(int line);
    static CalibrationNode integer(std::int64_t value, int line);
    static CalibrationNode real(double value, int line);
    static CalibrationNode string(std::string value, int line);
    // The shared None node that lookups of absent keys return.
    static const CalibrationNode& none();

    Kind kind() const { return kind_; }
    bool isNone() const { return kind_ == Kind::None; }
    bool isMap() const { return kind_ == Kind::Map; }
    bool isSeq() const { return kind_ == Kind::Sequence; }
    bool isInt() const { return kind_ == Kind::Integer; }
    bool isReal() const { return kind_ == Kind::Real; }
    bool isString() const { return kind_ == Kind::String; }
    bool isNumber() const { return isInt() || isReal(); }

    // The value of key `key` of a map; a shared None node when absent or when this is no map.
    const CalibrationNode& operator[](std::string_view key) const;
    // Item `index` of a sequence or map (in file order); a shared None node when out of range.
    const CalibrationNode& operator[](std::size_t index) const;
    // Entries of a map or sequence; 0 for scalars and None.
    std::size_t size() const { return children_.size(); }
    // The key of entry `index` of a map ("" for a sequence).
    const std::string& keyAt(std::size_t index) const;
    std::vector<CalibrationNode>::const_iterator begin() const { return children_.begin(); }
    std::vector<CalibrationNode>::const_iterator end() const { return children_.end(); }

    // A number as a double (an integer converts); 0 for anything else, as FileNode::real.
    double real() const;
    // An integer's value; 0 for anything else.
    std::int64_t integer() const { return kind_ == Kind::Integer ? integer_ : 0; }
    // A string's text; "" for anything else.
    const std::string& string() const;

    // OpenCV's type tag of a map ("opencv-matrix" from `!!opencv-matrix` or type_id=), or "".
    const std::string& tag() const { return tag_; }
    void setTag(std::string tag) { tag_ = std::move(tag); }
    // The line (from 1) the node starts on; 0 for None.
    int line() const { return line_; }
    // The kind in words, for messages: "a map", "a sequence", "a number", "a string", "nothing".
    std::string_view kindName() const;

    // Appends to a sequence. Returns the new item.
    CalibrationNode& append(CalibrationNode item);
    // Adds `key` to a map. Returns the new value; nullptr when the map holds `key` already.
    CalibrationNode* insert(std::string key, CalibrationNode value);
    // The last entry of a map or sequence (one must exist).
    CalibrationNode& back() { return children_.back(); }

private:
    Kind kind_ = Kind::None;
    int line_ = 0;
    std::int64_t integer_ = 0;
    double real_ = 0.0;
    std::string text_; // a string's value
    std::string tag_;
    std::vector<std::string> keys_; // a map's keys, parallel to children_
    // Key → entry, once a map has more than kIndexedFrom keys (so 10^5 keys stay linear to read).
    std::unordered_map<std::string, std::size_t> index_;
    static constexpr std::size_t kIndexedFrom = 16;
    std::vector<CalibrationNode> children_;
};

} // namespace lumis
