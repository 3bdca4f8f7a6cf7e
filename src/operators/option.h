// A numeric option written once: its flag, its value's name, its valid range and its help. The
// usage row (OptionDoc: "(0, 1]"), the validation with its exact error text ("--key: 0 is out
// of range; expected 0 < key <= 1, or auto") and the reading from a command line or a host
// (OptionValues) all come from this one definition, so that no range is written twice.
#pragma once

#include "operators/operator.h"

#include <string>

namespace otm {

// A closed or open interval of the real line, with an optional unit (" cd/m^2", " degrees")
struct Range {
    double lo, hi;
    bool lo_open = false, hi_open = false;  // whether the bound itself is excluded
    std::string unit;
    // NaN is never in range
    bool contains(double v) const { return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi); }
    // "(0, 1]" and "0 < key <= 1", with the unit after either
    std::string interval() const;
    std::string inequality(const std::string& name) const;
};

struct NumberOption {
    std::string flag;      // "--phi"
    std::string metavar;   // "P"
    std::string name;      // the value's name in the error text: "phi"
    Range range;
    std::string help;      // one line for the usage text
    std::string or_other;  // other values the option takes besides numbers, for the error: ", or auto"

    // Its usage row, with the default as the operator states it
    OptionDoc doc(const std::string& default_value) const
    {
        return { flag, metavar, default_value, range.interval(), help };
    }
    // Sets `field` where the option is given (numbers parse completely; an int field takes an integer)
    template <class T>
    void read(const OptionValues& v, T& field) const
    {
        v.set(flag, field);
    }
    // Throws otm::Error "FLAG: V is out of range; expected LO < NAME <= HI[, or ...]" unless in range
    void check(double v) const { check_range(range.contains(v), flag, v, range.inequality(name) + or_other); }
};

// The options every operator and the pipeline share (Params' fields; operators/registry.h reads
// and checks them)
extern const NumberOption kGammaOption;        // --gamma, [1, 3]
extern const NumberOption kDeltaOption;        // --delta, (0, 1]
extern const NumberOption kNitsPerUnitOption;  // --nits-per-unit, (0, 1e9] cd/m^2
extern const NumberOption kFovOption;          // --fov, (0, 180) degrees

}  // namespace otm
