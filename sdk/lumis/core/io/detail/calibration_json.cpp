// JSON calibration files: RFC 8259, plus what OpenCV's JSON writer emits that JSON lacks (".Nan",
// ".Inf", "10.", the escape \'). One loop with a stack of open arrays and objects; no recursion.
#include <lumis/core/io/detail/calibration_scan.hpp>
#include <lumis/core/io/detail/calibration_text.hpp>

#include <utility>
#include <vector>

namespace lumis {
namespace {

using calibration_scan::quote;

bool isJsonSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
bool endsBareToken(char c) { return isJsonSpace(c) || c == ',' || c == ':' || c == '[' || c == ']' || c == '{' || c == '}' || c == '"'; }

class JsonParser {
public:
    JsonParser(std::string_view text, int max_depth) : t_(text), lines_(text), max_depth_(max_depth) {}
    CalibrationNode parse();

private:
    enum class Expect { FirstItem, Item, FirstKey, Key, Colon, Value, Separator };
    struct Open {
        CalibrationNode node;
        Expect expect;
        std::string key;
        std::size_t key_at = 0;
        std::size_t at;
    };

    std::string_view t_;
    calibration_scan::LineCounter lines_;
    int max_depth_;
    std::size_t pos_ = 0;
    std::vector<Open> open_;

