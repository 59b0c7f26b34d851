// The block structure of calibration YAML: lines, indentation, "key: value", "- " entries. One
// pass over the lines with a stack of the open blocks; no recursion, so no input can exhaust the
// stack, and every line either advances or is an error, so no input can make it loop.
#include <lumis/core/io/detail/calibration_text.hpp>
#include <lumis/core/io/detail/calibration_yaml_scalar.hpp>

#include <optional>
#include <utility>
#include <vector>

namespace lumis {
namespace {

using calibration_scan::quote;
using calibration_yaml::YamlText;

constexpr const char* kNotKeyOrEntry = "neither 'key: value' nor a '- ' entry (calibration files keep to the YAML "
                                       "OpenCV writes: no plain scalars spread over lines)";

class YamlBlockParser {
public:
    YamlBlockParser(std::string_view text, int max_depth) : y_(text, max_depth) {}
    CalibrationNode parse();

private:
    struct Block {
        CalibrationNode* node;
        std::size_t indent;
        bool compact; // a sequence at its key's column ("key:\n- a"): a key at that column ends it
    };
    // A "key:" or "-" with nothing after it: its value is the block on the lines below.
    struct Pending {
        CalibrationNode* slot;
        long indent; // the column of the key or the '-' (-1 for the document itself)
        bool key;
        bool tagged; // !!opencv-matrix: the block must be a map
        std::size_t at;
        std::string name;
    };
    struct Key {
        std::string text;
        std::size_t after_colon;
    };

    YamlText y_;
    CalibrationNode root_;
    std::vector<Block> blocks_;
    std::optional<Pending> pending_;
    bool root_is_scalar_ = false;
    std::size_t line_start_ = 0;

