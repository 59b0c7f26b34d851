#pragma once
// Strict parsers for calibration files: the YAML, XML and JSON that OpenCV's FileStorage writes and
// that people write by hand for a camera calibration, read into a CalibrationNode tree. They are
// loops over an explicit stack (no recursion), nest at most `max_depth` levels, and answer anything
// outside that subset with "line N: what is wrong" — never a hang or a crash (docs/reliability.md).
#include <lumis/core/io/detail/calibration_node.hpp>

#include <stdexcept>
#include <string>
#include <string_view>

namespace lumis {

enum class CalibrationFormat { Yaml, Xml, Json };

// What the text is, as OpenCV decides from its content: '<' first is XML, '{' JSON, else YAML.
CalibrationFormat detectCalibrationFormat(std::string_view text);
// "YAML", "XML" or "JSON".
std::string_view calibrationFormatName(CalibrationFormat format);

// A text outside the subset read: the line (from 1) and what is wrong there.
class CalibrationSyntaxError : public std::runtime_error {
public:
    CalibrationSyntaxError(int line, const std::string& reason, bool too_deep = false)
        : std::runtime_error(reason), line_(line), too_deep_(too_deep)
    {
    }
    int line() const { return line_; }
    // Whether the text nests deeper than the parser's max_depth.
    bool tooDeep() const { return too_deep_; }

private:
    int line_;
    bool too_deep_;
};

// The tree of `text` in the format detectCalibrationFormat gives. A file of only blanks and
// comments (and a YAML directive) gives a None root. Throws CalibrationSyntaxError.
CalibrationNode parseCalibrationText(std::string_view text, int max_depth);

// The three parsers. YAML: the %YAML directive, one optional "---", block maps and sequences,
// flow collections over lines, plain and quoted scalars, the !!opencv-matrix tag. XML: OpenCV's
// <opencv_storage> with elements holding scalars, whitespace-separated lists, child elements
// (<_> children: a sequence), type_id, comments and entities. JSON: RFC 8259 plus what OpenCV's
// writer adds (.Nan/.Inf, "10.", \' in strings); a "type_id" member becomes the map's tag.
CalibrationNode parseCalibrationYaml(std::string_view text, int max_depth);
CalibrationNode parseCalibrationXml(std::string_view text, int max_depth);
CalibrationNode parseCalibrationJson(std::string_view text, int max_depth);

} // namespace lumis
