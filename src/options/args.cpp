#include "options/args.h"

#include "util/format.h"

#include "core/image.h"
#include "operators/registry.h"

#include <OpenImageIO/argparse.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace otm {

OptionTable operator_options()
{
    OptionTable t;
    for (const Operator* op : operators())
        for (const OptionDoc& d : op->options()) {
            // Rows that only document others' options ("--key, --delta") are no options
            if (d.note)
                continue;
            const std::string range = d.range.empty() ? "" : ", " + d.range;
            const std::string def = d.default_value.empty() ? "" : " [" + d.default_value + "]";
            t.push_back({ d.flag, d.metavar, op->name() + ": " + d.help + range + def });
        }
    return t;
}

std::string usage_lines(const OptionTable& table)
{
    std::string u;
    char line[640];
    for (const OptionSpec& o : table) {
        const std::string lhs = o.flag + (o.metavar.empty() ? "" : " " + o.metavar);
        std::snprintf(line, sizeof line, "  %-34s %s\n", lhs.c_str(), o.help.c_str());
        u += line;
    }
    return u;
}

Args::Args(int argc, char** argv, int first, const OptionTable& table, const std::string& command)
{
    auto find = [&](const std::string& f) -> const OptionSpec* {
        for (const OptionSpec& o : table)
            if (o.flag == f)
                return &o;
        return nullptr;
    };
    // ArgParse takes "--flag value" only: split "--flag=value" first
    std::vector<std::string> words = { "ocio-tonemap" };
    for (int i = first; i < argc; ++i) {
        const std::string w = argv[i];
        const size_t eq = w.find('=');
        if (w.rfind("--", 0) == 0 && eq != std::string::npos && find(w.substr(0, eq))) {
            if (find(w.substr(0, eq))->metavar.empty())
                throw UsageError(w.substr(0, eq) + ": takes no value");
            words.push_back(w.substr(0, eq));
            words.push_back(w.substr(eq + 1));
        } else {
            words.push_back(w);
        }
    }
    std::string repeated;  // the first option given twice with different values
    OIIO::ArgParse ap;
    ap.exit_on_error(false).add_help(false);
    ap.arg("positional").hidden().action([this](OIIO::cspan<const char*> a) { positional.emplace_back(a[0]); });
    for (const OptionSpec& o : table) {
        if (o.metavar.empty())
            ap.arg(o.flag.c_str()).help(o.help).action([this, f = o.flag](OIIO::cspan<const char*>) { flags_[f] = true; });
        else
            ap.arg((o.flag + " %s").c_str()).metavar(o.metavar).help(o.help).action(
                [this, f = o.flag, &repeated](OIIO::cspan<const char*> a) {
                    const auto it = values_.find(f);
                    if (it != values_.end() && it->second != a[1] && repeated.empty())
                        repeated = f + ": given twice ('" + printable(it->second) + "', then '" + printable(a[1])
                                   + "'); give it once";
                    values_[f] = a[1];
                });
    }
    std::vector<const char*> cargv;
    for (const std::string& w : words)
        cargv.push_back(w.c_str());
    if (ap.parse_args(int(cargv.size()), cargv.data()) >= 0) {
        if (!repeated.empty())
            throw UsageError(repeated);
        return;
    }
    // ArgParse's messages, in the tool's one-line form naming the option
    const std::string e = ap.geterror();
    const size_t q0 = e.find('"'), q1 = e.find('"', q0 + 1);
    const std::string opt = q0 != std::string::npos && q1 != std::string::npos ? e.substr(q0 + 1, q1 - q0 - 1) : "";
    if (e.rfind("Invalid option", 0) == 0) {
        const size_t dm = e.find("(did you mean ");
        const std::string hint = dm == std::string::npos ? "" : " " + e.substr(dm, e.find(')', dm) - dm + 1);
        throw UsageError(opt + ": unknown option" + (command.empty() ? "" : " of '" + command + "'") + hint
                    + "; see 'ocio-tonemap help'");
    }
    if (e.rfind("Missing parameter", 0) == 0)
        throw UsageError(opt + ": missing value");
    throw UsageError("command line: " + e);
}

std::optional<std::string> Args::str(const std::string& opt) const
{
    auto it = values_.find(opt);
    if (it == values_.end())
        return std::nullopt;
    return it->second;
}

std::optional<double> Args::num(const std::string& opt) const
{
    auto s = str(opt);
    if (!s)
        return std::nullopt;
    return as_usage([&] { return parse_number(opt, *s); });
}

std::optional<int> Args::integer(const std::string& opt) const
{
    auto s = str(opt);
    if (!s)
        return std::nullopt;
    return as_usage([&] { return parse_integer(opt, *s); });
}

}  // namespace otm
