// One table of names per enum: each value's name, each name's value, and the list an error
// message gives ("expected srgb, gamma or linear"), all from one list written once beside the
// enum.
#pragma once

#include <initializer_list>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace otm {

template <class E>
class Names {
public:
    // The values with their names, in the order the error text lists them; `aliases` are extra
    // names that parse but are never printed (e.g. "srgb" for the rec709 working space)
    Names(std::initializer_list<std::pair<E, const char*>> names,
          std::initializer_list<std::pair<E, const char*>> aliases = {})
        : names_(names), aliases_(aliases)
    {
    }
    // The value's name ("" for a value without one)
    const char* name(E v) const
    {
        for (const auto& [e, n] : names_)
            if (e == v)
                return n;
        return "";
    }
    std::optional<E> parse(const std::string& s) const
    {
        for (const auto* t : { &names_, &aliases_ })
            for (const auto& [e, n] : *t)
                if (s == n)
                    return e;
        return std::nullopt;
    }
    // "a, b or c"
    std::string list() const
    {
        std::string out;
        for (size_t i = 0; i < names_.size(); ++i)
            out += (i == 0 ? "" : i + 1 == names_.size() ? " or " : ", ") + std::string(names_[i].second);
        return out;
    }

private:
    std::vector<std::pair<E, const char*>> names_, aliases_;
};

}  // namespace otm
