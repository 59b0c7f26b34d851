#include <lumis/core/io/detail/calibration_text.hpp>
#include <lumis/core/io/detail/calibration_scan.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>

namespace lumis {
namespace calibration_scan {

int LineCounter::lineAt(std::size_t offset)
{
    offset = std::min(offset, text_.size());
    for (; counted_to_ < offset; ++counted_to_)
        if (text_[counted_to_] == '\n')
            ++line_;
    for (; counted_to_ > offset; --counted_to_) // back to an element's start: as far as it reaches
        if (text_[counted_to_ - 1] == '\n')
            --line_;
    return line_;
}

void checkDepth(std::size_t depth, int max_depth, int line)
{
    if (depth > static_cast<std::size_t>(max_depth))
        throw CalibrationSyntaxError(line, "it nests more than " + std::to_string(max_depth) + " levels deep", true);
}

namespace {

bool isDigit(char c) { return c >= '0' && c <= '9'; }

std::size_t digitsFrom(std::string_view t, std::size_t i)
{
    while (i < t.size() && isDigit(t[i]))
        ++i;
    return i;
}

} // namespace

bool parseNumber(std::string_view token, int line, CalibrationNode& out)
{
    std::string_view t = token;
    bool negative = false;
    if (!t.empty() && (t[0] == '+' || t[0] == '-')) {
        negative = t[0] == '-';
        t.remove_prefix(1);
    }
    if (t == ".Nan" || t == ".nan" || t == ".NaN" || t == ".NAN") {
        if (token.size() != t.size())
            return false; // a signed NaN is no OpenCV number
        out = CalibrationNode::real(std::numeric_limits<double>::quiet_NaN(), line);
        return true;
    }
    if (t == ".Inf" || t == ".inf" || t == ".INF") {
        const double inf = std::numeric_limits<double>::infinity();
        out = CalibrationNode::real(negative ? -inf : inf, line);
        return true;
    }
    // digits [. digits] [e [sign] digits], or . digits [exponent]; at least one mantissa digit.
    const std::size_t int_end = digitsFrom(t, 0);
    std::size_t i = int_end;
    bool fraction = false;
    if (i < t.size() && t[i] == '.') {
        fraction = true;
        i = digitsFrom(t, i + 1);
    }
    if (i == 0 || (int_end == 0 && i == 1))
        return false; // no digit before or after the point
    bool exponent = false, exponent_negative = false;
    if (i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
        std::size_t e = i + 1;
        if (e < t.size() && (t[e] == '+' || t[e] == '-'))
            exponent_negative = t[e++] == '-';
        const std::size_t e_end = digitsFrom(t, e);
        if (e_end == e)
            return false;
        exponent = true;
        i = e_end;
    }
    if (i != t.size())
        return false;
    if (!fraction && !exponent) {
        std::int64_t v = 0;
        const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
        if (ec == std::errc() && ptr == t.data() + t.size()) {
            out = CalibrationNode::integer(negative ? -v : v, line);
            return true;
        }
        // Past 64 bits: read it as a real, as OpenCV would.
    }
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (ec == std::errc::result_out_of_range) // past DBL_MAX (the readers refuse infinity), or below DBL_MIN
        v = exponent_negative ? 0.0 : std::numeric_limits<double>::infinity();
    else if (ec != std::errc() || ptr != t.data() + t.size())
        return false;
    out = CalibrationNode::real(negative ? -v : v, line);
    return true;
}

CalibrationNode plainScalar(std::string_view token, int line)
{
    CalibrationNode number;
    if (parseNumber(token, line, number))
        return number;
    return CalibrationNode::string(std::string(token), line);
}

std::string quote(std::string_view text)
{
    static constexpr char kHex[] = "0123456789abcdef";
    std::string out = "'";
    const std::size_t shown = std::min<std::size_t>(text.size(), 40);
    for (std::size_t i = 0; i < shown; ++i) {
        const auto c = static_cast<unsigned char>(text[i]);
        if (c >= 0x20 && c < 0x7f) {
            out += static_cast<char>(c);
        } else {
            out += "\\x";
            out += kHex[c >> 4];
            out += kHex[c & 15];
        }
    }
    if (shown < text.size())
        out += "...";
    return out + "'";
}

bool appendUtf8(std::string& out, std::uint32_t cp)
{
    if (cp == 0 || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF))
        return false;
    if (cp < 0x80) {
        out += static_cast<char>(cp);
    } else if (cp < 0x800) {
        out += static_cast<char>(0xC0 | (cp >> 6));
        out += static_cast<char>(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
        out += static_cast<char>(0xE0 | (cp >> 12));
        out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
        out += static_cast<char>(0x80 | (cp & 0x3F));
    } else {
        out += static_cast<char>(0xF0 | (cp >> 18));
        out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
        out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
        out += static_cast<char>(0x80 | (cp & 0x3F));
    }
    return true;
}

long hexValue(std::string_view digits)
{
    if (digits.empty() || digits.size() > 6)
        return -1;
    long v = 0;
    for (const char c : digits) {
        int d = -1;
        if (c >= '0' && c <= '9')
            d = c - '0';
        else if (c >= 'a' && c <= 'f')
            d = c - 'a' + 10;
        else if (c >= 'A' && c <= 'F')
            d = c - 'A' + 10;
        if (d < 0)
            return -1;
        v = v * 16 + d;
    }
    return v;
}

std::size_t findControlCharacter(std::string_view text)
{
    for (std::size_t i = 0; i < text.size(); ++i) {
        const auto c = static_cast<unsigned char>(text[i]);
        if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7f)
            return i;
    }
    return std::string_view::npos;
}

} // namespace calibration_scan

CalibrationFormat detectCalibrationFormat(std::string_view text)
{
    const std::size_t first = text.find_first_not_of(" \t\r\n");
    if (first != std::string_view::npos && text[first] == '<')
        return CalibrationFormat::Xml;
    if (first != std::string_view::npos && text[first] == '{')
        return CalibrationFormat::Json;
    return CalibrationFormat::Yaml;
}

std::string_view calibrationFormatName(CalibrationFormat format)
{
    switch (format) {
    case CalibrationFormat::Xml:
        return "XML";
    case CalibrationFormat::Json:
        return "JSON";
    case CalibrationFormat::Yaml:
        break;
    }
    return "YAML";
}

CalibrationNode parseCalibrationText(std::string_view text, int max_depth)
{
    if (text.starts_with("\xEF\xBB\xBF")) // a UTF-8 byte-order mark, as editors on Windows write
        text.remove_prefix(3);
    // Text formats hold no control characters but tab and line ends; one is binary or corrupt.
    if (const std::size_t at = calibration_scan::findControlCharacter(text); at != std::string_view::npos) {
        calibration_scan::LineCounter lines(text);
        calibration_scan::fail(lines.lineAt(at), "a control character (byte " +
                                                     std::to_string(static_cast<unsigned char>(text[at])) +
                                                     "): not a text file");
    }
    switch (detectCalibrationFormat(text)) {
    case CalibrationFormat::Xml:
        return parseCalibrationXml(text, max_depth);
    case CalibrationFormat::Json:
        return parseCalibrationJson(text, max_depth);
    case CalibrationFormat::Yaml:
        break;
    }
    return parseCalibrationYaml(text, max_depth);
}

} // namespace lumis
