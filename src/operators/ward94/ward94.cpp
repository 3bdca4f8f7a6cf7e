#include "operators/ward94/ward94.h"

#include "ocio_tonemap/operator.h"
#include "util/format.h"

#include <nlohmann/json.hpp>

namespace otm {

namespace {

class Ward94Operator final : public Operator {
public:
    OperatorId id() const override { return OperatorId::Ward94; }
    std::string name() const override { return "ward94"; }
    std::string summary() const override
    {
        return "Ward 1994 contrast-based scale factor m, Ld = m Lw (Graphics Gems IV)";
    }
    std::vector<OptionDoc> options() const override
    {
        return {
            { "--ld-max N", fmt_num(kDefaultLdMax), "(0, 10000] cd/m^2", "display maximum luminance; Lda = Ld_max/2" },
            { "--nits-per-unit N", "file, else " + fmt_num(kDefaultNitsPerUnit), "(0, 1e9] cd/m^2",
              "absolute calibration of scene value 1.0 (overrides whiteLuminance / Radiance 179)" },
            { "--local", "off", "", "Lwa per pixel: a Gaussian log-average around it (spatial)" },
            { "--adapt-radius R[px|deg]", "0.5deg", "(0, 16384] px, (0, 180] deg",
              "--local: the Gaussian's sigma; deg of the --fov field (1-deg fovea, Ward Larson 1997)" },
        };
    }
    void validate(const Params& p) const override
    {
        check_range(p.ld_max > 0 && p.ld_max <= 1e4, "--ld-max", p.ld_max, "0 < ld-max <= 10000 cd/m^2");
        if (p.nits_per_unit)
            check_range(*p.nits_per_unit > 0 && *p.nits_per_unit <= 1e9, "--nits-per-unit", *p.nits_per_unit,
                        "0 < nits-per-unit <= 1e9 cd/m^2");
    }
    ToneSetup resolve(const Params& p, const ImageStats& s, const Calibration& cal) const override
    {
        ToneSetup t;
        t.op = this;
        const double lwa = s.log_average * cal.nits_per_unit;  // cd/m^2
        const double m = ward94_scale_factor(lwa, p.ld_max);
        t.scale = m * cal.nits_per_unit;
        t.explain = "Lwa = " + fmt_num(lwa) + " cd/m^2 (" + cal.source + "), Ld_max = " + fmt_num(p.ld_max)
                    + " cd/m^2, m = " + fmt_num(m) + ", s = m*nits = " + fmt_num(t.scale);
        return t;
    }
    std::vector<LookDef> looks() const override
    {
        LookDef l;
        l.name = "Ward 1994";
        l.id = "ward94";
        l.description = "Ward 1994 contrast-based scale factor (Graphics Gems IV, eq. 6; Jensen CSE168): "
                        "Ld = m Lw, m = (1/Ld_max) ((1.219 + Lda^0.4)/(1.219 + Lwa^0.4))^2.5, Ld_max = "
                        + fmt_num(kDefaultLdMax) + " cd/m^2, Lda = Ld_max/2. The scale m*nits_per_unit is a "
                        "dynamic property (GradingPrimary exposure) that the ocio-tonemap plugin sets from "
                        "the image's log-average luminance in cd/m^2; without the plugin the look assumes "
                        "a log-average of 0.18 at " + fmt_num(kDefaultNitsPerUnit) + " cd/m^2 per unit (Lwa = "
                        + fmt_num(0.18 * kDefaultNitsPerUnit) + " cd/m^2).";
        l.params.op = OperatorId::Ward94;
        return { l };
    }
    // Clamp negatives, then the dynamic scale m * nits: Ld = m Lw is linear
    LookPackage package(const LookDef& look) const override
    {
        return { { pack_step(PackStep::Kind::ClampNegative), pack_dynamic_scale(look) } };
    }
    void params_to_json(const Params& p, nlohmann::json& j) const override
    {
        j["ld_max"] = p.ld_max;
        if (p.nits_per_unit)
            j["nits_per_unit"] = *p.nits_per_unit;
    }
    void params_from_json(const nlohmann::json& j, Params& p) const override
    {
        p.ld_max = j.value("ld_max", p.ld_max);
        if (j.contains("nits_per_unit"))
            p.nits_per_unit = j["nits_per_unit"].get<double>();
    }
};

}  // namespace

const Operator& ward94_operator()
{
    static const Ward94Operator op;
    return op;
}

}  // namespace otm
