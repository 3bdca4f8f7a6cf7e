#include "operators/normalize/normalize.h"

#include "operators/operator.h"
#include "util/format.h"

namespace otm {

OperatorInfo normalize_operator()
{
    OperatorInfo op;
    op.id = OperatorId::Normalize;
    op.name = "normalize";
    op.summary = "Ld = L / Lmax (lecture, 'Normalizing the Intensities'); low dynamic range only";
    op.options = { { "--max-percentile P", fmt_num(kDefaultMaxPercentile), "(0, 100]",
                     "Lmax is this percentile of positive luminance; 100 = true maximum" } };
    op.setup = [](const Params& p, const ImageStats& s, const Calibration&) {
        ToneSetup t;
        const bool true_max = p.max_percentile >= 100.0;
        const double lmax = true_max ? s.max : s.robust_max;
        t.scale = normalize_scale(lmax);
        t.explain = "Lmax = " + fmt_num(lmax) + (true_max ? " (true maximum)" : " (p" + fmt_num(s.robust_max_percentile) + ")")
                    + ", s = 1/Lmax = " + fmt_num(t.scale);
        return t;
    };
    op.looks = [] {
        LookDef l;
        l.name = "Normalize";
        l.id = "normalize";
        l.description = "Normalisation Ld = L/Lmax (Jensen CSE168 'Normalizing the Intensities'). "
                        "Lmax is a dynamic property (GradingPrimary exposure = -log2 Lmax) that the "
                        "ocio-tonemap plugin sets to the image's 99.9th-percentile luminance; without "
                        "the plugin the look assumes Lmax = 1 (identity).";
        l.params.op = OperatorId::Normalize;
        l.shape = LookShape::Scale;
        return std::vector<LookDef>{ l };
    };
    return op;
}

}  // namespace otm
