#pragma once
// The pieces of calibration YAML below the block structure (calibration_yaml.cpp): quoted and
// plain scalars, tags, and flow collections ([ ], { }) that may span lines.
#include <lumis/core/io/detail/calibration_node.hpp>
#include <lumis/core/io/detail/calibration_scan.hpp>

#include <cstddef>
#include <string>
#include <string_view>

namespace lumis::calibration_yaml {

// The text and its line numbers, shared by the block and flow parsers.
struct YamlText {
    std::string_view text;
    calibration_scan::LineCounter lines;
    int max_depth;
    std::size_t line_from = 1, line_newline = 0; // the remembered line: [line_from, line_newline]

    YamlText(std::string_view t, int depth) : text(t), lines(t), max_depth(depth) {}
    int lineAt(std::size_t offset) { return lines.lineAt(offset); }
    [[noreturn]] void fail(std::size_t offset, const std::string& reason) { calibration_scan::fail(lineAt(offset), reason); }
    char at(std::size_t offset) const { return offset < text.size() ? text[offset] : '\0'; }
    bool blankAt(std::size_t offset) const { return at(offset) == ' ' || at(offset) == '\t'; }
    // The end of the line holding `offset` (its '\n', or the text's end), without a '\r' before it.
    // Remembered per line: a flow collection asks once per item, and one line may hold 10^5 items.
    std::size_t lineEnd(std::size_t offset);
    // Skips spaces and tabs from `offset` up to `end`.
    std::size_t skipBlanks(std::size_t offset, std::size_t end) const;
    // Whether only blanks and a comment follow `offset` before `end`.
    bool restIsBlank(std::size_t offset, std::size_t end) const;
};

// A quoted scalar starting at `offset` ('"' or '\''), which must end before `end` (on its line).
// Returns the value; `offset` moves past the closing quote.
std::string quotedScalar(YamlText& y, std::size_t& offset, std::size_t end);

// Whether `c` may not start a plain scalar, and why ("" when it may).
std::string_view reasonNoPlainStart(char c, char next);

// A tag ("!!opencv-matrix") at `offset`; `offset` moves past it. Other tags are refused.
void readTag(YamlText& y, std::size_t& offset, std::size_t end);

// A flow collection starting at `offset` ('[' or '{'), nested at most `max_depth - depth` more
// levels, possibly over several lines. `offset` moves past its closing bracket.
CalibrationNode flowCollection(YamlText& y, std::size_t& offset, std::size_t depth);

} // namespace lumis::calibration_yaml
