#include "operators/normalize/normalize.h"

#include "operators/operator.h"
#include "operators/option.h"
#include "util/format.h"

#include <nlohmann/json.hpp>

#include <cmath>

namespace otm {

namespace {

const NumberOption kMaxPercentileOption{ "--max-percentile", "P", "percentile", { 0, 100, true },
                                         "Lmax is this percentile of positive luminance; 100 = true maximum" };

class NormalizeOperator final : public ScaleOnlyOperator {
public:
    std::string name() const override { return "normalize"; }
    std::string summary() const override
    {
        return "Ld = L / Lmax (lecture, 'Normalizing the Intensities'); low dynamic range only";
    }
    std::vector<OptionDoc> options() const override
    {
        return { kMaxPercentileOption.doc(fmt_num(kDefaultMaxPercentile)) };
    }
    void own_options(const Params& p, OptionMap& out) const override
    {
        out.put(kMaxPercentileOption.flag, fmt_full(p.own<NormalizeOptions>().max_percentile));
    }
    void set_options(const OptionValues& v, Params& p) const override
    {
        kMaxPercentileOption.read(v, p.own<NormalizeOptions>().max_percentile);
    }
    void validate(const Params& p) const override
    {
        kMaxPercentileOption.check(p.own<NormalizeOptions>().max_percentile);
    }
    // A percentile below 100 is a partial sort of every pixel
    void request_statistics(const Params& p, StatsOptions& so) const override
    {
        so.robust_max_percentile = p.own<NormalizeOptions>().max_percentile;
        so.percentiles = so.robust_max_percentile < 100.0;
    }
    ToneSetup resolve(const Params& p, const ImageStats& s, const Calibration&) const override
    {
        ToneSetup t;
        t.op = this;
        const bool true_max = p.own<NormalizeOptions>().max_percentile >= 100.0;
        const double lmax = true_max ? s.max : s.robust_max;
        t.scale = normalize_scale(lmax);
        t.explain = "Lmax = " + fmt_num(lmax)
                    + (true_max ? " (true maximum)" : " (p" + fmt_num(s.robust_max_percentile) + ")")
                    + ", s = 1/Lmax = " + fmt_num(t.scale);
        return t;
    }
    std::vector<LookDef> looks() const override
    {
        LookDef l;
        l.name = "Normalize";
        l.id = "normalize";
        l.description = "Normalisation Ld = L/Lmax (Jensen CSE168 'Normalizing the Intensities'). "
                        "Lmax is a dynamic property (GradingPrimary exposure = -log2 Lmax) that the "
                        "ocio-tonemap plugin sets to the image's 99.9th-percentile luminance; without "
                        "the plugin the look assumes Lmax = 1 (identity).";
        l.params.op = "normalize";
        return { l };
    }
    // Clamp negatives, then the dynamic scale 1/Lmax: the identity curve needs no LUT
    LookPackage package(const LookDef& look) const override
    {
        return { { pack_step(PackStep::Kind::ClampNegative), pack_dynamic_scale(look) } };
    }
    void params_to_json(const Params& p, nlohmann::json& j) const override
    {
        j["max_percentile"] = p.own<NormalizeOptions>().max_percentile;
    }
    void params_from_json(const nlohmann::json& j, Params& p) const override
    {
        double& pc = p.own<NormalizeOptions>().max_percentile;
        pc = j.value("max_percentile", pc);
    }
    // Auto: normalisation alone when the robust range spans at most kLdrOrders orders
    int auto_rank() const override { return 1; }
    std::optional<Params> auto_pick(const SceneFacts& f, std::vector<Decision>& log) const override
    {
        const double orders = f.stats.robust_range_orders();
        if (orders > kLdrOrders)
            return std::nullopt;
        Params p;
        p.op = name();
        p.delta = f.delta;
        log.push_back({ "tone_curve", "normalize",
                        "robust range p1..p99.9 is " + fmt_num(orders) + " orders <= " + fmt_num(kLdrOrders)
                            + ": normalisation keeps every level" });
        log.push_back({ "burn_out", "no", "normalisation maps Lmax to white" });
        return p;
    }
};

}  // namespace

const Operator& normalize_operator()
{
    static const NormalizeOperator op;
    return op;
}

}  // namespace otm
