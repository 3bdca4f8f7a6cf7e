#include "util/format.h"

#include "util/error.h"

#include <cmath>
#include <cstdlib>
#include <cstdio>

namespace otm {

std::string fmt_fixed(double v, int digits)
{
    if (!std::isfinite(v))
        return fmt_num(v);
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", digits, v);
    return buf;
}

std::string fmt_num(double v)
{
    if (std::isnan(v))
        return "nan";
    if (std::isinf(v))
        return v > 0 ? "inf" : "-inf";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

std::string fmt_full(double v)
{
    if (std::isnan(v))
        return "nan";
    if (std::isinf(v))
        return v > 0 ? "inf" : "-inf";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}

std::string fmt_id(double v)
{
    std::string s = fmt_num(v);
    for (char& c : s)
        if (c == '.')
            c = 'p';
        else if (c == '-')
            c = 'm';
        else if (c == '+')
            c = 'P';
    return s;
}

std::string quoted_list(const std::vector<std::string>& names)
{
    std::string s;
    for (const std::string& n : names)
        s += (s.empty() ? "'" : ", '") + n + "'";
    return s;
}

double parse_number(const std::string& flag, const std::string& text)
{
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size())
        throw Error(flag + ": '" + text + "' is not a number");
    return v;
}

int parse_integer(const std::string& flag, const std::string& text)
{
    const double v = parse_number(flag, text);
    if (!(std::fabs(v) < 1e9) || std::floor(v) != v)
        throw Error(flag + ": '" + text + "' is not an integer");
    return int(v);
}

std::string printable(const std::string& text, size_t max)
{
    std::string s;
    for (size_t i = 0; i < text.size() && i < max; ++i) {
        const unsigned char c = static_cast<unsigned char>(text[i]);
        s += c >= 0x20 && c < 0x7f ? char(c) : '?';
    }
    return text.size() > max ? s + "..." : s;
}

std::string one_line(const std::string& message)
{
    std::string s;
    for (char c : message) {
        const bool ws = c == '\n' || c == '\r' || c == '\t' || c == ' ';
        if (ws && (s.empty() || s.back() == ' '))
            continue;
        s += ws ? ' ' : c;
    }
    while (!s.empty() && s.back() == ' ')
        s.pop_back();
    return s;
}

}  // namespace otm
