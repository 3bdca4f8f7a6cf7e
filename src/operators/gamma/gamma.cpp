#include "operators/gamma/gamma.h"

#include "operators/operator.h"
#include "util/format.h"

namespace otm {

OperatorInfo gamma_operator()
{
    OperatorInfo op;
    op.id = OperatorId::Gamma;
    op.name = "gamma";
    op.summary = "gamma correction only, Ld = L^(1/g) (lecture; no tone compression)";
    op.options = { { "--gamma G", fmt_num(kDefaultGamma), "[1, 3]", "display exponent g" } };
    op.setup = [](const Params& p, const ImageStats&, const Calibration&) {
        ToneSetup t;
        t.explain = "no scaling; values above 1 clip; encoded with g = " + fmt_num(p.gamma);
        return t;
    };
    op.looks = [] {
        std::vector<LookDef> looks;
        for (double g : { 2.2, 1.7 }) {
            LookDef l;
            l.name = "Gamma " + fmt_num(g);
            l.id = "gamma_" + fmt_id(g);
            l.description = "Gamma correction Ld = L^(1/" + fmt_num(g)
                            + ") per channel (Jensen CSE168 'Gamma Correction'; g from 1.7 to 2.2). "
                              "Not tone mapping: no scaling, so scene values above 1 clip. Use it "
                              "only with a display colour space that does no encoding of its own (Raw).";
            l.params.op = OperatorId::Gamma;
            l.params.gamma = g;
            l.shape = LookShape::Exponent;
            looks.push_back(l);
        }
        return looks;
    };
    return op;
}

}  // namespace otm
