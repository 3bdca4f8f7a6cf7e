#include "operators/ward94/ward94.h"

#include "operators/operator.h"
#include "util/format.h"

namespace otm {

OperatorInfo ward94_operator()
{
    OperatorInfo op;
    op.id = OperatorId::Ward94;
    op.name = "ward94";
    op.summary = "Ward 1994 contrast-based scale factor m, Ld = m Lw (Graphics Gems IV)";
    op.options = {
        { "--ld-max N", fmt_num(kDefaultLdMax), "(0, 10000] cd/m^2", "display maximum luminance; Lda = Ld_max/2" },
        { "--nits-per-unit N", "file, else " + fmt_num(kDefaultNitsPerUnit), "(0, 1e9] cd/m^2",
          "absolute calibration of scene value 1.0 (overrides whiteLuminance / Radiance 179)" },
    };
    op.setup = [](const Params& p, const ImageStats& s, const Calibration& cal) {
        ToneSetup t;
        const double lwa = s.log_average * cal.nits_per_unit;  // cd/m^2
        const double m = ward94_scale_factor(lwa, p.ld_max);
        t.scale = m * cal.nits_per_unit;
        t.explain = "Lwa = " + fmt_num(lwa) + " cd/m^2 (" + cal.source + "), Ld_max = " + fmt_num(p.ld_max)
                    + " cd/m^2, m = " + fmt_num(m) + ", s = m*nits = " + fmt_num(t.scale);
        return t;
    };
    op.looks = [] {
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
        l.shape = LookShape::Scale;
        return std::vector<LookDef>{ l };
    };
    return op;
}

}  // namespace otm
