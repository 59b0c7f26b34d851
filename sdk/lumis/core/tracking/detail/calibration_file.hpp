#pragma once
// Reading a calibration file (camera intrinsics, dual-fisheye lenses) safely. lumis parses the
// YAML, XML or JSON itself, strictly and without recursion (lumis/core/io/detail/calibration_text.hpp):
// OpenCV's FileStorage parsers hung, crashed or overflowed their stack on hostile text, so they
// never see a calibration file (docs/reliability.md). Writing still uses cv::FileStorage, and what
// it writes reads back.
#include <lumis/core/io/detail/calibration_node.hpp>

#include <cstdint>
#include <string>
#include <string_view>

namespace lumis {

// Largest calibration file read: 1 MiB (real ones are under 10 KB).
inline constexpr std::uintmax_t kMaxCalibrationFileBytes = std::uintmax_t{1} << 20;
// Deepest nesting accepted: 64 levels of maps/sequences (real files use 3).
inline constexpr int kMaxCalibrationNesting = 64;

// Reads `path` (a regular file of at most kMaxCalibrationFileBytes, no NUL byte, nesting at most
// kMaxCalibrationNesting) and returns its top-level map. Anything else — a syntax error, a root
// that is not a map, an empty file — throws lumis::Error "cannot read the <what> '<path>': …",
// with the line for an error in the text.
CalibrationNode readCalibrationTree(const std::string& path, std::string_view what);

} // namespace lumis
