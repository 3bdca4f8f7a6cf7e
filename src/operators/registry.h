// The operator registry: every operator once, in a fixed order (operators/registry.cpp), and
// the functions that loop over it. Nothing outside an operator's folder names an operator.
#pragma once

#include "operators/operator.h"

#include <string>
#include <vector>

namespace otm {

// Every operator, in registry order.
const std::vector<const Operator*>& operators();
// By registry name; throws otm::Error for a name that is not registered.
const Operator& operator_info(const std::string& name);
// By CLI name; nullptr when none has it.
const Operator* find_operator(const std::string& name);
// The operator `apply` runs when --operator is not given.
const Operator& default_operator();

// Every look of every operator, in registry order, and one of them by name (throws otm::Error
// "--look: unknown look 'X'; expected one of 'A', 'B', ...").
const std::vector<LookDef>& all_looks();
const LookDef& find_look(const std::string& name);

// Every operator's validation, in registry order: throws on the first parameter out of range.
// Reads the shared options (--gamma, --delta, --nits-per-unit, --fov, --local) into p's fields,
// then p.op's own (Operator::set_options). Throws otm::Error naming an option that does not parse.
void set_options(const OptionValues& v, Params& p);
// The options that give `p` (the inverse of set_options): the shared ones (--gamma, --delta,
// --fov, --nits-per-unit where set, --local where on), then the operator's own (Operator::own_options).
OptionMap options_of(const Params& p);
// The operator `name`'s defaults with the options `v`, validated: what `apply --operator NAME`
// plus those options runs. Throws otm::Error for an unknown operator, a bad value or an
// option that `name` does not read.
Params make_params(const std::string& name, const OptionMap& v = OptionMap());
// Throws otm::Error "FLAG: not an option of operator 'OP'; it is OWNER's" for the first option
// of any operator that `v` gives but that no one read (`read`: the flags read, e.g. v.read()).
void refuse_unread_options(const OptionValues& v, const std::vector<std::string>& read, const std::string& op);
// Throws otm::Error naming the first option out of range: the shared ones, the operator's own,
// and --local for an operator without a local variant.
void validate(const Params& p);

// The statistics the operator of `p` needs: its delta, robust percentile, percentiles or not.
StatsOptions stats_options(const Params& p, int nthreads = 0);
// The operator of `p` resolved against the statistics of `img` (which `stats` are, measured
// with stats_options(p)); the gamut policy of `p` is carried over.
ToneSetup resolve_setup(const Params& p, const Image& img, const ImageStats& stats, const Calibration& cal,
                        int nthreads = 0);
// The same from statistics alone (operators that measure no mapped image; looks' defaults).
ToneSetup resolve_setup(const Params& p, const ImageStats& stats, const Calibration& cal);

}  // namespace otm
