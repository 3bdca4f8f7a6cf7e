#include "operators/reinhard/reinhard.h"

#include "operators/operator.h"
#include "util/format.h"

namespace otm {

OperatorInfo reinhard_operator()
{
    OperatorInfo op;
    op.id = OperatorId::Reinhard;
    op.name = "reinhard";
    op.summary = "Reinhard et al. 2002 photographic operator, global, eq. 1-4 (SIGGRAPH)";
    op.options = {
        { "--key A|auto", fmt_num(kDefaultKey), "(0, 1]", "key a; auto = Reinhard 2002 JGT eq. 1 on p1/p99" },
        { "--delta D", fmt_num(kDefaultDelta), "(0, 1]", "log-average offset, eq. 1" },
        { "--white W|max|auto|none", "none", "W > 0", "Lwhite of eq. 4 in scaled units; max = max scaled L (pfstools); auto = JGT eq. 2" },
        { "--per-channel", "off", "", "apply the curve to R, G, B instead of luminance" },
        { "--saturation S", "1", "[0, 2]", "colour exponent, Cd = (Cw/Lw)^S Ld" },
    };
    op.setup = [](const Params& p, const ImageStats& s, const Calibration&) {
        ToneSetup t;
        const double key = p.key_auto ? reinhard_auto_key(s.log_average, s.p1, s.p99) : p.key;
        t.scale = reinhard_scale(key, s.log_average);
        t.curve = Curve::Reinhard;
        t.per_channel = p.per_channel;
        t.saturation = p.saturation;
        switch (p.white_mode) {
        case WhiteMode::None: t.white = kInf; break;
        case WhiteMode::Value: t.white = p.white; break;
        case WhiteMode::Max: t.white = s.max > 0 ? t.scale * s.max : kInf; break;
        case WhiteMode::Auto: t.white = reinhard_auto_white(s.p1, s.p99); break;
        }
        t.explain = "log-average " + fmt_num(s.log_average) + " (delta " + fmt_num(s.delta) + "), key "
                    + fmt_num(key) + (p.key_auto ? " (JGT auto)" : "") + ", s = key/log-average = "
                    + fmt_num(t.scale) + ", Lwhite = " + fmt_num(t.white);
        return t;
    };
    op.looks = [] {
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
            l.params.op = OperatorId::Reinhard;
            l.params.key = key;
            l.params.white_mode = std::isinf(white) ? WhiteMode::None : WhiteMode::Value;
            l.params.white = white;
            l.params.per_channel = per_channel;
            l.shape = per_channel ? LookShape::ScaleRgbCurve : LookShape::ScaleLuminanceCurve;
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
             "to R, G and B separately, a common variant: Cd = Cs/(1+Cs) with Cs = (a/L~w) Cw, key 0.18. Desaturates bright colours toward "
             "white instead of keeping chromaticity.",
             kDefaultKey, kInf, true);
        return looks;
    };
    return op;
}

}  // namespace otm
