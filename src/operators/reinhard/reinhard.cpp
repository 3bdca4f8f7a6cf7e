#include "operators/reinhard/reinhard.h"

#include "operators/kernel.h"
#include "operators/operator.h"
#include "operators/option.h"
#include "util/format.h"
#include "util/names.h"

#include <nlohmann/json.hpp>

#include <cmath>

namespace otm {

namespace {

// The white modes' names in the look tags' JSON and on the command line (--white none|max|auto)
const Names<WhiteMode>& white_mode_names()
{
    static const Names<WhiteMode> names{ { WhiteMode::None, "none" }, { WhiteMode::Value, "value" },
                                         { WhiteMode::Max, "max" }, { WhiteMode::Auto, "auto" } };
    return names;
}

// Each numeric option once: its range gives the usage row and the validation's text
const NumberOption kKeyOption{ "--key", "A|auto", "key", { 0, 1, true }, "key a; auto = Reinhard 2002 JGT eq. 1 on p1/p99",
                               ", or auto" };
const NumberOption kSaturationOption{ "--saturation", "S", "saturation", { 0, 2 }, "colour exponent, Cd = (Cw/Lw)^S Ld" };
const NumberOption kScalesOption{ "--scales", "N", "scales", { 1, 16 },
                                  "--local: scales s = 1.6^i, i < N (Reinhard 2002 sec. 3.2)" };
const NumberOption kPhiOption{ "--phi", "P", "phi", { 0, 64 }, "--local: sharpening phi of eq. 7 (pfstools default: 1)" };
const NumberOption kEpsilonOption{ "--epsilon", "E", "epsilon", { 0, 1, true }, "--local: scale-selection threshold of eq. 8" };

class ReinhardOperator final : public Operator {
public:
    std::string name() const override { return "reinhard"; }
    std::string summary() const override
    {
        return "Reinhard et al. 2002 photographic operator, global, eq. 1-4 (SIGGRAPH)";
    }
    std::vector<OptionDoc> options() const override
    {
        return {
            kKeyOption.doc(fmt_num(kDefaultKey)),
            kDeltaOption.doc(fmt_num(kDefaultDelta)),
            { "--white", "W|max|auto|none", "none", "W > 0",
              "Lwhite of eq. 4 in scaled units; max = max scaled L (pfstools); auto = JGT eq. 2" },
            { "--per-channel", "", "off", "", "apply the curve to R, G, B instead of luminance" },
            kSaturationOption.doc("1"),
            { "--local", "", "off", "", "dodging-and-burning, Reinhard 2002 eq. 5-9 (spatial; no Lwhite)" },
            kScalesOption.doc(std::to_string(kLocalScales)),
            kPhiOption.doc(fmt_num(kLocalPhi)),
            kEpsilonOption.doc(fmt_num(kLocalEpsilon)),
        };
    }
    void own_options(const Params& p, OptionMap& out) const override
    {
        const ReinhardOptions& o = p.own<ReinhardOptions>();
        reinhard_curve_options(o, out);
        out.put(kScalesOption.flag, std::to_string(o.local_scales));
        out.put(kPhiOption.flag, fmt_full(o.local_phi));
        out.put(kEpsilonOption.flag, fmt_full(o.local_epsilon));
    }
    void set_options(const OptionValues& v, Params& p) const override
    {
        ReinhardOptions& o = p.own<ReinhardOptions>();
        reinhard_set_curve_options(v, o);
        kScalesOption.read(v, o.local_scales);
        kPhiOption.read(v, o.local_phi);
        kEpsilonOption.read(v, o.local_epsilon);
    }
    void validate(const Params& p) const override
    {
        const ReinhardOptions& o = p.own<ReinhardOptions>();
        reinhard_validate_curve(o);
        kScalesOption.check(o.local_scales);
        kPhiOption.check(o.local_phi);
        kEpsilonOption.check(o.local_epsilon);
        if (p.local && o.per_channel)
            throw Error("--local: not with --per-channel (Reinhard 2002 eq. 9 maps luminance)");
    }
    // The JGT estimates read the 1st and 99th percentiles
    void request_statistics(const Params& p, StatsOptions& so) const override
    {
        const ReinhardOptions& o = p.own<ReinhardOptions>();
        so.percentiles = o.key_auto || o.white_mode == WhiteMode::Auto;
    }
    bool has_local() const override { return true; }
    // The widest surround of sec. 3.2, V2 at the last scale: eq. 5's exp(-r^2/(alpha s)^2) has the
    // standard deviation alpha s / sqrt 2, so 4 sigma = 4 alpha_2 1.6^(n-1) / sqrt 2 = 1.6^n px
    double local_reach_px(const Params& p, int) const override
    {
        return kGaussianReachSigmas * kLocalAlpha2 * std::pow(kLocalScaleRatio, p.own<ReinhardOptions>().local_scales - 1)
               / std::sqrt(2.0);
    }
    // Dodging-and-burning on the scaled luminance L = s Y of eq. 2, with the key a = s L~w
    double local_luminance_scale(const ToneSetup& t) const override { return t.scale; }
    std::string local_luminance(const Params& p, const ToneSetup& t, const ImageStats& stats, const Calibration&,
                                const std::vector<double>& L, int w, int h, std::vector<double>& Ld,
                                std::vector<uint8_t>* scale_map, int nthreads) const override
    {
        const ReinhardOptions& ro = p.own<ReinhardOptions>();
        DodgeBurnOptions o;
        o.key = t.scale * stats.log_average;  // eq. 2: s = a / L~w
        o.scales = ro.local_scales;
        o.phi = ro.local_phi;
        o.epsilon = ro.local_epsilon;
        o.nthreads = nthreads;
        dodge_and_burn(L, w, h, o, Ld, scale_map);
        return "Reinhard 2002 dodging-and-burning, " + std::to_string(o.scales) + " scales 1.6^i, phi " + fmt_num(o.phi)
               + ", epsilon " + fmt_num(o.epsilon) + ", key " + fmt_num(o.key)
               + " (DCT, exact Gaussians; eq. 9 has no Lwhite)";
    }
    ToneSetup resolve(const Params& p, const ImageStats& s, const Calibration&) const override
    {
        const ReinhardOptions& o = p.own<ReinhardOptions>();
        ToneSetup t;
        t.op = this;
        const double key = o.key_auto ? reinhard_auto_key(s.log_average, s.p1, s.p99) : o.key;
        t.scale = reinhard_scale(key, s.log_average);
        t.per_channel = o.per_channel;
        t.saturation = o.saturation;
        switch (o.white_mode) {
        case WhiteMode::None: t.white = kInf; break;
        case WhiteMode::Value: t.white = o.white; break;
        case WhiteMode::Max: t.white = s.max > 0 ? t.scale * s.max : kInf; break;
        case WhiteMode::Auto: t.white = reinhard_auto_white(s.p1, s.p99); break;
        }
        t.white_from_frame = o.white_mode == WhiteMode::Max || o.white_mode == WhiteMode::Auto;
        t.explain = "log-average " + fmt_num(s.log_average) + " (delta " + fmt_num(s.delta) + "), key "
                    + fmt_num(key) + (o.key_auto ? " (JGT auto)" : "") + ", s = key/log-average = "
                    + fmt_num(t.scale) + ", Lwhite = " + fmt_num(t.white);
        return t;
    }
    // Lwhite where the frame gave it (--white max|auto), in stops; NaN where given or none
    AdaptiveValues adaptive_values(const ToneSetup& t) const override
    {
        AdaptiveValues v;
        v.set("white_stops", t.white_from_frame && std::isfinite(t.white) && t.white > 0 ? std::log2(t.white)
                                                                                        : std::nan(""));
        return v;
    }
    std::string set_adaptive_values(ToneSetup& t, const AdaptiveValues& v) const override
    {
        const double w = v.scalar("white_stops");
        if (!std::isfinite(w))
            return {};
        t.white = std::exp2(w);
        return "Lwhite " + fmt_num(t.white);
    }
    double curve(const ToneSetup& t, double L) const override { return reinhard_curve(L, t.white); }
    double inverse_curve(const ToneSetup& t, double Ld) const override { return reinhard_inverse_curve(Ld, t.white); }
    bool has_fast_path(const ToneSetup& t) const override { return luminance_ratio_setup(t); }
    // k = Ld / Y = s (1 + L / W^2) / (1 + L), eq. 4 over L = s Y (eq. 3 when W = +Inf)
    bool fast_block(const ToneSetup& t, const KernelArgs& a, const float* in, float* out, int n,
                    uint32_t* big) const override
    {
        const float s = float(t.scale);
        const float iw2 = std::isfinite(t.white) ? float(1.0 / (t.white * t.white)) : 0.0f;
        return ratio_block(in, out, n, a, big, [s, iw2](float L) { return s * (1.0f + L * iw2) / (1.0f + L); }, s);
    }
    std::vector<LookDef> looks() const override
    {
        const std::string assume = " The scale a/L~w is a dynamic property (GradingPrimary exposure = "
                                   "log2(a/L~w)) that the ocio-tonemap plugin sets from the image's "
                                   "log-average luminance; without the plugin the look assumes L~w = 0.18.";
        std::vector<LookDef> looks;
        auto make = [&](std::string name, std::string id, std::string desc, double key, double white,
                        bool per_channel) {
            LookDef l;
            l.name = std::move(name);
            l.id = std::move(id);
            l.description = std::move(desc) + assume;
            l.params.op = "reinhard";
            ReinhardOptions& o = l.params.own<ReinhardOptions>();
            o.key = key;
            o.white_mode = std::isinf(white) ? WhiteMode::None : WhiteMode::Value;
            o.white = white;
            o.per_channel = per_channel;
            looks.push_back(l);
        };
        make("Photographic key 0.18", "photographic_key_0p18",
             "Reinhard et al. 2002 photographic operator (SIGGRAPH, eq. 2-3; Jensen CSE168): L = (a/L~w) Lw, "
             "Ld = L/(1+L) on luminance with chromaticity kept (xyY), key a = 0.18 (middle grey). A 0.18 grey "
             "pixel gives Ld = 0.18/1.18 before display encoding.",
             kDefaultKey, kInf, false);
        make("Photographic key 0.5", "photographic_key_0p5",
             "Reinhard et al. 2002 photographic operator (SIGGRAPH, eq. 2-3; Jensen CSE168 'Key = 0.5'): "
             "L = (a/L~w) Lw, Ld = L/(1+L) on luminance, high key a = 0.5: a brighter rendition.",
             kHighKey, kInf, false);
        make("Photographic burn-out white " + fmt_num(kBurnOutWhitePreset),
             "photographic_burnout_white_" + fmt_id(kBurnOutWhitePreset),
             "Reinhard et al. 2002 photographic operator with burn-out (SIGGRAPH, eq. 4; Jensen CSE168 'Enable "
             "burn out areas'): Ld = L(1 + L/Lwhite^2)/(1+L), key 0.18, Lwhite = " + fmt_num(kBurnOutWhitePreset)
             + ". Why 4: at key 0.18 a scaled luminance of 4 lies 4.5 stops above the log-average, so diffuse "
             "whites and skies (2 to 4 stops above grey) stay in the curve's shoulder while light sources and "
             "speculars reach display white and burn out, which eq. 3 alone never does.",
             kDefaultKey, kBurnOutWhitePreset, false);
        make("Photographic per-channel", "photographic_per_channel",
             "Reinhard et al. 2002 curve (SIGGRAPH, eq. 2-3; Jensen CSE168 'Photographic Tonemapping') applied "
             "to R, G and B separately, a common variant: Cd = Cs/(1+Cs) with Cs = (a/L~w) Cw, key 0.18. "
             "Desaturates bright colours toward white instead of keeping chromaticity.",
             kDefaultKey, kInf, true);
        return looks;
    }
    // Clamp negatives, the dynamic scale a/L~w, then the curve on every half code: of Y in xyY
    // (chromaticity kept), or of R, G and B for the per-channel variant
    LookPackage package(const LookDef& look) const override
    {
        const ToneSetup t = resolve(look.params, reference_stats(), reference_calibration());
        LookPackage pk{ { pack_step(PackStep::Kind::ClampNegative), pack_dynamic_scale(look) } };
        const bool rgb = look.params.own<ReinhardOptions>().per_channel;
        PackStep lut = pack_step(PackStep::Kind::HalfLut);
        lut.id = std::string("reinhard") + (std::isfinite(t.white) ? "_white_" + fmt_id(t.white) : "")
                 + (rgb ? "_rgb" : "_Y");
        lut.description = "Tone curve " + lut.id + " on every half-float code"
                          + (rgb ? " of R, G and B." : " of Y (channels x, y identity).")
                          + (std::isfinite(t.white) ? " Reinhard 2002 eq. 4, Lwhite " + fmt_num(t.white)
                                                    : std::string(" Reinhard 2002 eq. 3"));
        const double white = t.white;
        if (!rgb) {
            pack_luminance_curve(pk, lut, [white](double L) { return reinhard_curve(L, white); });
            return pk;
        }
        // f of each channel's code; NaN codes give 0, +Inf gives white
        lut.lut = [white](float v, float o[3]) {
            o[0] = o[1] = o[2] = std::isnan(v) ? 0.0f : float(reinhard_curve(double(v), white));
        };
        pk.steps.push_back(lut);
        return pk;
    }
    void params_to_json(const Params& p, nlohmann::json& j) const override
    {
        reinhard_params_to_json(p.own<ReinhardOptions>(), p.delta, j);
    }
    void params_from_json(const nlohmann::json& j, Params& p) const override
    {
        reinhard_params_from_json(j, p.own<ReinhardOptions>(), p.delta);
    }
    // Auto: the photographic operator for every scene the operators ranked before it decline
    int auto_rank() const override { return 2; }
    std::optional<Params> auto_pick(const SceneFacts& f, std::vector<Decision>& log) const override
    {
        const double orders = f.stats.robust_range_orders();
        Params p;
        p.op = name();
        p.delta = f.delta;
        log.push_back({ "tone_curve", "photographic", "robust range p1..p99.9 is " + fmt_num(orders) + " orders" });
        p.set_own(reinhard_auto_options(f, log));
        return p;
    }
    void scene_figures(const SceneFacts& f, std::vector<Figure>& out) const override
    {
        out.push_back({ "auto_key", reinhard_auto_key(f.stats.log_average, f.stats.p1, f.stats.p99),
                        "auto key (Reinhard 2002 JGT)" });
    }
};

}  // namespace

const Operator& reinhard_operator()
{
    static const ReinhardOperator op;
    return op;
}

double reinhard_inverse_curve(double Ld, double white)
{
    if (!(Ld > 0))
        return 0.0;
    if (std::isinf(white))
        return Ld < 1.0 ? Ld / (1.0 - Ld) : kInf;
    // Positive root of L^2/W^2 + (1 - Ld) L - Ld = 0
    const double a = 1.0 / (white * white), b = 1.0 - Ld, c = -Ld;
    return (-b + std::sqrt(b * b - 4 * a * c)) / (2 * a);
}

void reinhard_set_curve_options(const OptionValues& v, ReinhardOptions& o)
{
    if (auto k = v.str("--key")) {
        o.key_auto = *k == "auto";
        if (!o.key_auto)
            o.key = *v.num("--key");
    }
    if (auto w = v.str("--white")) {
        const std::optional<WhiteMode> m = white_mode_names().parse(*w);
        if (m && *m != WhiteMode::Value)
            o.white_mode = *m;
        else {
            o.white_mode = WhiteMode::Value;
            o.white = *v.num("--white");
        }
    }
    if (v.flag("--per-channel"))
        o.per_channel = true;
    kSaturationOption.read(v, o.saturation);
}

void reinhard_curve_options(const ReinhardOptions& o, OptionMap& out)
{
    out.put("--key", o.key_auto ? std::string("auto") : fmt_full(o.key));
    out.put("--white", o.white_mode == WhiteMode::Value ? fmt_full(o.white) : white_mode_names().name(o.white_mode));
    if (o.per_channel)
        out.put_flag("--per-channel");
    out.put(kSaturationOption.flag, fmt_full(o.saturation));
}

void reinhard_validate_curve(const ReinhardOptions& o)
{
    if (!o.key_auto)
        kKeyOption.check(o.key);
    if (o.white_mode == WhiteMode::Value)
        check_range(o.white > 0 && !std::isnan(o.white), "--white", o.white, "white > 0, or max, auto, none");
    kSaturationOption.check(o.saturation);
}

ReinhardOptions reinhard_auto_options(const SceneFacts& f, std::vector<Decision>& log)
{
    const ImageStats& s = f.stats;
    ReinhardOptions o;
    const double key = reinhard_auto_key(s.log_average, s.p1, s.p99);
    o.key_auto = true;
    log.push_back({ "key", fmt_num(key),
                    "Reinhard 2002 JGT eq. 1 from log-average " + fmt_num(s.log_average) + ", p1 " + fmt_num(s.p1)
                        + ", p99 " + fmt_num(s.p99) });
    const double scale = reinhard_scale(key, s.log_average);
    const double white = reinhard_auto_white(s.p1, s.p99);
    const bool burn = scale * s.max > white;
    if (burn)
        o.white_mode = WhiteMode::Auto;
    log.push_back({ "burn_out", burn ? "yes" : "no",
                    "scaled Lmax " + fmt_num(scale * s.max) + (burn ? " > " : " <= ") + "Lwhite " + fmt_num(white)
                        + " (JGT eq. 2)" });
    return o;
}

void reinhard_params_to_json(const ReinhardOptions& o, double delta, nlohmann::json& j)
{
    if (o.key_auto)
        j["key"] = "auto";
    else
        j["key"] = o.key;
    j["delta"] = delta;
    j["white_mode"] = white_mode_names().name(o.white_mode);
    if (o.white_mode == WhiteMode::Value)
        j["white"] = o.white;
    j["per_channel"] = o.per_channel;
    j["saturation"] = o.saturation;
}

void reinhard_params_from_json(const nlohmann::json& j, ReinhardOptions& o, double& delta)
{
    if (j.contains("key")) {
        if (j["key"].is_string())
            o.key_auto = j["key"] == "auto";
        else
            o.key = j["key"].get<double>();
    }
    delta = j.value("delta", delta);
    if (const std::optional<WhiteMode> m = white_mode_names().parse(j.value("white_mode", std::string())))
        o.white_mode = *m;
    o.white = j.value("white", o.white);
    o.per_channel = j.value("per_channel", o.per_channel);
    o.saturation = j.value("saturation", o.saturation);
}

}  // namespace otm
