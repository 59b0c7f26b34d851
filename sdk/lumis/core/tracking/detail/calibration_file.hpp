#pragma once
// Opening a calibration file (camera intrinsics, dual-fisheye) for OpenCV's FileStorage safely:
// its parsers recurse once per nesting level and crash on deep nesting, so the size and the
// nesting depth are bounded before OpenCV sees a byte (docs/reliability.md).
#include <lumis/core/error.hpp>

#include <opencv2/core.hpp> // cv::Exception
#include <opencv2/core/persistence.hpp>

#include <exception>

#include <cstdint>
#include <string>
#include <string_view>

namespace lumis {

// Largest calibration file read: 1 MiB (real ones are under 10 KB).
inline constexpr std::uintmax_t kMaxCalibrationFileBytes = std::uintmax_t{1} << 20;
// Deepest nesting accepted: 64 levels of maps/sequences (real files use 3).
inline constexpr int kMaxCalibrationNesting = 64;

// The nesting depth of YAML, JSON or XML text, counted without recursion: flow brackets ({ [),
// block indentation levels and "- " entries for YAML, elements for XML. Quoted strings and
// comments are skipped.
int markupNestingDepth(std::string_view text);

// Reads `path` (a regular file of at most kMaxCalibrationFileBytes, nesting at most
// kMaxCalibrationNesting) and opens it from memory into `fs` (an out parameter: a copied
// FileStorage shares its parser state). Throws lumis::Error naming `what` and the path.
void openCalibrationFile(const std::string& path, std::string_view what, cv::FileStorage& fs);

// Opens `path` as openCalibrationFile does and returns `read(fs)`. What OpenCV's FileNode
// accessors throw on a file of the wrong shape (a root that is a sequence, a value of the wrong
// type: cv::Exception, std::length_error…) becomes a lumis::Error naming `what` and the path.
template <typename Read>
auto readCalibrationFile(const std::string& path, std::string_view what, Read&& read)
{
    cv::FileStorage fs;
    openCalibrationFile(path, what, fs);
    const auto fail = [&](const char* reason) {
        return Error("cannot read the " + std::string(what) + " '" + path + "': not a calibration file OpenCV can walk (" +
                     reason + ")");
    };
    try {
        return read(fs);
    } catch (const Error&) {
        throw;
    } catch (const cv::Exception& e) {
        throw fail(e.err.c_str());
    } catch (const std::exception& e) {
        throw fail(e.what());
    }
}

} // namespace lumis
