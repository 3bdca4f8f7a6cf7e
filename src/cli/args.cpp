#include "cli/args.h"

#include "ocio_tonemap/image.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace otm {

Args::Args(int argc, char** argv, int first, const std::vector<std::string>& valued,
           const std::vector<std::string>& flags, const std::string& command)
{
    auto in = [](const std::vector<std::string>& v, const std::string& s) {
        return std::find(v.begin(), v.end(), s) != v.end();
    };
    for (int i = first; i < argc; ++i) {
        std::string a = argv[i];
        if (a.size() > 1 && a[0] == '-' && !(a.size() > 1 && (std::isdigit((unsigned char)a[1]) || a[1] == '.'))) {
            std::string value;
            bool has_value = false;
            const size_t eq = a.find('=');
            if (a.rfind("--", 0) == 0 && eq != std::string::npos) {
                value = a.substr(eq + 1);
                a = a.substr(0, eq);
                has_value = true;
            }
            if (in(flags, a)) {
                if (has_value)
                    throw Error(a + ": takes no value");
                flags_[a] = true;
            } else if (in(valued, a)) {
                if (!has_value) {
                    if (i + 1 >= argc)
                        throw Error(a + ": missing value");
                    value = argv[++i];
                }
                values_[a] = value;
            } else {
                throw Error(a + ": unknown option" + (command.empty() ? "" : " of '" + command + "'")
                            + "; see 'ocio-tonemap help'");
            }
        } else {
            positional.push_back(a);
        }
    }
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
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(s->c_str(), &end);
    if (s->empty() || end != s->c_str() + s->size())
        throw Error(opt + ": '" + *s + "' is not a number");
    return v;
}

std::optional<int> Args::integer(const std::string& opt) const
{
    auto v = num(opt);
    if (!v)
        return std::nullopt;
    if (!(std::fabs(*v) < 1e9) || std::floor(*v) != *v)
        throw Error(opt + ": '" + *str(opt) + "' is not an integer");
    return int(*v);
}

}  // namespace otm
