// OpenCV's XML calibration format: <opencv_storage> holding elements whose text is a scalar or a
// whitespace-separated list, or whose children are named elements (a map) or <_> items (a
// sequence). One loop over the tags with a stack of open elements; no recursion.
#include <lumis/core/io/detail/calibration_scan.hpp>
#include <lumis/core/io/detail/calibration_text.hpp>

#include <utility>
#include <vector>

namespace lumis {
namespace {

using calibration_scan::quote;

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
bool isNameStart(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_' || c == ':'; }
bool isNameChar(char c) { return isNameStart(c) || (c >= '0' && c <= '9') || c == '-' || c == '.'; }

class XmlParser {
public:
    XmlParser(std::string_view text, int max_depth) : t_(text), lines_(text), max_depth_(max_depth) {}
    CalibrationNode parse();

private:
    struct Element {
        std::string name;
        std::size_t at; // the '<' of its start tag
        std::string tag;
        CalibrationNode node; // the map or sequence of its children, once it has one
        int line = 0;
        std::string text; // not yet read into items
        int text_line = 0;
        bool has_children = false;
    };

    std::string_view t_;
    calibration_scan::LineCounter lines_;
    int max_depth_;
    std::size_t pos_ = 0;
    std::vector<Element> open_;
    CalibrationNode root_;
    bool root_seen_ = false;

    [[noreturn]] void fail(std::size_t at, const std::string& reason) { calibration_scan::fail(lines_.lineAt(at), reason); }
    char at(std::size_t i) const { return i < t_.size() ? t_[i] : '\0'; }
    std::size_t skipSpace(std::size_t i) const
    {
        while (i < t_.size() && isSpace(t_[i]))
            ++i;
        return i;
    }
    std::string readName(std::size_t& i);
    std::string decode(std::string_view raw, int line);
    void prolog();
    void startTag();
    void endTag();
    void close();
    // Reads the text of `e` into `items`: "…" quotes a string with blanks, as OpenCV writes it.
    void readText(Element& e, CalibrationNode& items);
};

CalibrationNode XmlParser::parse()
{
    pos_ = skipSpace(0);
    if (t_.substr(pos_).starts_with("<?xml") && isSpace(at(pos_ + 5)))
        prolog();
    while (pos_ < t_.size()) {
        if (t_[pos_] != '<') {
            std::size_t lt = t_.find('<', pos_);
            if (lt == std::string_view::npos)
                lt = t_.size();
            const std::string_view text = t_.substr(pos_, lt - pos_);
            const bool blank = skipSpace(pos_) >= lt;
            if (open_.empty() && !blank)
                fail(skipSpace(pos_), "text outside the <opencv_storage> element: " + quote(text.substr(skipSpace(pos_) - pos_)));
            if (!open_.empty() && !blank) {
                Element& e = open_.back();
                if (e.node.isMap())
                    fail(skipSpace(pos_), "text mixed with child elements in <" + e.name + ">");
                if (e.text.empty())
                    e.text_line = lines_.lineAt(skipSpace(pos_));
                e.text.append(text);
            } else if (!open_.empty()) {
                open_.back().text += ' ';
            }
            pos_ = lt;
            continue;
        }
        const std::string_view rest = t_.substr(pos_);
        if (rest.starts_with("<!--")) {
            const std::size_t end = t_.find("-->", pos_ + 4);
            if (end == std::string_view::npos)
                fail(pos_, "a comment '<!--' that never ends with '-->'");
            if (!open_.empty())
                open_.back().text += ' '; // a comment separates list items
            pos_ = end + 3;
        } else if (rest.starts_with("<?")) {
            fail(pos_, "a '<?' processing instruction (only the '<?xml …?>' prolog at the start is read)");
        } else if (rest.starts_with("<!")) {
            fail(pos_, "'<!' declarations (DOCTYPE, CDATA) are not read");
        } else if (rest.starts_with("</")) {
            endTag();
        } else {
            startTag();
        }
    }
    if (!open_.empty())
        fail(pos_, "the file ends inside <" + open_.back().name + "> (opened on line " +
                       std::to_string(lines_.lineAt(open_.back().at)) + ")");
    if (!root_seen_)
        fail(pos_, "no <opencv_storage> element");
    return std::move(root_);
}

std::string XmlParser::readName(std::size_t& i)
{
    const std::size_t start = i;
    if (!isNameStart(at(i)))
        return "";
    while (isNameChar(at(i)))
        ++i;
    return std::string(t_.substr(start, i - start));
}

void XmlParser::prolog()
{
    std::size_t i = pos_ + 5;
    while (true) {
        i = skipSpace(i);
        if (t_.substr(i).starts_with("?>"))
            break;
        const std::size_t name_at = i;
        const std::string name = readName(i);
        if (name.empty())
            fail(i, "the '<?xml' prolog must be attributes then '?>'");
        if (name != "version" && name != "encoding" && name != "standalone")
            fail(name_at, "the prolog attribute " + quote(name) + " is not read (version, encoding, standalone)");
        i = skipSpace(i);
        if (at(i) != '=')
            fail(i, "the prolog attribute '" + name + "' needs '=' and a quoted value");
        i = skipSpace(i + 1);
        const char q = at(i);
        if (q != '"' && q != '\'')
            fail(i, "the value of the prolog attribute '" + name + "' must be in quotes");
        const std::size_t end = t_.find(q, i + 1);
        if (end == std::string_view::npos || t_.substr(i + 1, end - i - 1).find_first_of("<>\n") != std::string_view::npos)
            fail(i, "the value of the prolog attribute '" + name + "' does not end on its line");
        i = end + 1;
        if (!isSpace(at(i)) && !t_.substr(i).starts_with("?>"))
            fail(i, "the prolog's attributes must be separated by blanks");
    }
    pos_ = i + 2;
}

void XmlParser::startTag()
{
    const std::size_t start = pos_;
    std::size_t i = pos_ + 1;
    Element e;
    e.at = start;
    e.name = readName(i);
    if (e.name.empty())
        fail(start, "'<' must start a tag: " + quote(t_.substr(start, 12)));
    while (true) {
        const std::size_t before = i;
        i = skipSpace(i);
        if (at(i) == '>' || t_.substr(i).starts_with("/>"))
            break;
        if (i >= t_.size())
            fail(start, "the tag <" + e.name + " never ends with '>'");
        if (i == before)
            fail(i, "the attributes of <" + e.name + "> must be separated by blanks");
        const std::size_t name_at = i;
        const std::string name = readName(i);
        if (name.empty())
            fail(i, "the tag <" + e.name + "> holds " + quote(t_.substr(i, 12)) + ", not an attribute");
        i = skipSpace(i);
        if (at(i) != '=')
            fail(i, "the attribute '" + name + "' of <" + e.name + "> needs '=' and a quoted value");
        i = skipSpace(i + 1);
        const char q = at(i);
        if (q != '"' && q != '\'')
            fail(i, "the value of the attribute '" + name + "' of <" + e.name + "> must be in quotes");
        const std::size_t end = t_.find(q, i + 1);
        if (end == std::string_view::npos || t_.substr(i + 1, end - i - 1).find('<') != std::string_view::npos)
            fail(i, "the value of the attribute '" + name + "' of <" + e.name + "> never ends");
        if (name != "type_id")
            fail(name_at, "the attribute " + quote(name) + " of <" + e.name + "> is not read (only type_id)");
        if (!e.tag.empty())
            fail(name_at, "<" + e.name + "> has type_id twice");
        e.tag = decode(t_.substr(i + 1, end - i - 1), lines_.lineAt(i));
        if (e.tag != "opencv-matrix")
            fail(i, "type_id " + quote(e.tag) + " is not read (calibration files use only opencv-matrix)");
        i = end + 1;
    }
    const bool empty_element = at(i) == '/';
    pos_ = i + (empty_element ? 2 : 1);
    if (open_.empty()) {
        if (root_seen_)
            fail(start, "a second top-level element <" + e.name + "> after </opencv_storage>");
        if (e.name != "opencv_storage")
            fail(start, "the top-level element is <" + e.name + ">, not <opencv_storage>");
        root_seen_ = true;
    } else {
        // Text before an <_> item is items of the same sequence (OpenCV writes [1, [2]] so);
        // text among named elements is an error.
        Element& parent = open_.back();
        const bool text = parent.text.find_first_not_of(" \t\r\n") != std::string::npos;
        if (text && e.name != "_")
            fail(start, "child elements mixed with text in <" + parent.name + ">");
        if (text)
            readText(parent, parent.node.isNone() ? parent.node = CalibrationNode::sequence(parent.line) : parent.node);
        parent.has_children = true;
    }
    e.line = lines_.lineAt(start);
    open_.push_back(std::move(e));
    calibration_scan::checkDepth(open_.size(), max_depth_, lines_.lineAt(start));
    if (empty_element)
        close();
}

void XmlParser::endTag()
{
    const std::size_t start = pos_;
    std::size_t i = pos_ + 2;
    const std::string name = readName(i);
    i = skipSpace(i);
    if (name.empty() || at(i) != '>')
        fail(start, "a malformed closing tag " + quote(t_.substr(start, 12)));
    if (open_.empty())
        fail(start, "</" + name + "> closes nothing");
    if (name != open_.back().name)
        fail(start, "</" + name + "> where </" + open_.back().name + "> (opened on line " +
                        std::to_string(lines_.lineAt(open_.back().at)) + ") was expected");
    pos_ = i + 1;
    close();
}

// The element on top of the stack is complete: its value goes to its parent (or is the root).
void XmlParser::close()
{
    Element e = std::move(open_.back());
    open_.pop_back();
    CalibrationNode value;
    std::size_t text_items = 0;
    if (e.has_children) {
        if (e.text.find_first_not_of(" \t\r\n") != std::string::npos)
            readText(e, e.node); // text after the last <_> item
        value = std::move(e.node);
        if (!e.tag.empty() && !value.isMap())
            fail(e.at, "type_id on <" + e.name + ">, which is not a map of elements");
        value.setTag(e.tag);
    } else {
        if (!e.tag.empty())
            fail(e.at, "type_id on <" + e.name + ">, which has no child elements");
        // Nothing is an empty sequence (what OpenCV writes for one), one item a scalar, more a list.
        CalibrationNode items = CalibrationNode::sequence(e.line);
        readText(e, items);
        text_items = items.size();
        value = items.size() == 1 ? CalibrationNode(items[std::size_t{0}]) : std::move(items);
    }
    if (open_.empty()) { // <opencv_storage> itself; an empty one holds nothing
        root_ = e.has_children ? std::move(value) : CalibrationNode();
        if (text_items > 0)
            fail(e.at, "<opencv_storage> holds text, not elements");
        return;
    }
    Element& parent = open_.back();
    const bool item = e.name == "_";
    if (parent.node.isNone())
        parent.node = item ? CalibrationNode::sequence(parent.line) : CalibrationNode::map(parent.line);
    if (item != parent.node.isSeq())
        fail(e.at, "<" + parent.name + "> mixes <_> items with named elements");
    if (item)
        parent.node.append(std::move(value));
    else if (parent.node.insert(e.name, std::move(value)) == nullptr)
        fail(e.at, "<" + parent.name + "> holds <" + e.name + "> twice");
}

void XmlParser::readText(Element& e, CalibrationNode& items)
{
    const std::string t = std::move(e.text);
    e.text.clear();
    const int line = e.text_line > 0 ? e.text_line : e.line;
    const auto failText = [&](const std::string& reason) { calibration_scan::fail(line, reason); };
    std::size_t i = 0;
    while (true) {
        while (i < t.size() && isSpace(t[i]))
            ++i;
        if (i >= t.size())
            break;
        if (t[i] == '"') {
            const std::size_t end = t.find('"', i + 1);
            if (end == std::string::npos)
                failText("a '\"' string in <" + e.name + "> that never ends");
            if (end + 1 < t.size() && !isSpace(t[end + 1]))
                failText("a '\"' string in <" + e.name + "> runs into the next item");
            items.append(CalibrationNode::string(decode(std::string_view(t).substr(i + 1, end - i - 1), line), line));
            i = end + 1;
            continue;
        }
        std::size_t end = i;
        while (end < t.size() && !isSpace(t[end]))
            ++end;
        items.append(calibration_scan::plainScalar(decode(std::string_view(t).substr(i, end - i), line), line));
        i = end;
    }
    e.text_line = 0;
}

std::string XmlParser::decode(std::string_view raw, int line)
{
    std::string out;
    for (std::size_t i = 0; i < raw.size(); ++i) {
        if (raw[i] != '&') {
            out += raw[i];
            continue;
        }
        const std::size_t semi = raw.find(';', i);
        if (semi == std::string_view::npos || semi - i > 10)
            calibration_scan::fail(line, "a '&' that starts no entity (write &amp;)");
        const std::string_view name = raw.substr(i + 1, semi - i - 1);
        if (name == "lt")
            out += '<';
        else if (name == "gt")
            out += '>';
        else if (name == "amp")
            out += '&';
        else if (name == "quot")
            out += '"';
        else if (name == "apos")
            out += '\'';
        else if (name.starts_with('#')) {
            long cp = -1;
            if (name.size() > 1 && (name[1] == 'x' || name[1] == 'X'))
                cp = calibration_scan::hexValue(name.substr(2));
            else if (name.size() > 1 && name.size() <= 8 && name.find_first_not_of("0123456789", 1) == std::string_view::npos)
                cp = std::stol(std::string(name.substr(1)));
            if (cp < 0 || !calibration_scan::appendUtf8(out, static_cast<std::uint32_t>(cp)))
                calibration_scan::fail(line, "the character reference " + quote(raw.substr(i, semi - i + 1)) + " is not a valid character");
        } else {
            calibration_scan::fail(line, "the entity " + quote(raw.substr(i, semi - i + 1)) + " is not read (&lt; &gt; &amp; &quot; &apos; &#N;)");
        }
        i = semi;
    }
    return out;
}

} // namespace

CalibrationNode parseCalibrationXml(std::string_view text, int max_depth) { return XmlParser(text, max_depth).parse(); }

} // namespace lumis
