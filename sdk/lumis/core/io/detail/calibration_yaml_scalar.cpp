#include <lumis/core/io/detail/calibration_yaml_scalar.hpp>

#include <utility>
#include <vector>

namespace lumis::calibration_yaml {

using calibration_scan::quote;

std::size_t YamlText::lineEnd(std::size_t offset)
{
    if (offset < line_from || offset > line_newline) {
        const std::size_t newline = text.find('\n', offset);
        line_newline = newline == std::string_view::npos ? text.size() : newline;
        line_from = offset;
    }
    std::size_t end = line_newline;
    if (end > offset && text[end - 1] == '\r')
        --end;
    return end;
}

std::size_t YamlText::skipBlanks(std::size_t offset, std::size_t end) const
{
    while (offset < end && blankAt(offset))
        ++offset;
    return offset;
}

bool YamlText::restIsBlank(std::size_t offset, std::size_t end) const
{
    offset = skipBlanks(offset, end);
    return offset >= end || text[offset] == '#';
}

namespace {

// One escape of a double-quoted scalar at `offset` (after the backslash); `offset` moves past it.
void appendEscape(YamlText& y, std::size_t& offset, std::size_t end, std::string& out)
{
    const char c = y.at(offset);
    const std::size_t at = offset++;
    switch (c) {
    case '\\': out += '\\'; return;
    case '"': out += '"'; return;
    case '\'': out += '\''; return; // not YAML, but what OpenCV's writer puts before a '
    case '/': out += '/'; return;
    case 'n': out += '\n'; return;
    case 't': out += '\t'; return;
    case 'r': out += '\r'; return;
    case 'b': out += '\b'; return;
    case 'f': out += '\f'; return;
    case 'a': out += '\a'; return;
    case 'v': out += '\v'; return;
    case 'e': out += '\x1b'; return;
    case ' ': out += ' '; return;
    default: break;
    }
    const std::size_t digits = c == 'x' ? 2 : c == 'u' ? 4 : c == 'U' ? 8 : 0;
    if (digits == 0)
        y.fail(at, "an unknown escape '\\" + std::string(1, c) + "' in a double-quoted string");
    if (offset + digits > end)
        y.fail(at, "a '\\" + std::string(1, c) + "' escape with fewer than " + std::to_string(digits) + " hex digits");
    const long cp = digits == 8 && y.text.substr(offset, 2) != "00"
                        ? -1
                        : calibration_scan::hexValue(y.text.substr(offset + (digits == 8 ? 2 : 0), digits == 8 ? 6 : digits));
    if (cp < 0 || !calibration_scan::appendUtf8(out, static_cast<std::uint32_t>(cp)))
        y.fail(at, "the escape " + quote(y.text.substr(at - 1, digits + 2)) + " is not a character a calibration file may hold");
    offset += digits;
}

} // namespace

std::string quotedScalar(YamlText& y, std::size_t& offset, std::size_t end)
{
    const char q = y.at(offset);
    const std::size_t start = offset++;
    std::string out;
    while (true) {
        if (offset >= end)
            y.fail(start, std::string("a ") + (q == '"' ? "double" : "single") +
                              "-quoted string that does not end on its line (strings over several lines are not read)");
        const char c = y.text[offset];
        if (c == q) {
            if (q == '\'' && y.at(offset + 1) == '\'') { // '' is a quote inside single quotes
                out += '\'';
                offset += 2;
                continue;
            }
            ++offset;
            return out;
        }
        if (c == '\\' && q == '"') {
            ++offset;
            appendEscape(y, offset, end, out);
            continue;
        }
        out += c;
        ++offset;
    }
}

std::string_view reasonNoPlainStart(char c, char next)
{
    const bool blank_next = next == ' ' || next == '\t' || next == '\0' || next == '\n' || next == '\r';
    switch (c) {
    case '&': return "anchors ('&') are not read";
    case '*': return "aliases ('*') are not read";
    case '|':
    case '>': return "block scalars ('|', '>') are not read";
    case '?': return "explicit keys ('? ') are not read";
    case '@':
    case '`': return "'@' and '`' are reserved in YAML";
    case '%': return "a '%' directive may only stand on the first line";
    case ',':
    case ']':
    case '}': return "a stray ',', ']' or '}'";
    case ':': return "a value without a key";
    case '#': return "a '#' comment needs a blank before it";
    case '-':
        if (blank_next)
            return "a '- ' entry where a value belongs";
        break;
    default: break;
    }
    return "";
}

void readTag(YamlText& y, std::size_t& offset, std::size_t end)
{
    const std::size_t start = offset;
    while (offset < end && !y.blankAt(offset) && y.text[offset] != '{' && y.text[offset] != '[' &&
           y.text[offset] != ',')
        ++offset;
    const std::string_view tag = y.text.substr(start, offset - start);
    if (tag != "!!opencv-matrix")
        y.fail(start, "the tag " + quote(tag) + " is not read (calibration files use only !!opencv-matrix)");
}

namespace {

// Skips blanks, line ends and comments inside a flow collection. A document marker at the start of
// a line ends the document even there, so it is refused.
std::size_t skipFlowSpace(YamlText& y, std::size_t offset)
{
    while (offset < y.text.size()) {
        const char c = y.text[offset];
        if (c == ' ' || c == '\t' || c == '\r') {
            ++offset;
        } else if (c == '\n') {
            ++offset;
            const std::string_view rest = y.text.substr(offset, 4);
            if ((rest.starts_with("---") || rest.starts_with("...")) &&
                (rest.size() == 3 || rest[3] == ' ' || rest[3] == '\t' || rest[3] == '\n' || rest[3] == '\r'))
                y.fail(offset, "a document marker '" + std::string(rest.substr(0, 3)) + "' inside a '[' or '{'");
        } else if (c == '#' && offset > 0 && (y.blankAt(offset - 1) || y.text[offset - 1] == '\n')) {
            offset = y.lineEnd(offset);
        } else {
            break;
        }
    }
    return offset;
}

bool endsPlainInFlow(const YamlText& y, std::size_t offset)
{
    const char c = y.at(offset);
    if (c == '\0' || c == '\n' || c == '\r' || c == ',' || c == '[' || c == ']' || c == '{' || c == '}')
        return true;
    if (c == '#' && y.blankAt(offset - 1))
        return true;
    if (c == ':') {
        const char n = y.at(offset + 1);
        return n == '\0' || n == ' ' || n == '\t' || n == '\n' || n == '\r' || n == ',' || n == '[' || n == ']' ||
               n == '{' || n == '}';
    }
    return offset >= y.text.size();
}

} // namespace

CalibrationNode flowCollection(YamlText& y, std::size_t& offset, std::size_t depth)
{
    enum class Expect { Item, Key, Value, Separator };
    struct Frame {
        CalibrationNode* node;
        bool map;
        Expect expect;
        std::string key;
        std::size_t opened_at;
    };
    const auto opened = [&](std::size_t at) {
        return y.text[at] == '{' ? CalibrationNode::map(y.lineAt(at)) : CalibrationNode::sequence(y.lineAt(at));
    };
    CalibrationNode root = opened(offset);
    std::vector<Frame> stack;
    stack.push_back({&root, y.text[offset] == '{', y.text[offset] == '{' ? Expect::Key : Expect::Item, "", offset});
    calibration_scan::checkDepth(depth + 1, y.max_depth, y.lineAt(offset));
    ++offset;
    // Places `value` where the top frame expects it.
    const auto attach = [&](CalibrationNode value, std::size_t at) {
        Frame& f = stack.back();
        f.expect = Expect::Separator;
        if (!f.map)
            return &f.node->append(std::move(value));
        CalibrationNode* slot = f.node->insert(f.key, std::move(value));
        if (slot == nullptr)
            y.fail(at, "the key " + quote(f.key) + " appears twice in one map");
        return slot;
    };
    bool tagged = false; // a !!opencv-matrix read, waiting for its '{'
    while (!stack.empty()) {
        offset = skipFlowSpace(y, offset);
        Frame& f = stack.back();
        const char close = f.map ? '}' : ']';
        if (offset >= y.text.size())
            y.fail(offset, std::string("the '") + (f.map ? '{' : '[') + "' opened on line " +
                               std::to_string(y.lineAt(f.opened_at)) + " is never closed");
        const char c = y.text[offset];
        if (f.expect == Expect::Separator) {
            if (c == ',') {
                f.expect = f.map ? Expect::Key : Expect::Item;
                ++offset;
            } else if (c == close) {
                stack.pop_back();
                ++offset;
            } else {
                y.fail(offset, std::string("expected ',' or '") + close + "' after an item, found " +
                                   quote(y.text.substr(offset, 1)) + " (plain scalars over several lines are not read)");
            }
            continue;
        }
        if (f.expect == Expect::Value && !tagged && (c == close || c == ','))
            y.fail(offset, "the key " + quote(f.key) + " has no value");
        if (c == close && !tagged) { // empty, or after a trailing comma
            stack.pop_back();
            ++offset;
            continue;
        }
        if (c == '!') {
            if (tagged || (f.map && f.expect == Expect::Key))
                y.fail(offset, "a tag where none belongs");
            readTag(y, offset, y.lineEnd(offset));
            tagged = true;
            continue;
        }
        if (tagged && c != '{')
            y.fail(offset, "!!opencv-matrix must tag a map ('{ rows: …, cols: …, dt: …, data: […] }')");
        if (c == '[' || c == '{') {
            if (f.map && f.expect == Expect::Key)
                y.fail(offset, "a collection as a map key is not read");
            CalibrationNode* node = attach(opened(offset), offset);
            if (tagged)
                node->setTag("opencv-matrix");
            tagged = false;
            stack.push_back({node, c == '{', c == '{' ? Expect::Key : Expect::Item, "", offset});
            calibration_scan::checkDepth(depth + stack.size(), y.max_depth, y.lineAt(offset));
            ++offset;
            continue;
        }
        // A scalar: quoted, or plain up to a flow indicator, ": ", " #" or the line's end.
        const std::size_t start = offset;
        std::string text;
        const bool quoted = c == '"' || c == '\'';
        if (quoted) {
            text = quotedScalar(y, offset, y.lineEnd(offset));
        } else {
            if (c == ']' || c == '}')
                y.fail(offset, std::string("'") + c + "' does not close the '" + (f.map ? '{' : '[') + "' opened on line " +
                                   std::to_string(y.lineAt(f.opened_at)));
            if (const std::string_view why = reasonNoPlainStart(c, y.at(offset + 1)); !why.empty())
                y.fail(offset, std::string(why));
            while (!endsPlainInFlow(y, offset))
                ++offset;
            std::size_t end = offset;
            while (end > start && y.blankAt(end - 1))
                --end;
            text = std::string(y.text.substr(start, end - start));
        }
        const std::size_t after = y.skipBlanks(offset, y.lineEnd(offset));
        if (f.map && f.expect == Expect::Key) {
            if (y.at(after) != ':')
                y.fail(after, "expected ':' after the key " + quote(text) + " in a '{ }' map");
            f.key = std::move(text);
            f.expect = Expect::Value;
            offset = after + 1;
            continue;
        }
        if (!f.map && y.at(after) == ':')
            y.fail(after, "'key: value' inside a '[ ]' sequence is not read; write [ { key: value } ]");
        attach(quoted ? CalibrationNode::string(std::move(text), y.lineAt(start)) : calibration_scan::plainScalar(text, y.lineAt(start)),
               start);
    }
    return root;
}

} // namespace lumis::calibration_yaml
