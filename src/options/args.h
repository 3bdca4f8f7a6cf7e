// Command-line options: one table per command, from which OIIO's ArgParse parses, the usage
// text is printed and errors are worded. Numbers must parse completely, and errors name the
// option (and its valid range, from the operators' validation).
#pragma once

#include "core/image.h"

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace otm {

// A command line the tool cannot run (unknown option, missing value, bad range): exit status 2.
// Runtime failures (files, data) are plain otm::Error: exit status 1.
struct UsageError : Error {
    using Error::Error;
};

// Runs f; an otm::Error it throws becomes a UsageError (option validation by the library)
template <class F>
auto as_usage(F&& f) -> decltype(f())
{
    try {
        return f();
    } catch (const UsageError&) {
        throw;
    } catch (const Error& e) {
        throw UsageError(e.what());
    }
}

struct OptionSpec {
    std::string flag;     // "--key"
    std::string metavar;  // "A|auto"; empty: a flag without a value
    std::string help;     // one line, with the default in brackets
};
using OptionTable = std::vector<OptionSpec>;

// The options of every operator in the registry (Operator::options), as a table.
OptionTable operator_options();
// A table as usage lines: "  --flag METAVAR               help".
std::string usage_lines(const OptionTable& table);

class Args {
public:
    // Parses argv[first..] against `table` (OIIO ArgParse). Throws otm::Error naming the option:
    // "X: unknown option[ of 'COMMAND'][ (did you mean Y?)]; see 'ocio-tonemap help'",
    // "X: missing value", "X: takes no value", "X: given twice ('A', then 'B'); give it once" (an
    // option repeated with another value: which one was meant?). `--flag=value` is accepted for
    // valued options.
    Args(int argc, char** argv, int first, const OptionTable& table, const std::string& command = "");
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
