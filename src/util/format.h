// Number formatting and parsing, and the one-line error text, shared by every layer.
#pragma once

#include <string>
#include <vector>

namespace otm {

// Shortest round-trip-ish text: up to 6 significant digits, no trailing zeros ("0.18", "1e-05").
std::string fmt_num(double v);
// Fixed notation with `digits` decimals ("0.9640" for 4)
std::string fmt_fixed(double v, int digits);
// Full precision (17 significant digits) for machine-readable output.
std::string fmt_full(double v);
// Names for an error message: "'A', 'B', 'C'" ("" for none).
std::string quoted_list(const std::vector<std::string>& names);
// A value as an identifier fragment: 0.18 -> "0p18", 2.2 -> "2p2".
std::string fmt_id(double v);
// The text of option `flag` as a number, parsed completely (strtod); throws otm::Error
// "FLAG: 'TEXT' is not a number" otherwise.
double parse_number(const std::string& flag, const std::string& text);
// The same as an integer of magnitude below 1e9; throws otm::Error "FLAG: 'TEXT' is not an integer".
int parse_integer(const std::string& flag, const std::string& text);
// An error message as one line: line breaks and the indentation after them become one space.
std::string one_line(const std::string& message);
// Text read from a file, safe to quote in an error: bytes outside printable ASCII as '?', and at
// most `max` characters (then "...")
std::string printable(const std::string& text, size_t max = 40);

}  // namespace otm
