#include "operators/night/night.h"

#include "operators/operator.h"
#include "operators/reinhard/reinhard.h"
#include "util/format.h"

namespace otm {

OperatorInfo reinhard_operator();

OperatorInfo night_operator()
{
    OperatorInfo op;
    op.id = OperatorId::Night;
    op.name = "night";
    op.summary = "night rendering: scotopic V (Larson 1997), blue shift and mesopic blend (Jensen 2000, "
                 "Thompson 2002), then the photographic curve";
    op.options = {
        { "--night-weight W", "from La", "[0, 1]", "photopic weight of the mesopic blend (1 = identity)" },
        { "--night-noise S", "0 (off)", "[0, 1]", "seeded luminance noise, std. dev. relative" },
        { "--seed N", "1", "", "noise seed" },
        { "--fov DEG", "60", "(0, 180)", "horizontal field of view, for the acuity blur" },
        { "--no-acuity", "", "", "skip the acuity blur" },
        { "--key, --delta, --white", "as reinhard", "", "the curve after the night map" },
    };
    // The curve is Reinhard's, on the night-mapped image's statistics; the engine adds the
    // night map and La (engine/tonemap.cpp, which measures the photopic image first)
    op.setup = [](const Params& p, const ImageStats& s, const Calibration& cal) {
        ToneSetup t = reinhard_operator().setup(p, s, cal);
        t.night = true;
        // resolve_night() replaces La and w with the photopic image's; alone, s is the scene's
        t.adaptation_nits = s.log_average * cal.nits_per_unit;
        t.night_weight = p.night_weight ? *p.night_weight : mesopic_weight(t.adaptation_nits);
        return t;
    };
    op.looks = [] {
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
        l.params.op = OperatorId::Night;
        l.params.night_weight = 0.0;
        l.params.night_acuity = false;
        l.shape = LookShape::NightScotopicCurve;
        return std::vector<LookDef>{ l };
    };
    return op;
}

}  // namespace otm
