#include "ocio_tonemap/registry.h"

#include "ocio_tonemap/image.h"
#include "ocio_tonemap/units.h"
#include "operators/kernel.h"
#include "util/format.h"

#include <cmath>

namespace otm {

// One line per operator (each defined in operators/<name>/)
const Operator& gamma_operator();
const Operator& normalize_operator();
const Operator& ward94_operator();
const Operator& reinhard_operator();
const Operator& night_operator();

const std::vector<const Operator*>& operators()
{
    static const std::vector<const Operator*> ops = { &gamma_operator(), &normalize_operator(), &ward94_operator(),
                                                      &reinhard_operator(), &night_operator() };
    return ops;
}

const Operator& default_operator() { return operator_info(Params{}.op); }

const Operator& operator_info(OperatorId id)
{
    for (const Operator* op : operators())
        if (op->id() == id)
            return *op;
    throw Error("internal: operator id not registered");
}

const Operator* find_operator(const std::string& name)
{
    for (const Operator* op : operators())
        if (op->name() == name)
            return op;
    return nullptr;
}

const std::vector<LookDef>& all_looks()
{
    static const std::vector<LookDef> looks = [] {
        std::vector<LookDef> v;
        for (const Operator* op : operators())
            for (auto& l : op->looks())
                v.push_back(std::move(l));
        return v;
    }();
    return looks;
}

const LookDef& find_look(const std::string& name)
{
    for (const LookDef& l : all_looks())
        if (l.name == name)
            return l;
    std::vector<std::string> names;
    for (const LookDef& l : all_looks())
        names.push_back(l.name);
    throw Error("--look: unknown look '" + name + "'; expected one of " + quoted_list(names));
}

void validate(const Params& p)
{
    for (const Operator* op : operators())
        op->validate(p);
}

StatsOptions stats_options(const Params& p, int nthreads)
{
    StatsOptions so;
    so.delta = p.delta;
    so.robust_max_percentile = p.max_percentile;
    so.percentiles = operator_info(p.op).needs_percentiles(p);
    so.nthreads = nthreads;
    return so;
}

ToneSetup resolve_setup(const Params& p, const Image& img, const ImageStats& stats, const Calibration& cal, int nthreads)
{
    ToneSetup t = operator_info(p.op).resolve_image(p, img, stats, cal, nthreads);
    t.gamut = p.gamut;
    return t;
}

ToneSetup resolve_setup(const Params& p, const ImageStats& stats, const Calibration& cal)
{
    ToneSetup t = operator_info(p.op).resolve(p, stats, cal);
    t.gamut = p.gamut;
    return t;
}

// --- the Operator defaults and the shared pieces of operator.h / package.h ---

ToneSetup Operator::resolve_image(const Params& p, const Image&, const ImageStats& stats, const Calibration& cal,
                                  int) const
{
    return resolve(p, stats, cal);
}

double Operator::curve(const ToneSetup&, double L) const { return L > 0 ? L : 0.0; }

double Operator::inverse_curve(const ToneSetup&, double Ld) const { return Ld > 0 ? Ld : 0.0; }

bool Operator::has_fast_path(const ToneSetup& t) const { return !t.per_channel && t.saturation == 1.0; }

bool Operator::fast_block(const ToneSetup& t, const KernelArgs& a, const float* in, float* out, int n,
                          uint32_t* big) const
{
    const float s = float(t.scale);
    return ratio_block(in, out, n, a, big, [s](float) { return s; }, s);
}

double ToneSetup::curve(double L) const { return op ? op->curve(*this, L) : (L > 0 ? L : 0.0); }

double ToneSetup::inverse_curve(double Ld) const { return op ? op->inverse_curve(*this, Ld) : (Ld > 0 ? Ld : 0.0); }

const Operator& LookDef::op() const { return operator_info(params.op); }

LookPackage LookDef::package() const { return op().package(*this); }

bool LookDef::adaptive() const
{
    for (const PackStep& s : package().steps)
        if (s.kind == PackStep::Kind::DynamicScale)
            return true;
    return false;
}

ImageStats reference_stats()
{
    ImageStats s;
    s.width = s.height = 1;
    s.pixel_count = s.finite_count = s.positive_count = 1;
    s.log_average = 0.18;
    s.min = s.p1 = s.p50 = 0.18;
    s.max = s.p99 = s.p999 = s.robust_max = 1.0;
    s.delta = kDefaultDelta;
    return s;
}

Calibration reference_calibration() { return { kDefaultNitsPerUnit, "default --nits-per-unit" }; }

void check_range(bool ok, const std::string& flag, double v, const std::string& range)
{
    if (!ok)
        throw Error(flag + ": " + fmt_num(v) + " is out of range; expected " + range);
}

double exposure_for_scale(double s)
{
    if (!(s > 0) || !std::isfinite(s))
        return 0.0;
    return std::clamp(std::log2(s), -126.0, 126.0);
}

PackStep pack_step(PackStep::Kind k)
{
    PackStep s;
    s.kind = k;
    return s;
}

PackStep pack_matrix(const Mat3& m, const Vec3& offset)
{
    PackStep s = pack_step(PackStep::Kind::Matrix);
    s.matrix = m;
    s.offset = offset;
    return s;
}

PackStep pack_dynamic_scale(const LookDef& look)
{
    PackStep s = pack_step(PackStep::Kind::DynamicScale);
    s.id = look.id;
    s.value = exposure_for_scale(look.op().resolve(look.params, reference_stats(), reference_calibration()).scale);
    return s;
}

std::vector<PackStep> pack_to_xyY()
{
    return { pack_matrix(rgb_to_xyz(rec709_chromaticities())), pack_step(PackStep::Kind::ToxyY) };
}

std::vector<PackStep> pack_from_xyY()
{
    return { pack_step(PackStep::Kind::FromxyY), pack_matrix(invert(rgb_to_xyz(rec709_chromaticities()))) };
}

}  // namespace otm
