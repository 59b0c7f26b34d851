#include <lumis/core/tracking/detail/calibration_file.hpp>

#include <lumis/core/error.hpp>
#include <lumis/core/io/detail/calibration_text.hpp>
#include <lumis/core/io/file_io.hpp>

#include <algorithm>
#include <cstddef>

namespace lumis {

CalibrationNode readCalibrationTree(const std::string& path, std::string_view what)
{
    const std::string bytes = readFileBytes(path, kMaxCalibrationFileBytes, what);
    const std::string name = "cannot read the " + std::string(what) + " '" + path + "': ";
    if (bytes.find_first_not_of(" \t\r\n") == std::string::npos)
        throw Error(name + "the file is empty");
    if (const std::size_t nul = bytes.find('\0'); nul != std::string::npos) {
        const auto line = 1 + std::count(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(nul), '\n');
        throw Error(name + "line " + std::to_string(line) + ": a NUL byte at offset " + std::to_string(nul) +
                    ": not a YAML, XML or JSON text file");
    }
    const CalibrationFormat format = detectCalibrationFormat(bytes);
    CalibrationNode root;
    try {
        root = parseCalibrationText(bytes, kMaxCalibrationNesting);
    } catch (const CalibrationSyntaxError& e) {
        const std::string where = "line " + std::to_string(e.line()) + ": " + e.what();
        if (e.tooDeep())
            throw Error(name + where + " (kMaxCalibrationNesting)");
        throw Error(name + where + " (not a readable " + std::string(calibrationFormatName(format)) + " calibration file)");
    }
    if (root.isNone())
        throw Error(name + "the file holds no keys");
    if (!root.isMap())
        throw Error(name + "line " + std::to_string(root.line()) + ": the top level is " + std::string(root.kindName()) +
                    ", not a map of keys");
    return root;
}

} // namespace lumis
