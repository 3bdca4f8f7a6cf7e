#include "operators/night/night.h"
#include "operators/night/acuity.h"

#include "operators/operator.h"
#include "operators/option.h"
#include "operators/registry.h"
#include "operators/reinhard/reinhard.h"
#include "util/format.h"
#include "util/parallel.h"

#include <OpenImageIO/parallel.h>

#include <nlohmann/json.hpp>

namespace otm {

void put_viewer_values(const ToneSetup& t, AdaptiveValues& v)
{
    v.set("la_stops", t.viewer.la_nits > 0 ? std::log2(t.viewer.la_nits) : std::nan(""));
    v.set("night_weight",
          t.viewer.modelled && t.viewer.weight_from_frame ? t.viewer.photopic_weight : std::nan(""));
}

std::string set_viewer_values(ToneSetup& t, const AdaptiveValues& v)
{
    std::string what;
    if (const double la = v.scalar("la_stops"); std::isfinite(la)) {
        t.viewer.la_nits = std::exp2(la);
        what = "La " + fmt_num(t.viewer.la_nits) + " cd/m^2";
    }
    if (const double w = v.scalar("night_weight"); std::isfinite(w) && t.viewer.modelled) {
        t.viewer.photopic_weight = std::clamp(w, 0.0, 1.0);
        what += (what.empty() ? "" : ", ") + ("w " + fmt_num(t.viewer.photopic_weight));
    }
    return what;
}

NightAdaptation night_adaptation(const Params& p, const ImageStats& photopic, const Calibration& cal)
{
    NightAdaptation n;
    n.la_nits = photopic.log_average * cal.nits_per_unit;
    const std::optional<double> given = p.own<NightOptions>().weight;
    n.weight = given ? *given : mesopic_weight(n.la_nits);
    return n;
}

Image night_map_image(const Image& in, double weight, int nthreads)
{
    Image out = in;
    const Mat3 m = rgb_to_xyz(in.chromaticities), inv = invert(m);
    OIIO::parallel_for(int64_t(0), int64_t(in.height), [&](int64_t y) {
        for (int x = 0; x < in.width; ++x) {
            float* p = out.pixel(size_t(y) * in.width + x);
            if (p[0] == INFINITY || p[1] == INFINITY || p[2] == INFINITY)
                continue;
            double c[3] = { p[0] > 0 ? p[0] : 0.0, p[1] > 0 ? p[1] : 0.0, p[2] > 0 ? p[2] : 0.0 };
            night_pixel(m, inv, weight, c);
            for (int i = 0; i < 3; ++i)
                p[i] = float(c[i]);
        }
    }, par(nthreads));
    return out;
}

namespace {

const Operator& curve_op() { return reinhard_operator(); }

// The curve's parameters: night's shared ones, with its curve options as Reinhard's own
Params curve_params(const Params& p)
{
    Params q = p;
    q.op = curve_op().name();
    q.set_own(p.own<NightOptions>().curve);
    return q;
}

const NumberOption kWeightOption{ "--night-weight", "W", "weight", { 0, 1 },
                                  "photopic weight of the mesopic blend (1 = identity)" };
const NumberOption kNoiseOption{ "--night-noise", "S", "noise", { 0, 1 }, "seeded luminance noise, std. dev. relative" };

class NightOperator final : public Operator {
public:
    std::string name() const override { return "night"; }
    std::string summary() const override
    {
        return "night rendering: scotopic V (Larson 1997), blue shift and mesopic blend (Jensen 2000, "
               "Thompson 2002), then the photographic curve";
    }
    std::vector<OptionDoc> options() const override
    {
        return {
            kWeightOption.doc("from La"),
            kNoiseOption.doc("0 (off)"),
            { "--seed", "N", "1", "", "noise seed" },
            kFovOption.doc("60"),
            { "--no-acuity", "", "", "", "skip the acuity blur" },
            { "--key, --delta, --white", "", "as reinhard", "", "the curve after the night map", true },
        };
    }
    // The acuity blur and the noise (operators/night/acuity.h) at the adaptation it resolved
    std::optional<std::string> spatial_step(const Params& p, const ToneSetup& t, Image& img, int nthreads) const override
    {
        if (!t.viewer.modelled)
            return std::nullopt;
        const NightOptions& n = p.own<NightOptions>();
        NightSpatialOptions no;
        no.la_nits = t.viewer.la_nits;
        no.fov_degrees = p.fov_degrees;
        no.acuity = n.acuity;
        no.noise = n.noise;
        no.seed = n.seed;
        no.nthreads = nthreads;
        return "night " + night_spatial(img, no).reason;
    }
    // The curve after the night map uses the automatic key unless --key says otherwise
    Params defaults() const override
    {
        Params p;
        p.op = name();
        p.own<NightOptions>().curve.key_auto = true;
        return p;
    }
    void own_options(const Params& p, OptionMap& out) const override
    {
        const NightOptions& o = p.own<NightOptions>();
        reinhard_curve_options(o.curve, out);
        if (o.weight)
            out.put(kWeightOption.flag, fmt_full(*o.weight));
        out.put(kNoiseOption.flag, fmt_full(o.noise));
        out.put("--seed", std::to_string(o.seed));
        if (!o.acuity)
            out.put_flag("--no-acuity");
    }
    void set_options(const OptionValues& v, Params& p) const override
    {
        NightOptions& o = p.own<NightOptions>();
        reinhard_set_curve_options(v, o.curve);
        kWeightOption.read(v, o.weight);
        kNoiseOption.read(v, o.noise);
        if (auto s = v.num("--seed")) {
            if (!(*s >= 0 && *s <= 4294967295.0) || std::floor(*s) != *s)
                throw Error("--seed: '" + *v.str("--seed") + "' is out of range; expected an integer 0 <= seed <= 4294967295");
            o.seed = unsigned(*s);
        }
        if (v.flag("--no-acuity"))
            o.acuity = false;
    }
    void validate(const Params& p) const override
    {
        const NightOptions& o = p.own<NightOptions>();
        reinhard_validate_curve(o.curve);
        if (o.weight)
            kWeightOption.check(*o.weight);
        kNoiseOption.check(o.noise);
    }
    void request_statistics(const Params& p, StatsOptions& so) const override
    {
        curve_op().request_statistics(curve_params(p), so);
    }
    // The photographic curve on these statistics; La and w from the same statistics (alone,
    // they are the scene's; resolve_image measures the night-mapped image for the curve)
    ToneSetup resolve(const Params& p, const ImageStats& s, const Calibration& cal) const override
    {
        ToneSetup t = curve_op().resolve(curve_params(p), s, cal);
        t.op = this;
        t.viewer.modelled = true;
        t.viewer.weight_from_frame = !p.own<NightOptions>().weight;
        const NightAdaptation na = night_adaptation(p, s, cal);
        t.viewer.la_nits = na.la_nits;
        t.viewer.photopic_weight = na.weight;
        return t;
    }
    // La and w from the photopic image, then the curve on the night-mapped image's statistics
    ToneSetup resolve_image(const Params& p, const Image& img, const ImageStats& photopic, const Calibration& cal,
                            int nthreads) const override
    {
        const NightAdaptation na = night_adaptation(p, photopic, cal);
        const Image mapped = night_map_image(img, na.weight, nthreads);
        ToneSetup t = resolve(p, compute_stats(mapped, luminance_weights(img.chromaticities), stats_options(p, nthreads)),
                              cal);
        t.viewer.photopic_weight = na.weight;
        t.viewer.la_nits = na.la_nits;
        t.explain = "La = " + fmt_num(na.la_nits) + " cd/m^2 (" + vision_class_name(vision_class(na.la_nits))
                    + "), mesopic weight w = " + fmt_num(na.weight) + "; curve on the night-mapped image: " + t.explain;
        return t;
    }
    bool resolves_from_statistics() const override { return false; }
    bool uses_absolute_luminance() const override { return true; }  // La in cd/m^2 (Ferwerda 1996)
    // The curve's (Lwhite), then La in stops of cd/m^2 and w where the frame gave it
    AdaptiveValues adaptive_values(const ToneSetup& t) const override
    {
        AdaptiveValues v = curve_op().adaptive_values(t);
        put_viewer_values(t, v);
        return v;
    }
    std::string set_adaptive_values(ToneSetup& t, const AdaptiveValues& v) const override
    {
        const std::string curve = curve_op().set_adaptive_values(t, v), viewer = set_viewer_values(t, v);
        return curve + (curve.empty() || viewer.empty() ? "" : ", ") + viewer;
    }
    double curve(const ToneSetup& t, double L) const override { return curve_op().curve(t, L); }
    double inverse_curve(const ToneSetup& t, double Ld) const override { return curve_op().inverse_curve(t, Ld); }
    void premap(const ToneSetup& t, double rgb[3]) const override
    {
        night_pixel(t.to_xyz, t.from_xyz, t.viewer.photopic_weight, rgb);
    }
    // Photopic (w = 1): the night map is the identity, the photographic kernel serves
    bool has_fast_path(const ToneSetup& t) const override
    {
        return t.viewer.photopic_weight >= 1.0 && curve_op().has_fast_path(t);
    }
    bool fast_block(const ToneSetup& t, const KernelArgs& a, const float* in, float* out, int n,
                    uint32_t* big) const override
    {
        return curve_op().fast_block(t, a, in, out, n, big);
    }
    std::vector<LookDef> looks() const override
    {
        LookDef l;
        l.name = "Night scotopic";
        l.id = "night_scotopic";
        l.description = "Night rendering, fully scotopic (Jensen et al. 2000 'Night Rendering'; Thompson et al. 2002; "
                        "Jensen CSE168 'Night Rendering'): scotopic luminance V = Y[1.33(1 + (Y+Z)/X) - 1.68] "
                        "(Larson, Rushmeier and Piatko 1997, eq. 3) shown as a blue-shifted grey of chromaticity "
                        "(0.25, 0.25), then Reinhard 2002 eq. 3 with key 0.18 on V. For scenes below 0.005 cd/m^2 "
                        "(CIE 191:2010); mesopic scenes need the ocio-tonemap plugin or CLI, which blend photopic "
                        "and scotopic colour per pixel (a 3-channel OCIO chain cannot carry both). The scale a/V~w is "
                        "a dynamic property (GradingPrimary exposure) set by the plugin; without it the look "
                        "assumes a log-average of 0.18.";
        l.params.op = "night";
        l.params.own<NightOptions>().weight = 0.0;
        l.params.own<NightOptions>().acuity = false;
        return { l };
    }
    // Fully scotopic in xyY: V = Y (1.33/x - 1.68), since (X + Y + Z)/X = 1/x. Products become
    // sums of logs:
    //   LUT1D a:  (x, y, Y) -> (log2 g(x), 0, log2 Y),  g(x) = 1.33/x - 1.68 (log2 of 0 as -64)
    //   Matrix:   -> (0.25, 0.25, log2 g + log2 Y = log2 V)      (Thompson 2002 chromaticity)
    //   LUT1D b:  -> (0.25, 0.25, f(2^b) = f(V))                  (the tone curve on V)
    LookPackage package(const LookDef& look) const override
    {
        const ToneSetup t = resolve(look.params, reference_stats(), reference_calibration());
        LookPackage pk{ { pack_step(PackStep::Kind::ClampNegative), pack_dynamic_scale(look) } };
        for (const PackStep& s : pack_to_xyY())
            pk.steps.push_back(s);
        constexpr float kLogZero = -64.0f;
        PackStep a = pack_step(PackStep::Kind::HalfLut);
        a.id = "night_scotopic_log";
        a.description = "Scotopic luminance V = Y (1.33/x - 1.68) (Larson, Rushmeier and Piatko 1997, eq. 3) in "
                        "xyY, as logarithms: (x, y, Y) -> (log2(1.33/x - 1.68), 0, log2 Y); log2 0 is -64.";
        a.linear_domain = false;
        a.lut = [](float v, float o[3]) {
            const bool finite = std::isfinite(v);
            const double gx = (finite && v > 0) ? 1.33 / v - 1.68 : 0.0;
            o[0] = gx > 0 ? float(std::log2(gx)) : kLogZero;
            o[1] = 0.0f;
            o[2] = (finite && v > 0) ? float(std::log2(double(v))) : (v == INFINITY ? 16.0f : kLogZero);
        };
        pk.steps.push_back(a);
        // (x, y, Y) <- (0.25, 0.25, log2 g + log2 Y)
        pk.steps.push_back(pack_matrix({ 0, 0, 0, 0, 0, 0, 1, 0, 1 }, { kScotopicX, kScotopicY, 0 }));
        PackStep b = pack_step(PackStep::Kind::HalfLut);
        b.id = std::string("night_scotopic_reinhard") + (std::isfinite(t.white) ? "_white_" + fmt_id(t.white) : "");
        b.description = "Reinhard 2002 eq. 3 on the scotopic luminance V = 2^v, shown at chromaticity (0.25, 0.25) "
                        "(Thompson et al. 2002).";
        b.linear_domain = false;
        b.lut = [t, this](float v, float o[3]) {
            const float id = std::isfinite(v) ? v : 0.0f;
            // log2 V below -100 only arises from a log2 0 (-64) term: V = 0, black
            o[0] = o[1] = id;
            o[2] = (std::isnan(v) || v < -100.0f) ? 0.0f : float(curve(t, std::exp2(double(v))));
        };
        pk.steps.push_back(b);
        for (const PackStep& s : pack_from_xyY())
            pk.steps.push_back(s);
        return pk;
    }
    void params_to_json(const Params& p, nlohmann::json& j) const override
    {
        const NightOptions& o = p.own<NightOptions>();
        reinhard_params_to_json(o.curve, p.delta, j);
        if (o.weight)
            j["night_weight"] = *o.weight;
        j["night_noise"] = o.noise;
        j["seed"] = o.seed;
        j["fov"] = p.fov_degrees;
        j["acuity"] = o.acuity;
    }
    void params_from_json(const nlohmann::json& j, Params& p) const override
    {
        NightOptions& o = p.own<NightOptions>();
        reinhard_params_from_json(j, o.curve, p.delta);
        if (j.contains("night_weight"))
            o.weight = j["night_weight"].get<double>();
        o.noise = j.value("night_noise", o.noise);
        o.seed = j.value("seed", o.seed);
        p.fov_degrees = j.value("fov", p.fov_degrees);
        o.acuity = j.value("acuity", o.acuity);
    }
    // Auto: the night model when La is below the CIE 191:2010 photopic limit (mesopic or scotopic)
    int auto_rank() const override { return 0; }
    std::optional<Params> auto_pick(const SceneFacts& f, std::vector<Decision>& log) const override
    {
        const VisionClass v = vision_class(f.la_nits);
        const bool night = v != VisionClass::Photopic;
        log.push_back({ "night", night ? "yes" : "no",
                        "La = " + fmt_num(f.la_nits) + " cd/m^2 (" + f.calibration.source + ") is "
                            + vision_class_name(v) + (night ? ": below" : ": at or above")
                            + " the CIE 191:2010 photopic limit " + fmt_num(kMesopicHigh) + " cd/m^2" });
        if (!night)
            return std::nullopt;
        Params p;
        p.op = name();
        log.push_back({ "tone_curve", "night", "the night model, then the photographic curve with the automatic key" });
        p.delta = f.delta;
        p.own<NightOptions>().curve = reinhard_auto_options(f, log);
        return p;
    }
    // The user's noise, seed and acuity blur: the policy chooses only the curve
    void keep_under_auto(const Params& given, Params& picked) const override
    {
        const NightOptions& g = given.own<NightOptions>();
        NightOptions& o = picked.own<NightOptions>();
        o.noise = g.noise;
        o.seed = g.seed;
        o.acuity = g.acuity;
    }
};

}  // namespace

const Operator& night_operator()
{
    static const NightOperator op;
    return op;
}

}  // namespace otm
