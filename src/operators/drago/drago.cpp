#include "operators/drago/drago.h"

#include "operators/kernel.h"
#include "operators/operator.h"
#include "operators/option.h"
#include "util/format.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

namespace otm {

namespace {

const NumberOption kBiasOption{ "--bias", "B", "bias", { 0, 1, true }, "bias b of eq. 4 (Drago 2003 sec. 3.1)" };
const NumberOption kLwmaxOption{ "--lwmax", "W|max", "lwmax", { 0, 1e30, true },
                                 "Lwmax of eq. 4 in units of Lwa; max = the frame's max (pfstmo_drago03)", ", or max" };

// The look's Lwmax in units of Lwa: 2^10 = 1024 rounded, ten stops above the log-average
constexpr double kLookLwmax = 1000.0;

class DragoOperator final : public Operator {
public:
    std::string name() const override { return "drago"; }
    std::string summary() const override
    {
        return "Drago et al. 2003 adaptive logarithmic mapping, eq. 4 (Eurographics)";
    }
    std::vector<OptionDoc> options() const override
    {
        return {
            kBiasOption.doc(fmt_num(kDragoBias)),
            kLwmaxOption.doc("max"),
            kDeltaOption.doc(fmt_num(kDragoDelta)),
        };
    }
    // Drago's own code's log-average delta (drago.h)
    Params defaults() const override
    {
        Params p;
        p.op = name();
        p.delta = kDragoDelta;
        return p;
    }
    // Lwa and the maximum: the frame's percentiles (a partial sort) are not needed
    void request_statistics(const Params&, StatsOptions& so) const override { so.percentiles = false; }
    void own_options(const Params& p, OptionMap& out) const override
    {
        const DragoOptions& o = p.own<DragoOptions>();
        out.put(kBiasOption.flag, fmt_full(o.bias));
        out.put(kLwmaxOption.flag, o.lwmax_from_frame ? std::string("max") : fmt_full(o.lwmax));
    }
    void set_options(const OptionValues& v, Params& p) const override
    {
        DragoOptions& o = p.own<DragoOptions>();
        kBiasOption.read(v, o.bias);
        if (auto w = v.str("--lwmax")) {
            o.lwmax_from_frame = *w == "max";
            if (!o.lwmax_from_frame)
                o.lwmax = *v.num("--lwmax");
        }
    }
    void validate(const Params& p) const override
    {
        const DragoOptions& o = p.own<DragoOptions>();
        kBiasOption.check(o.bias);
        if (!o.lwmax_from_frame)
            kLwmaxOption.check(o.lwmax);
    }
    // s = 1 / Lwa; white = Lwmax in units of Lwa (the frame's max s Ymax, or the given value)
    ToneSetup resolve(const Params& p, const ImageStats& s, const Calibration&) const override
    {
        const DragoOptions& o = p.own<DragoOptions>();
        ToneSetup t;
        t.op = this;
        t.scale = s.log_average > 0 ? 1.0 / s.log_average : 1.0;
        t.white = o.lwmax_from_frame ? t.scale * s.max : o.lwmax;
        if (!(t.white > 0) || !std::isfinite(t.white))
            t.white = 1.0;  // a black frame (or an overflow): any L > 0 is white
        t.white_from_frame = o.lwmax_from_frame;
        t.shape[0] = drago_bias_exponent(o.bias);
        t.explain = "Lwa = log-average " + fmt_num(s.log_average) + " (delta " + fmt_num(s.delta) + "), s = 1/Lwa = "
                    + fmt_num(t.scale) + ", Lwmax = " + fmt_num(t.white) + (o.lwmax_from_frame ? " (frame max)" : "")
                    + ", bias " + fmt_num(o.bias);
        return t;
    }
    double curve(const ToneSetup& t, double L) const override { return drago_curve(L, t.white, t.shape[0]); }
    double inverse_curve(const ToneSetup& t, double Ld) const override
    {
        return drago_inverse_curve(Ld, t.white, t.shape[0]);
    }
    bool has_fast_path(const ToneSetup& t) const override { return luminance_ratio_setup(t); }
    // k = Ld / Y = s f(L) / L over L = s Y, in float (at L = 0 its limit: ln(1 + L) / L = 1)
    bool fast_block(const ToneSetup& t, const KernelArgs& a, const float* in, float* out, int n,
                    uint32_t* big) const override
    {
        const float s = float(t.scale), W = float(t.white), iW = float(1.0 / t.white), p = float(t.shape[0]);
        const float idiv = float(std::log(10.0) / std::log1p(t.white));  // 1 / log10(W + 1)
        return ratio_block(in, out, n, a, big, [=](float L) {
            const float r = L > 0.0f ? std::log1p(L) / L : 1.0f;  // ln(1 + L) / L
            const float f = r * idiv / std::log(2.0f + 8.0f * std::pow(L * iW, p));  // f(L) / L
            return s * (L < W ? f : 1.0f / L);
        }, s);
    }
    std::vector<LookDef> looks() const override
    {
        LookDef l;
        l.name = "Adaptive logarithmic bias " + fmt_num(kDragoBias);
        l.id = "adaptive_log_bias_" + fmt_id(kDragoBias);
        l.description =
            "Drago et al. 2003 adaptive logarithmic mapping (Eurographics, eq. 4; Jensen CSE168 'More Tone "
            "Mapping'): Ld = ln(Lw+1) / "
            "ln(2 + 8 (Lw/Lwmax)^(ln b/ln 0.5)) / log10(Lwmax+1) on Lw = Y/Lwa, with chromaticity kept (xyY), "
            "bias b = " + fmt_num(kDragoBias) + " (the paper's choice) and Lwmax = " + fmt_num(kLookLwmax)
            + " Lwa: about 10 stops above the log-average, where the look reaches display white (the CLI and "
              "library take each frame's own maximum, --lwmax max). The scale 1/Lwa is a dynamic property "
              "(GradingPrimary exposure = log2(1/Lwa)) that the ocio-tonemap plugin sets from the image's "
              "log-average luminance; without the plugin the look assumes Lwa = 0.18.";
        l.params = defaults();
        DragoOptions& o = l.params.own<DragoOptions>();
        o.lwmax_from_frame = false;
        o.lwmax = kLookLwmax;
        return { l };
    }
    // Clamp negatives, the dynamic scale 1/Lwa, then eq. 4 on every half code of Y in xyY
    LookPackage package(const LookDef& look) const override
    {
        const ToneSetup t = resolve(look.params, reference_stats(), reference_calibration());
        LookPackage pk{ { pack_step(PackStep::Kind::ClampNegative), pack_dynamic_scale(look) } };
        PackStep lut = pack_step(PackStep::Kind::HalfLut);
        const double bias = look.params.own<DragoOptions>().bias;
        lut.id = "drago_bias_" + fmt_id(bias) + "_lwmax_" + fmt_id(t.white) + "_Y";
        lut.description = "Tone curve " + lut.id + " on every half-float code of Y (channels x, y identity): Drago 2003 "
                          "eq. 4, bias " + fmt_num(bias) + ", Lwmax " + fmt_num(t.white);
        const double W = t.white, p = t.shape[0];
        pack_luminance_curve(pk, lut, [W, p](double L) { return drago_curve(L, W, p); });
        return pk;
    }
    void params_to_json(const Params& p, nlohmann::json& j) const override
    {
        const DragoOptions& o = p.own<DragoOptions>();
        j["bias"] = o.bias;
        j["delta"] = p.delta;
        if (o.lwmax_from_frame)
            j["lwmax"] = "max";
        else
            j["lwmax"] = o.lwmax;
    }
    void params_from_json(const nlohmann::json& j, Params& p) const override
    {
        DragoOptions& o = p.own<DragoOptions>();
        o.bias = j.value("bias", o.bias);
        p.delta = j.value("delta", p.delta);
        if (j.contains("lwmax")) {
            o.lwmax_from_frame = j["lwmax"].is_string();
            if (!o.lwmax_from_frame)
                o.lwmax = j["lwmax"].get<double>();
        }
    }
    // Lwmax where the frame gave it (--lwmax max), in stops of Lwa
    AdaptiveValues adaptive_values(const ToneSetup& t) const override
    {
        AdaptiveValues v;
        v.set("lwmax_stops", t.white_from_frame ? std::log2(t.white) : std::nan(""));
        return v;
    }
    std::string set_adaptive_values(ToneSetup& t, const AdaptiveValues& v) const override
    {
        const double w = v.scalar("lwmax_stops");
        if (!std::isfinite(w))
            return {};
        t.white = std::exp2(w);
        return "Lwmax " + fmt_num(t.white);
    }
};

}  // namespace

const Operator& drago_operator()
{
    static const DragoOperator op;
    return op;
}

double drago_inverse_curve(double Ld, double W, double p)
{
    if (!(Ld > 0))
        return 0.0;
    if (Ld > 1.0)
        return kInf;
    // min(f, 1) is monotone and reaches 1 at W at the latest: bisect on [0, W]
    double lo = 0.0, hi = W;
    for (int i = 0; i < 200 && hi - lo > 0; ++i) {
        const double mid = 0.5 * (lo + hi);
        if (mid <= lo || mid >= hi)
            break;
        (std::min(drago_curve(mid, W, p), 1.0) >= Ld ? hi : lo) = mid;
    }
    return hi;
}

}  // namespace otm
