#include "operators/ward94/ward94.h"

#include "filters/gaussian.h"
#include "operators/operator.h"
#include "operators/option.h"
#include "util/format.h"
#include "util/parallel.h"

#include <OpenImageIO/parallel.h>

#include <nlohmann/json.hpp>

#include <cmath>

namespace otm {

namespace {

const NumberOption kLdMaxOption{ "--ld-max", "N", "ld-max", { 0, 1e4, true, false, " cd/m^2" },
                                 "display maximum luminance; Lda = Ld_max/2" };

class Ward94Operator final : public ScaleOnlyOperator {
public:
    std::string name() const override { return "ward94"; }
    std::string summary() const override
    {
        return "Ward 1994 contrast-based scale factor m, Ld = m Lw (Graphics Gems IV)";
    }
    std::vector<OptionDoc> options() const override
    {
        return {
            kLdMaxOption.doc(fmt_num(kDefaultLdMax)),
            kNitsPerUnitOption.doc("file, else " + fmt_num(kDefaultNitsPerUnit)),
            { "--local", "", "off", "", "Lwa per pixel: a Gaussian log-average around it (spatial)" },
            { "--adapt-radius", "R[px|deg]", "0.5deg", "(0, 16384] px, (0, 180] deg",
              "--local: the Gaussian's sigma; deg of the --fov field (1-deg fovea, Ward Larson 1997)" },
        };
    }
    void own_options(const Params& p, OptionMap& out) const override
    {
        const Ward94Options& o = p.own<Ward94Options>();
        out.put(kLdMaxOption.flag, fmt_full(o.ld_max));
        out.put("--adapt-radius", fmt_full(o.adapt_radius) + (o.adapt_radius_degrees ? "deg" : "px"));
    }
    void set_options(const OptionValues& v, Params& p) const override
    {
        Ward94Options& o = p.own<Ward94Options>();
        kLdMaxOption.read(v, o.ld_max);
        if (auto r = v.str("--adapt-radius"))
            parse_adapt_radius(*r, o);
    }
    void validate(const Params& p) const override
    {
        kLdMaxOption.check(p.own<Ward94Options>().ld_max);
    }
    bool has_local() const override { return true; }
    bool uses_absolute_luminance() const override { return true; }  // Lwa in cd/m^2 (Ward 1994, eq. 6)
    // The Gaussian of the local log-average: sigma = --adapt-radius
    double local_reach_px(const Params& p, int width) const override
    {
        return kGaussianReachSigmas * adapt_radius_px(p, width);
    }
    // Eq. 6 per pixel with Lwa the Gaussian log-average around it (relative Y in, cd/m^2 via cal)
    std::string local_luminance(const Params& p, const ToneSetup&, const ImageStats& stats, const Calibration& cal,
                                const std::vector<double>& Y, int w, int h, std::vector<double>& Ld,
                                std::vector<uint8_t>*, int nthreads) const override
    {
        const Ward94Options& wo = p.own<Ward94Options>();
        const double sigma = adapt_radius_px(p, w);
        std::vector<double> lwa;
        local_log_average(Y, w, h, sigma, stats.delta > 0 ? stats.delta : p.delta, lwa, nthreads);
        Ld.resize(Y.size());
        OIIO::parallel_for_range(int64_t(0), int64_t(Y.size()), [&](int64_t j0, int64_t j1) {
            for (int64_t j = j0; j < j1; ++j)
                Ld[size_t(j)] = ward94_scale_factor(lwa[size_t(j)] * cal.nits_per_unit, wo.ld_max) * cal.nits_per_unit
                                * Y[size_t(j)];
        }, par(nthreads));
        return "Ward 1994 with a local adaptation luminance, Gaussian sigma " + fmt_num(sigma) + " px ("
               + (wo.adapt_radius_degrees ? fmt_num(wo.adapt_radius) + " deg of a " + fmt_num(p.fov_degrees) + " deg field"
                                          : fmt_num(wo.adapt_radius) + " px")
               + ")";
    }
    ToneSetup resolve(const Params& p, const ImageStats& s, const Calibration& cal) const override
    {
        ToneSetup t;
        t.op = this;
        const double lwa = s.log_average * cal.nits_per_unit;  // cd/m^2
        const double ld_max = p.own<Ward94Options>().ld_max;
        const double m = ward94_scale_factor(lwa, ld_max);
        t.scale = m * cal.nits_per_unit;
        t.explain = "Lwa = " + fmt_num(lwa) + " cd/m^2 (" + cal.source + "), Ld_max = " + fmt_num(ld_max)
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
        l.params.op = "ward94";
        return { l };
    }
    // Clamp negatives, then the dynamic scale m * nits: Ld = m Lw is linear
    LookPackage package(const LookDef& look) const override
    {
        return { { pack_step(PackStep::Kind::ClampNegative), pack_dynamic_scale(look) } };
    }
    void params_to_json(const Params& p, nlohmann::json& j) const override
    {
        j["ld_max"] = p.own<Ward94Options>().ld_max;
        if (p.nits_per_unit)
            j["nits_per_unit"] = *p.nits_per_unit;
    }
    void params_from_json(const nlohmann::json& j, Params& p) const override
    {
        double& ld = p.own<Ward94Options>().ld_max;
        ld = j.value("ld_max", ld);
        if (j.contains("nits_per_unit"))
            p.nits_per_unit = j["nits_per_unit"].get<double>();
    }
};

}  // namespace

void parse_adapt_radius(const std::string& text, Ward94Options& o)
{
    std::string num = text;
    bool deg = false;
    if (num.size() > 3 && num.compare(num.size() - 3, 3, "deg") == 0) {
        deg = true;
        num.resize(num.size() - 3);
    } else if (num.size() > 2 && num.compare(num.size() - 2, 2, "px") == 0) {
        num.resize(num.size() - 2);
    }
    char* end = nullptr;
    const double v = num.empty() ? NAN : std::strtod(num.c_str(), &end);
    if (num.empty() || !end || *end != '\0' || !(v > 0) || !(v <= (deg ? 180.0 : 16384.0)))
        throw Error("--adapt-radius: '" + text
                    + "' is out of range; expected R in pixels (0 < R <= 16384, e.g. 16 or 16px) or degrees of field "
                      "(0 < R <= 180, e.g. 0.5deg)");
    o.adapt_radius = v;
    o.adapt_radius_degrees = deg;
}

double adapt_radius_px(const Params& p, int width)
{
    const Ward94Options& o = p.own<Ward94Options>();
    return o.adapt_radius_degrees ? o.adapt_radius * double(width) / p.fov_degrees : o.adapt_radius;
}

const Operator& ward94_operator()
{
    static const Ward94Operator op;
    return op;
}

void local_log_average(const std::vector<double>& Y, int w, int h, double sigma_px, double delta,
                       std::vector<double>& out, int nthreads)
{
    std::vector<double> lg(Y.size());
    OIIO::parallel_for_range(int64_t(0), int64_t(Y.size()), [&](int64_t j0, int64_t j1) {
        for (int64_t j = j0; j < j1; ++j)
            lg[size_t(j)] = std::log(delta + std::max(Y[size_t(j)], 0.0));
    }, par(nthreads));
    // G_sigma (standard deviation sigma) is the profile exp(-x^2/sigma_p^2) with sigma_p = sqrt(2) sigma
    const GaussianBank bank(lg, w, h, nthreads);
    bank.convolve(std::sqrt(2.0) * sigma_px, out);
    OIIO::parallel_for_range(int64_t(0), int64_t(out.size()), [&](int64_t j0, int64_t j1) {
        for (int64_t j = j0; j < j1; ++j)
            out[size_t(j)] = std::exp(out[size_t(j)]);
    }, par(nthreads));
}

}  // namespace otm
