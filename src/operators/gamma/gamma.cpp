#include "operators/gamma/gamma.h"

#include "operators/operator.h"
#include "operators/option.h"
#include "util/format.h"

#include <nlohmann/json.hpp>

namespace otm {

namespace {

class GammaOperator final : public ScaleOnlyOperator {
public:
    std::string name() const override { return "gamma"; }
    std::string summary() const override
    {
        return "gamma correction only, Ld = L^(1/g) (lecture; no tone compression)";
    }
    std::vector<OptionDoc> options() const override
    {
        return { kGammaOption.doc(fmt_num(kDefaultGamma)) };
    }
    bool is_display_encoding() const override { return true; }
    // g is Params::gamma, shared with `--display gamma` (read and validated with the shared options)
    ToneSetup resolve(const Params& p, const ImageStats&, const Calibration&) const override
    {
        ToneSetup t;
        t.op = this;
        t.explain = "no scaling; values above 1 clip; encoded with g = " + fmt_num(p.gamma);
        return t;
    }
    std::vector<LookDef> looks() const override
    {
        std::vector<LookDef> looks;
        for (double g : { 2.2, 1.7 }) {
            LookDef l;
            l.name = "Gamma " + fmt_num(g);
            l.id = "gamma_" + fmt_id(g);
            l.description = "Gamma correction Ld = L^(1/" + fmt_num(g)
                            + ") per channel (Jensen CSE168 'Gamma Correction'; g from 1.7 to 2.2). "
                              "Not tone mapping: no scaling, so scene values above 1 clip. Use it "
                              "only with a display colour space that does no encoding of its own (Raw).";
            l.params.op = "gamma";
            l.params.gamma = g;
            l.display_encoded = true;
            looks.push_back(l);
        }
        return looks;
    }
    // Per-channel L^(1/g); negatives clamp
    LookPackage package(const LookDef& look) const override
    {
        PackStep e = pack_step(PackStep::Kind::Exponent);
        e.value = 1.0 / look.params.gamma;
        return { { e } };
    }
    void params_to_json(const Params& p, nlohmann::json& j) const override { j["gamma"] = p.gamma; }
    void params_from_json(const nlohmann::json& j, Params& p) const override { p.gamma = j.value("gamma", p.gamma); }
};

}  // namespace

const Operator& gamma_operator()
{
    static const GammaOperator op;
    return op;
}

}  // namespace otm