    [[noreturn]] void fail(std::size_t at, const std::string& reason) { calibration_scan::fail(lines_.lineAt(at), reason); }
    void skipSpace()
    {
        while (pos_ < t_.size() && isJsonSpace(t_[pos_]))
            ++pos_;
    }
    std::string readString();
    void appendEscape(std::string& out, std::size_t string_at);
    CalibrationNode bareToken();
    // Puts a finished value where the innermost open collection expects it.
    void place(CalibrationNode value, std::size_t at);
};

CalibrationNode JsonParser::parse()
{
    CalibrationNode root;
    bool done = false;
    skipSpace();
    while (!done) {
        skipSpace();
        if (pos_ >= t_.size()) {
            if (open_.empty())
                fail(pos_, "the file holds no JSON value");
            fail(pos_, std::string("the file ends inside the '") + (open_.back().node.isMap() ? '{' : '[') +
                           "' opened on line " + std::to_string(lines_.lineAt(open_.back().at)));
        }
        const char c = t_[pos_];
        const std::size_t at = pos_;
        Expect expect = open_.empty() ? Expect::Value : open_.back().expect;
        if (expect == Expect::Separator) {
            const bool map = open_.back().node.isMap();
            if (c == ',') {
                open_.back().expect = map ? Expect::Key : Expect::Item;
                ++pos_;
                continue;
            }
            if (c != (map ? '}' : ']'))
                fail(at, std::string("expected ',' or '") + (map ? '}' : ']') + "', found " + quote(t_.substr(at, 1)));
            ++pos_;
            CalibrationNode finished = std::move(open_.back().node);
            open_.pop_back();
            if (open_.empty()) {
                root = std::move(finished);
                done = true;
            } else {
                place(std::move(finished), at);
            }
            continue;
        }
        if ((expect == Expect::FirstItem && c == ']') || (expect == Expect::FirstKey && c == '}')) {
            open_.back().expect = Expect::Separator; // empty: closed by the branch above
            continue;
        }
        if (expect == Expect::FirstKey || expect == Expect::Key) {
            if (c != '"')
                fail(at, "expected a key in double quotes, found " + quote(t_.substr(at, 1)) +
                             (c == '}' ? " (a ',' before '}')" : ""));
            open_.back().key = readString();
            open_.back().key_at = at;
            open_.back().expect = Expect::Colon;
            continue;
        }
        if (expect == Expect::Colon) {
            if (c != ':')
                fail(at, "expected ':' after the key " + quote(open_.back().key));
            ++pos_;
            open_.back().expect = Expect::Value;
            continue;
        }
        // A value: an item of an array, a member's value, or the whole document.
        if (c == '[' || c == '{') {
            const int line = lines_.lineAt(at);
            open_.push_back({c == '{' ? CalibrationNode::map(line) : CalibrationNode::sequence(line),
                             c == '{' ? Expect::FirstKey : Expect::FirstItem, "", 0, at});
            calibration_scan::checkDepth(open_.size(), max_depth_, line);
            ++pos_;
            continue;
        }
        if (open_.empty())
            fail(at, "the file is not a JSON object");
        if (c == ']' || c == '}' || c == ',')
            fail(at, "expected a value, found " + quote(t_.substr(at, 1)) + (c == ',' ? "" : " (a ',' before it?)"));
        if (c == '"') {
            const int line = lines_.lineAt(at);
            place(CalibrationNode::string(readString(), line), at);
        } else {
            place(bareToken(), at);
        }
    }
    skipSpace();
    if (pos_ < t_.size())
        fail(pos_, "more after the JSON object's closing '}'");
    return root;
}

void JsonParser::place(CalibrationNode value, std::size_t at)
{
    Open& o = open_.back();
    o.expect = Expect::Separator;
    if (o.node.isSeq()) {
        o.node.append(std::move(value));
        return;
    }
    if (o.key == "type_id") { // OpenCV's type tag, as XML's type_id attribute
        if (!value.isString() || value.string() != "opencv-matrix")
            fail(at, "\"type_id\" " + quote(value.string()) + " is not read (calibration files use only \"opencv-matrix\")");
        if (!o.node.tag().empty())
            fail(o.key_at, "the key \"type_id\" appears twice in one object");
        o.node.setTag(value.string());
        return;
    }
    if (o.node.insert(o.key, std::move(value)) == nullptr)
        fail(o.key_at, "the key " + quote(o.key) + " appears twice in one object");
}

std::string JsonParser::readString()
{
    const std::size_t start = pos_++;
    std::string out;
    while (true) {
        if (pos_ >= t_.size() || t_[pos_] == '\n')
            fail(start, "a string that does not end on its line");
        const char c = t_[pos_];
        if (c == '"') {
            ++pos_;
            return out;
        }
        if (static_cast<unsigned char>(c) < 0x20)
            fail(pos_, "a control character inside a string (escape it)");
        if (c == '\\') {
            appendEscape(out, start);
            continue;
        }
        out += c;
        ++pos_;
    }
}

void JsonParser::appendEscape(std::string& out, std::size_t string_at)
{
    const std::size_t at = pos_;
    const char e = pos_ + 1 < t_.size() ? t_[pos_ + 1] : '\0';
    pos_ += 2;
    switch (e) {
    case '"': out += '"'; return;
    case '\\': out += '\\'; return;
    case '/': out += '/'; return;
    case '\'': out += '\''; return; // not JSON, but what OpenCV's writer puts before a '
    case 'b': out += '\b'; return;
    case 'f': out += '\f'; return;
    case 'n': out += '\n'; return;
    case 'r': out += '\r'; return;
    case 't': out += '\t'; return;
    case 'u': break;
    default: fail(at, "an unknown escape " + quote(t_.substr(at, 2)) + " in a string");
    }
    long cp = calibration_scan::hexValue(t_.substr(pos_, 4));
    if (t_.substr(pos_, 4).size() < 4)
        cp = -1;
    pos_ += 4;
    if (cp >= 0xD800 && cp <= 0xDBFF && t_.substr(pos_, 2) == "\\u") { // a surrogate pair
        const long low = t_.substr(pos_ + 2, 4).size() == 4 ? calibration_scan::hexValue(t_.substr(pos_ + 2, 4)) : -1;
        if (low >= 0xDC00 && low <= 0xDFFF) {
            cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
            pos_ += 6;
        }
    }
    if (cp < 0 || !calibration_scan::appendUtf8(out, static_cast<std::uint32_t>(cp)))
        fail(string_at, "the escape " + quote(t_.substr(at, 6)) + " is not a character a calibration file may hold");
}

CalibrationNode JsonParser::bareToken()
{
    const std::size_t start = pos_;
    while (pos_ < t_.size() && !endsBareToken(t_[pos_]))
        ++pos_;
    const std::string_view token = t_.substr(start, pos_ - start);
    const int line = lines_.lineAt(start);
    if (token == "true" || token == "false") // OpenCV writes booleans as integers; read them so
        return CalibrationNode::integer(token == "true" ? 1 : 0, line);
    if (token == "null")
        fail(start, "null is not a calibration value (leave the key out)");
    CalibrationNode number;
    if (!calibration_scan::parseNumber(token, line, number))
        fail(start, quote(token) + " is not a JSON value (strings go in double quotes)");
    return number;
}

} // namespace

CalibrationNode parseCalibrationJson(std::string_view text, int max_depth) { return JsonParser(text, max_depth).parse(); }

} // namespace lumis
