#include "core/image.h"
#include "operators/gamma/gamma.h"
#include "operators/normalize/normalize.h"
#include "operators/operator.h"
#include "operators/reinhard/reinhard.h"
#include "operators/ward94/ward94.h"
#include "util/format.h"

#include <cmath>

namespace otm {

OperatorInfo gamma_operator();
OperatorInfo normalize_operator();
OperatorInfo ward94_operator();
OperatorInfo reinhard_operator();
OperatorInfo night_operator();

const std::vector<OperatorInfo>& operators()
{
    static const std::vector<OperatorInfo> ops = { gamma_operator(), normalize_operator(), ward94_operator(),
                                                   reinhard_operator(), night_operator() };
    return ops;
}

const OperatorInfo& operator_info(OperatorId id)
{
    for (const auto& op : operators())
        if (op.id == id)
            return op;
    throw Error("internal: operator id not registered");
}

const OperatorInfo* find_operator(const std::string& name)
{
    for (const auto& op : operators())
        if (op.name == name)
            return &op;
    return nullptr;
}

std::vector<LookDef> all_looks()
{
    std::vector<LookDef> looks;
    for (const auto& op : operators())
        for (auto& l : op.looks())
            looks.push_back(std::move(l));
    return looks;
}

ImageStats reference_stats()
{
    ImageStats s;
    s.width = s.height = 1;
    s.pixel_count = s.finite_count = s.positive_count = 1;
    s.log_average = 0.18;
    s.min = s.p1 = s.p50 = 0.18;
    s.max = s.p99 = s.p999 = s.robust_max = 1.0;
    s.delta = kDefaultDelta;
    return s;
}

Calibration reference_calibration() { return { kDefaultNitsPerUnit, "default --nits-per-unit" }; }

bool needs_percentiles(const Params& p)
{
    switch (p.op) {
    case OperatorId::Gamma: return false;
    case OperatorId::Normalize: return p.max_percentile < 100.0;
    case OperatorId::Ward94: return false;
    case OperatorId::Reinhard:
    case OperatorId::Night: return p.key_auto || p.white_mode == WhiteMode::Auto;
    }
    return true;
}

static void check(bool ok, const std::string& flag, double v, const std::string& range)
{
    if (!ok)
        throw Error(flag + ": " + fmt_num(v) + " is out of range; expected " + range);
}

void validate(const Params& p)
{
    check(p.gamma >= kMinGamma && p.gamma <= kMaxGamma, "--gamma", p.gamma, "1 <= gamma <= 3");
    check(p.max_percentile > 0 && p.max_percentile <= 100, "--max-percentile", p.max_percentile,
          "0 < percentile <= 100");
    check(p.ld_max > 0 && p.ld_max <= 1e4, "--ld-max", p.ld_max, "0 < ld-max <= 10000 cd/m^2");
    if (p.nits_per_unit)
        check(*p.nits_per_unit > 0 && *p.nits_per_unit <= 1e9, "--nits-per-unit", *p.nits_per_unit,
              "0 < nits-per-unit <= 1e9 cd/m^2");
    if (!p.key_auto)
        check(p.key > 0 && p.key <= 1, "--key", p.key, "0 < key <= 1, or auto");
    check(p.delta > 0 && p.delta <= 1, "--delta", p.delta, "0 < delta <= 1");
    if (p.white_mode == WhiteMode::Value)
        check(p.white > 0 && !std::isnan(p.white), "--white", p.white, "white > 0, or max, auto, none");
    check(p.saturation >= 0 && p.saturation <= 2, "--saturation", p.saturation, "0 <= saturation <= 2");
    if (p.night_weight)
        check(*p.night_weight >= 0 && *p.night_weight <= 1, "--night-weight", *p.night_weight, "0 <= weight <= 1");
    check(p.night_noise >= 0 && p.night_noise <= 1, "--night-noise", p.night_noise, "0 <= noise <= 1");
    check(p.fov_degrees > 0 && p.fov_degrees < 180, "--fov", p.fov_degrees, "0 < fov < 180 degrees");
}

double tone_curve(Curve c, double L, double white)
{
    switch (c) {
    case Curve::Identity: return (L > 0) ? L : 0.0;
    case Curve::Reinhard: return reinhard_curve(L, white);
    }
    return 0.0;
}

}  // namespace otm

namespace otm {

double inverse_tone_curve(Curve c, double Ld, double white)
{
    if (!(Ld > 0))
        return 0.0;
    if (c == Curve::Identity)
        return Ld;
    if (std::isinf(white))
        return Ld < 1.0 ? Ld / (1.0 - Ld) : kInf;
    // Positive root of L^2/W^2 + (1 - Ld) L - Ld = 0
    const double a = 1.0 / (white * white), b = 1.0 - Ld, cc = -Ld;
    return (-b + std::sqrt(b * b - 4 * a * cc)) / (2 * a);
}

}  // namespace otm
