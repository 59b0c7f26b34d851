#pragma once
// What the three calibration parsers (calibration_yaml.cpp, calibration_xml.cpp,
// calibration_json.cpp) share: line numbers, OpenCV's number syntax, messages that quote input.
#include <lumis/core/io/detail/calibration_node.hpp>
#include <lumis/core/io/detail/calibration_text.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace lumis::calibration_scan {

// The line (from 1) of a byte offset, counted from the last offset asked, forward or back (so a
// parser that moves forward, and looks back only over what it just read, pays about once).
class LineCounter {
public:
    explicit LineCounter(std::string_view text) : text_(text) {}
    int lineAt(std::size_t offset);

private:
    std::string_view text_;
    std::size_t counted_to_ = 0;
    int line_ = 1;
};

[[noreturn]] inline void fail(int line, const std::string& reason) { throw CalibrationSyntaxError(line, reason); }

// Throws the too-deep error when `depth` passes `max_depth`.
void checkDepth(std::size_t depth, int max_depth, int line);

// `token` as OpenCV reads an unquoted scalar: an integer ("-12"), a real ("1.5e-3", "10.", ".5",
// ".Nan", "-.Inf"); the result in `out`. False when it is not a number.
bool parseNumber(std::string_view token, int line, CalibrationNode& out);

// A number when `token` is one, else a string.
CalibrationNode plainScalar(std::string_view token, int line);

// `text` quoted for a message: at most 40 characters, bytes outside printable ASCII as \xNN.
std::string quote(std::string_view text);

// Appends code point `cp` as UTF-8. False for a surrogate, NUL or a value past U+10FFFF.
bool appendUtf8(std::string& out, std::uint32_t cp);

// Value of `digits` as hexadecimal; -1 when one is not a hex digit.
long hexValue(std::string_view digits);

// The first control character (other than tab, LF, CR) in `text`, or npos.
std::size_t findControlCharacter(std::string_view text);

} // namespace lumis::calibration_scan
