// Strict command-line parsing: every option is declared with its default, numbers must parse
// completely, and errors name the option and its valid range.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace otm {

class Args {
public:
    // `flags` take no value; every other option listed in `valued` takes one. Any other option
    // is an error naming it (and `command`, where given).
    Args(int argc, char** argv, int first, const std::vector<std::string>& valued,
         const std::vector<std::string>& flags, const std::string& command = "");
    std::vector<std::string> positional;
    bool has(const std::string& opt) const { return values_.count(opt) != 0; }
    bool flag(const std::string& opt) const { return flags_.count(opt) != 0; }
    std::optional<std::string> str(const std::string& opt) const;
    std::optional<double> num(const std::string& opt) const;  // throws on non-numbers
    std::optional<int> integer(const std::string& opt) const;

private:
    std::map<std::string, std::string> values_;
    std::map<std::string, bool> flags_;
};

}  // namespace otm