    void directive(std::size_t start, std::size_t end);
    std::size_t contentLine(std::size_t p, std::size_t end, std::size_t next);
    std::size_t entries(std::size_t p, std::size_t end, std::size_t next);
    std::size_t value(const Pending& context, std::size_t p, std::size_t end, std::size_t next);
    bool isEntry(std::size_t p, std::size_t end) const { return p < end && y_.text[p] == '-' && (p + 1 >= end || y_.blankAt(p + 1)); }
    std::optional<Key> readKey(std::size_t p, std::size_t end);
    void openBlock(CalibrationNode* slot, bool sequence, std::size_t column, bool compact, int line);
};

CalibrationNode YamlBlockParser::parse()
{
    for (std::size_t cr = y_.text.find('\r'); cr != std::string_view::npos; cr = y_.text.find('\r', cr + 1))
        if (y_.at(cr + 1) != '\n')
            y_.fail(cr, "a carriage return inside a line (line ends are LF or CR LF)");
    bool directive_allowed = true, marker_seen = false, content_seen = false, ended = false;
    pending_ = Pending{&root_, -1, false, false, 0, "the document"};
    std::size_t pos = 0;
    while (pos < y_.text.size()) {
        const std::size_t end = y_.lineEnd(pos);
        const std::size_t newline = y_.text.find('\n', pos);
        const std::size_t next = newline == std::string_view::npos ? y_.text.size() : newline + 1;
        line_start_ = pos;
        std::size_t p = pos;
        while (p < end && y_.text[p] == ' ')
            ++p;
        if (y_.restIsBlank(p, end)) { // blank, or only a comment
            pos = next;
            continue;
        }
        if (y_.text[p] == '\t')
            y_.fail(p, "a tab in the indentation (YAML indents with spaces)");
        if (p == pos && y_.text[p] == '%') {
            if (!directive_allowed)
                y_.fail(p, "a '%' directive after the document's start (only a %YAML directive on the first line is read)");
            directive(p, end);
            directive_allowed = false;
            pos = next;
            continue;
        }
        directive_allowed = false;
        const std::string_view marker = y_.text.substr(p, 3);
        if (p == pos && (marker == "---" || marker == "...")) {
            if ((p + 3 < end && !y_.blankAt(p + 3)) || !y_.restIsBlank(p + 3, end))
            {
                std::string reason = "'"; // (appended: GCC 12 warns falsely on "…" + std::string here)
                reason += marker;
                reason += "' must stand alone on its line (one document per file)";
                y_.fail(p, reason);
            }
            if (ended || (marker == "---" && (marker_seen || content_seen)))
                y_.fail(p, "a second YAML document (one document per file)");
            marker_seen = true;
            ended = marker == "...";
            pos = next;
            continue;
        }
        if (ended)
            y_.fail(p, "content after the document's end '...' (one document per file)");
        content_seen = true;
        pos = contentLine(p, end, next);
    }
    if (pending_ && pending_->slot != &root_)
        y_.fail(pending_->at, pending_->name + " has no value");
    return std::move(root_);
}

void YamlBlockParser::directive(std::size_t start, std::size_t end)
{
    std::string_view d = y_.text.substr(start, end - start);
    if (const std::size_t hash = d.find(" #"); hash != std::string_view::npos)
        d = d.substr(0, hash);
    while (!d.empty() && (d.back() == ' ' || d.back() == '\t'))
        d.remove_suffix(1);
    // "%YAML:1.0" (OpenCV) or "%YAML 1.2"; a version of digits, a point and digits.
    bool ok = d.starts_with("%YAML") && d.size() > 6 && (d[5] == ':' || d[5] == ' ');
    std::string_view version = ok ? d.substr(6) : std::string_view();
    while (!version.empty() && version.front() == ' ')
        version.remove_prefix(1);
    const std::size_t point = version.find('.');
    ok = ok && point != std::string_view::npos && point > 0 && point + 1 < version.size() &&
         version.find_first_not_of("0123456789.") == std::string_view::npos && version.find('.', point + 1) == std::string_view::npos;
    if (!ok)
        y_.fail(start, "the directive " + quote(d) + " is not read (only '%YAML:1.0' or '%YAML 1.x')");
}

void YamlBlockParser::openBlock(CalibrationNode* slot, bool sequence, std::size_t column, bool compact, int line)
{
    CalibrationNode fresh = sequence ? CalibrationNode::sequence(line) : CalibrationNode::map(line);
    fresh.setTag(slot->tag());
    *slot = std::move(fresh);
    blocks_.push_back({slot, column, compact});
    calibration_scan::checkDepth(blocks_.size(), y_.max_depth, line);
}

std::size_t YamlBlockParser::contentLine(std::size_t p, std::size_t end, std::size_t next)
{
    const std::size_t column = p - line_start_;
    if (pending_) {
        const Pending pending = *pending_;
        const bool entry = isEntry(p, end);
        const bool key = !entry && readKey(p, end).has_value();
        const bool deeper = static_cast<long>(column) > pending.indent;
        if ((deeper && (entry || key)) || (pending.key && static_cast<long>(column) == pending.indent && entry)) {
            if (pending.tagged && entry)
                y_.fail(p, "!!opencv-matrix must tag a map (rows, cols, dt, data), not a sequence");
            if (pending.tagged)
                pending.slot->setTag("opencv-matrix");
            pending_.reset();
            // The block's line is its key's (or its '-' entry's), where a reader's message points.
            const int line = y_.lineAt(pending.slot == &root_ ? p : pending.at);
            openBlock(pending.slot, entry, column, static_cast<long>(column) == pending.indent, line);
            return entries(p, end, next);
        }
        if (deeper && (pending.slot == &root_ || y_.text[p] == '[' || y_.text[p] == '{')) {
            // The document's one value (a scalar or flow collection), or a flow collection on the
            // line after its key.
            pending_.reset();
            root_is_scalar_ = pending.slot == &root_;
            const std::size_t after = value(pending, p, end, next);
            if (pending.tagged && !pending.slot->isMap())
                y_.fail(p, "!!opencv-matrix must tag a map (rows, cols, dt, data)");
            if (pending.tagged)
                pending.slot->setTag("opencv-matrix");
            return after;
        }
        if (deeper)
            y_.fail(p, kNotKeyOrEntry);
        y_.fail(pending.at, pending.name + " has no value (the line after it is not indented deeper)");
    }
    if (root_is_scalar_)
        y_.fail(p, "more after the document's single value (a plain scalar over several lines?)");
    bool closed = false;
    while (!blocks_.empty() && blocks_.back().indent > column) {
        blocks_.pop_back();
        closed = true;
    }
    if (blocks_.empty() || blocks_.back().indent != column) {
        if (closed || blocks_.empty())
            y_.fail(p, "indented " + std::to_string(column) + " spaces, which matches no enclosing block level");
        y_.fail(p, "indented " + std::to_string(column) + " spaces, deeper than the line before it, where nothing opens a block (a plain scalar over several lines?)");
    }
    if (blocks_.back().compact && !isEntry(p, end))
        blocks_.pop_back(); // back to the map whose key the sequence belongs to, at the same column
    return entries(p, end, next);
}

std::size_t YamlBlockParser::entries(std::size_t p, std::size_t end, std::size_t next)
{
    while (true) {
        const Block block = blocks_.back();
        if (block.node->isSeq()) {
            if (!isEntry(p, end))
                y_.fail(p, std::string(kNotKeyOrEntry) + "; a sequence's lines start with '- '");
            const std::size_t q = y_.skipBlanks(p + 1, end);
            CalibrationNode& item = block.node->append(CalibrationNode());
            const Pending context{&item, static_cast<long>(block.indent), false, false, p, "the '- ' entry"};
            if (y_.restIsBlank(q, end)) {
                pending_ = context;
                return next;
            }
            const bool entry = isEntry(q, end);
            if (entry || readKey(q, end)) {
                if (y_.text.substr(p + 1, q - p - 1).find('\t') != std::string_view::npos)
                    y_.fail(p, "a tab between '-' and a nested block (indent with spaces)");
                openBlock(&item, entry, q - line_start_, false, y_.lineAt(q));
                p = q;
                continue;
            }
            return value(context, q, end, next);
        }
        if (isEntry(p, end))
            y_.fail(p, "a '- ' entry among a map's keys");
        std::optional<Key> key = readKey(p, end);
        if (!key)
            y_.fail(p, kNotKeyOrEntry);
        CalibrationNode* slot = block.node->insert(key->text, CalibrationNode());
        if (slot == nullptr)
            y_.fail(p, "the key " + quote(key->text) + " appears twice in one map");
        const Pending context{slot, static_cast<long>(block.indent), true, false, p, "the key " + quote(key->text)};
        const std::size_t q = y_.skipBlanks(key->after_colon, end);
        if (y_.restIsBlank(q, end)) {
            pending_ = context;
            return next;
        }
        if (isEntry(q, end))
            y_.fail(q, "a '- ' entry on its key's line (start the sequence on the next line)");
        if (readKey(q, end))
            y_.fail(q, "a 'key: value' on another key's line (a nested map goes on the next lines, indented)");
        return value(context, q, end, next);
    }
}

std::size_t YamlBlockParser::value(const Pending& context, std::size_t p, std::size_t end, std::size_t next)
{
    CalibrationNode* slot = context.slot;
    bool tagged = false;
    if (y_.text[p] == '!') {
        calibration_yaml::readTag(y_, p, end);
        p = y_.skipBlanks(p, end);
        if (y_.restIsBlank(p, end)) { // the tagged map follows on the next lines
            pending_ = context;
            pending_->tagged = true;
            return next;
        }
        if (y_.text[p] != '{')
            y_.fail(p, "!!opencv-matrix must tag a map (rows, cols, dt, data)");
        tagged = true;
    }
    const int line = y_.lineAt(p);
    if (y_.text[p] == '[' || y_.text[p] == '{') {
        std::size_t q = p;
        *slot = calibration_yaml::flowCollection(y_, q, blocks_.size());
        if (tagged)
            slot->setTag("opencv-matrix");
        const std::size_t close_end = y_.lineEnd(q);
        if (!y_.restIsBlank(q, close_end))
            y_.fail(q, "more after the closing bracket on its line");
        const std::size_t newline = y_.text.find('\n', q);
        return newline == std::string_view::npos ? y_.text.size() : newline + 1;
    }
    if (y_.text[p] == '"' || y_.text[p] == '\'') {
        std::string text = calibration_yaml::quotedScalar(y_, p, end);
        if (!y_.restIsBlank(p, end))
            y_.fail(p, "more after a quoted string on its line");
        *slot = CalibrationNode::string(std::move(text), line);
        return next;
    }
    if (const std::string_view why = calibration_yaml::reasonNoPlainStart(y_.text[p], y_.at(p + 1)); !why.empty())
        y_.fail(p, std::string(why));
    std::size_t stop = p;
    while (stop < end && !(y_.text[stop] == '#' && y_.blankAt(stop - 1)))
        ++stop;
    while (stop > p && y_.blankAt(stop - 1))
        --stop;
    *slot = calibration_scan::plainScalar(y_.text.substr(p, stop - p), line);
    return next;
}

std::optional<YamlBlockParser::Key> YamlBlockParser::readKey(std::size_t p, std::size_t end)
{
    const char c = y_.at(p);
    if (c == '"' || c == '\'') {
        std::size_t q = p;
        std::string text = calibration_yaml::quotedScalar(y_, q, end);
        q = y_.skipBlanks(q, end);
        if (y_.at(q) == ':' && (q + 1 >= end || y_.blankAt(q + 1)))
            return Key{std::move(text), q + 1};
        return std::nullopt;
    }
    if (c == '[' || c == '{' || c == '!' || !calibration_yaml::reasonNoPlainStart(c, y_.at(p + 1)).empty())
        return std::nullopt;
    for (std::size_t i = p; i < end; ++i) {
        if (y_.text[i] == '#' && i > p && y_.blankAt(i - 1))
            return std::nullopt;
        if (y_.text[i] == ':' && (i + 1 >= end || y_.blankAt(i + 1))) {
            std::size_t key_end = i;
            while (key_end > p && y_.blankAt(key_end - 1))
                --key_end;
            if (key_end == p)
                return std::nullopt;
            return Key{std::string(y_.text.substr(p, key_end - p)), i + 1};
        }
    }
    return std::nullopt;
}

} // namespace

CalibrationNode parseCalibrationYaml(std::string_view text, int max_depth)
{
    return YamlBlockParser(text, max_depth).parse();
}

} // namespace lumis
