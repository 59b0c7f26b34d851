#include <lumis/core/tracking/detail/calibration_file.hpp>

#include <lumis/core/error.hpp>
#include <lumis/core/io/file_io.hpp>

#include <opencv2/core.hpp>

#include <algorithm>
#include <vector>

namespace lumis {
namespace {

bool isBlank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

// XML: open elements (<a>) minus closed ones (</a>); <?…?>, <!…> and <a/> do not nest.
int xmlDepth(std::string_view t)
{
    int depth = 0, deepest = 0;
    for (std::size_t i = 0; i < t.size(); ++i) {
        if (t[i] != '<')
            continue;
        const std::size_t close = t.find('>', i);
        if (close == std::string_view::npos)
            break;
        const char kind = i + 1 < t.size() ? t[i + 1] : '\0';
        if (kind == '/')
            depth = std::max(0, depth - 1);
        else if (kind != '?' && kind != '!' && t[close - 1] != '/')
            deepest = std::max(deepest, ++depth);
        i = close;
    }
    return deepest;
}

// Whether a block line's content (after its indentation and "- " entries) starts as a mapping
// key ("key:" then a blank or the line's end, the key plain or quoted) or a flow collection.
bool startsWithKey(std::string_view rest)
{
    if (rest.empty())
        return false;
    std::size_t k = 0;
    if (rest[0] == '[' || rest[0] == '{')
        return true;
    if (rest[0] == '"' || rest[0] == '\'') {
        k = rest.find(rest[0], 1);
        if (k == std::string_view::npos)
            return false;
        ++k;
    }
    for (; k < rest.size() && rest[k] != '\n'; ++k) {
        if (rest[k] == '#' && k > 0 && isBlank(rest[k - 1]))
            return false;
        if (rest[k] == ':')
            return k > 0 && (k + 1 == rest.size() || isBlank(rest[k + 1]));
    }
    return false;
}

struct YamlScan {
    int depth = 0;
    std::string problem; // the first line OpenCV's parser cannot be trusted with; "" when none
};

// YAML and JSON: flow depth ({ [) plus, for each line, the block levels open at its indentation
// and the "- " entries that start it. OpenCV's parser loops forever on some malformed block
// lines (fuzzing found "%YAML:1.0\n g: 9\nab  -\nc" and "   pp --" lines), so a block line must
// be a key or a "- " entry, and a line less indented than the level it closes must land on an
// open level (YAML's rule); the first line that breaks either is reported.
YamlScan scanYaml(std::string_view t)
{
    std::vector<std::size_t> block; // indentation columns of the open block levels
    int flow = 0, deepest = 0;
    std::string problem;
    char quote = '\0';
    std::size_t i = 0;
    for (int line = 1; i < t.size(); ++line) {
        // Start of a line (outside flow and quotes): indentation and leading "- " entries.
        std::size_t column = 0;
        if (flow == 0 && quote == '\0') {
            while (i < t.size() && t[i] == ' ') {
                ++i;
                ++column;
            }
            const bool directive = column == 0 && (t.substr(i).starts_with('%') || t.substr(i).starts_with("---"));
            const bool content = i < t.size() && t[i] != '\n' && t[i] != '\r' && t[i] != '#' && !directive;
            if (content) {
                bool closed = false;
                while (!block.empty() && block.back() > column) {
                    block.pop_back();
                    closed = true;
                }
                if (closed && (block.empty() || block.back() != column) && problem.empty())
                    problem = "line " + std::to_string(line) + ": indented " + std::to_string(column) +
                              " spaces, which matches no enclosing block level";
                if (!block.empty() && block.back() == column)
                    block.pop_back();
                block.push_back(column);
                bool entry = false;
                while (i + 1 < t.size() && t[i] == '-' && isBlank(t[i + 1])) {
                    i += 1;
                    ++column;
                    while (i < t.size() && t[i] == ' ') {
                        ++i;
                        ++column;
                    }
                    block.push_back(column);
                    entry = true;
                }
                if (!entry && !startsWithKey(t.substr(i)) && problem.empty())
                    problem = "line " + std::to_string(line) +
                              ": neither 'key: value' nor a '- ' entry (calibration files keep to the YAML "
                              "OpenCV writes: no plain scalars spread over lines)";
                deepest = std::max(deepest, static_cast<int>(block.size()));
            }
        }
        // The rest of the line.
        for (; i < t.size() && t[i] != '\n'; ++i) {
            const char c = t[i];
            if (quote != '\0') {
                if (c == '\\' && quote == '"')
                    ++i;
                else if (c == quote)
                    quote = '\0';
                continue;
            }
            if (c == '"' || c == '\'') {
                quote = c;
            } else if (c == '#' && (i == 0 || isBlank(t[i - 1]))) {
                while (i + 1 < t.size() && t[i + 1] != '\n')
                    ++i;
            } else if (c == '{' || c == '[') {
                deepest = std::max(deepest, static_cast<int>(block.size()) + ++flow);
            } else if ((c == '}' || c == ']') && flow > 0) {
                --flow;
            }
        }
        ++i; // the newline
    }
    return {deepest, problem};
}

// OpenCV's YAML parser loops forever on some malformed multi-document text (a 177-byte file found
// by fuzzing: "---%…" followed by a "--,-" line). A calibration file is one document: a %YAML
// directive on the first line at most, then at most one "---" marker, alone on its line, before
// any content. Returns what is wrong, or "" when the text keeps to that.
std::string yamlDocumentProblem(std::string_view t)
{
    bool content_seen = false, marker_seen = false;
    std::size_t line_start = 0;
    for (int line = 1; line_start < t.size(); ++line) {
        std::size_t end = t.find('\n', line_start);
        if (end == std::string_view::npos)
            end = t.size();
        std::string_view l = t.substr(line_start, end - line_start);
        while (!l.empty() && (l.back() == '\r' || l.back() == ' ' || l.back() == '\t'))
            l.remove_suffix(1);
        const std::string where = "line " + std::to_string(line) + ": ";
        if (!l.empty() && l.front() == '%') {
            if (line != 1)
                return where + "a '%' directive after the first line";
        } else if (l.starts_with("---") || l.starts_with("...")) {
            if (l.size() > 3 || l.front() == '.')
                return where + "'" + std::string(l.substr(0, 3)) + "' must stand alone (one document per file)";
            if (marker_seen || content_seen)
                return where + "a second YAML document (one document per file)";
            marker_seen = true;
        } else if (l.find_first_not_of(" \t") != std::string_view::npos && l[l.find_first_not_of(" \t")] != '#') {
            content_seen = true;
        }
        line_start = end + 1;
    }
    return "";
}

} // namespace

int markupNestingDepth(std::string_view text)
{
    const std::size_t first = text.find_first_not_of(" \t\r\n");
    if (first != std::string_view::npos && text[first] == '<')
        return xmlDepth(text);
    return scanYaml(text).depth;
}

void openCalibrationFile(const std::string& path, std::string_view what, cv::FileStorage& fs)
{
    const std::string bytes = readFileBytes(path, kMaxCalibrationFileBytes, what);
    const std::string name = std::string(what) + " '" + path + "'";
    if (bytes.find_first_not_of(" \t\r\n") == std::string::npos)
        throw Error("cannot read the " + name + ": the file is empty");
    // A text format holds no NUL: OpenCV's XML parser reads past one (a crash found by fuzzing).
    if (const std::size_t nul = bytes.find('\0'); nul != std::string::npos)
        throw Error("cannot read the " + name + ": a NUL byte at offset " + std::to_string(nul) +
                    ": not a YAML, XML or JSON text file");
    const std::size_t first = bytes.find_first_not_of(" \t\r\n");
    if (bytes[first] != '<' && bytes[first] != '{') {
        if (const std::string problem = yamlDocumentProblem(bytes); !problem.empty())
            throw Error("cannot read the " + name + ": " + problem);
        if (const std::string problem = scanYaml(bytes).problem; !problem.empty())
            throw Error("cannot read the " + name + ": " + problem);
    }
    const int depth = markupNestingDepth(bytes);
    if (depth > kMaxCalibrationNesting)
        throw Error("cannot read the " + name + ": it nests " + std::to_string(depth) + " levels deep, more than " +
                    std::to_string(kMaxCalibrationNesting) + " (kMaxCalibrationNesting)");
    try {
        if (!fs.open(bytes, cv::FileStorage::READ | cv::FileStorage::MEMORY))
            throw Error("cannot read the " + name + ": not a readable OpenCV YAML, XML or JSON file");
    } catch (const cv::Exception& e) {
        throw Error("cannot read the " + name + ": not a readable OpenCV YAML, XML or JSON file (" + e.err + ")");
    } catch (const std::exception& e) { // OpenCV's parsers also throw std::length_error and kin
        throw Error("cannot read the " + name + ": not a readable OpenCV YAML, XML or JSON file (" + e.what() + ")");
    }
}

} // namespace lumis
