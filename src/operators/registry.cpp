#include "operators/registry.h"

#include "operators/option.h"

#include "core/encoding.h"
#include "core/image.h"
#include "core/units.h"
#include "operators/kernel.h"
#include "util/format.h"

#include <OpenImageIO/strutil.h>

#include <algorithm>
#include <cmath>

namespace otm {

// One line per operator (each defined in operators/<name>/)
const Operator& gamma_operator();
const Operator& normalize_operator();
const Operator& ward94_operator();
const Operator& reinhard_operator();
const Operator& night_operator();
const Operator& drago_operator();
const Operator& fattal_operator();
const Operator& ward97_operator();

const std::vector<const Operator*>& operators()
{
    static const std::vector<const Operator*> ops = { &gamma_operator(), &normalize_operator(), &ward94_operator(),
                                                      &reinhard_operator(), &night_operator(),
                                                      &drago_operator(), &fattal_operator(), &ward97_operator() };
    return ops;
}

const Operator& default_operator() { return operator_info(Params{}.op); }

const Operator& operator_info(const std::string& name)
{
    if (const Operator* op = find_operator(name))
        return *op;
    throw Error("internal: operator '" + name + "' is not registered");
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

void set_options(const OptionValues& v, Params& p)
{
    kGammaOption.read(v, p.gamma);
    kDeltaOption.read(v, p.delta);
    kNitsPerUnitOption.read(v, p.nits_per_unit);
    kFovOption.read(v, p.fov_degrees);
    if (v.flag("--local"))
        p.local = true;
    operator_info(p.op).set_options(v, p);
}

OptionMap options_of(const Params& p)
{
    OptionMap m;
    m.put(kGammaOption.flag, fmt_full(p.gamma));
    m.put(kDeltaOption.flag, fmt_full(p.delta));
    if (p.nits_per_unit)
        m.put(kNitsPerUnitOption.flag, fmt_full(*p.nits_per_unit));
    m.put(kFovOption.flag, fmt_full(p.fov_degrees));
    if (p.local)
        m.put_flag("--local");
    operator_info(p.op).own_options(p, m);
    return m;
}

void validate(const Params& p)
{
    // The shared options
    kGammaOption.check(p.gamma);
    kDeltaOption.check(p.delta);
    if (p.nits_per_unit)
        kNitsPerUnitOption.check(*p.nits_per_unit);
    kFovOption.check(p.fov_degrees);
    // The operator's own, then whether it has the local step
    const Operator& op = operator_info(p.op);
    op.validate(p);
    if (p.local && !op.has_local()) {
        std::vector<std::string> local;
        for (const Operator* o : operators())
            if (o->has_local())
                local.push_back("--operator " + o->name());
        throw Error("--local: operator '" + op.name() + "' has no local variant; expected "
                    + OIIO::Strutil::join(local, " or "));
    }
}

Params make_params(const std::string& name, const OptionMap& v)
{
    const Operator* op = find_operator(name);
    if (!op)
        throw Error("operator: unknown operator '" + name + "'");
    Params p = op->defaults();
    set_options(v, p);
    validate(p);
    refuse_unread_options(v, v.read(), name);
    return p;
}

void refuse_unread_options(const OptionValues& v, const std::vector<std::string>& read, const std::string& op)
{
    for (const Operator* o : operators())
        for (const OptionDoc& d : o->options()) {
            const std::string& flag = d.flag;
            if (d.note || !(v.text(flag) || v.given(flag)) || std::find(read.begin(), read.end(), flag) != read.end())
                continue;
            std::vector<std::string> owners;
            for (const Operator* other : operators())
                for (const OptionDoc& od : other->options())
                    if (!od.note && od.flag == flag)
                        owners.push_back(other->name());
            throw Error(flag + ": not an option of operator '" + op + "'; it is " + OIIO::Strutil::join(owners, " and ")
                        + "'s");
        }
}

StatsOptions stats_options(const Params& p, int nthreads)
{
    StatsOptions so;
    so.delta = p.delta;
    operator_info(p.op).request_statistics(p, so);
    so.nthreads = nthreads;
    return so;
}

// --- Params and OptionValues (operator.h) ---

void Params::wrong_own(const char* held, const char* wanted)
{
    throw Error(std::string("internal: the parameters hold the options of type ") + held + ", not " + wanted
                + " (Params::op was changed after its options were set)");
}

void OptionValues::mark(const std::string& flag) const
{
    if (std::find(read_.begin(), read_.end(), flag) == read_.end())
        read_.push_back(flag);
}

std::optional<std::string> OptionValues::str(const std::string& flag) const
{
    mark(flag);
    return text(flag);
}

bool OptionValues::flag(const std::string& flag) const
{
    mark(flag);
    return given(flag);
}

std::optional<double> OptionValues::num(const std::string& flag) const
{
    const auto s = str(flag);
    if (!s)
        return std::nullopt;
    return parse_number(flag, *s);
}

void OptionValues::set(const std::string& flag, double& field) const
{
    if (const auto v = num(flag))
        field = *v;
}

void OptionValues::set(const std::string& flag, std::optional<double>& field) const
{
    if (const auto v = num(flag))
        field = *v;
}

void OptionValues::set(const std::string& flag, int& field) const
{
    if (const auto v = integer(flag))
        field = *v;
}

std::optional<int> OptionValues::integer(const std::string& flag) const
{
    const auto s = str(flag);
    if (!s)
        return std::nullopt;
    return parse_integer(flag, *s);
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

std::string Operator::local_luminance(const Params&, const ToneSetup&, const ImageStats&, const Calibration&,
                                     const std::vector<double>&, int, int, std::vector<double>&,
                                     std::vector<uint8_t>*, int) const
{
    throw Error("--local: operator '" + name() + "' has no local variant");
}

double ScaleOnlyOperator::curve(const ToneSetup&, double L) const { return L > 0 ? L : 0.0; }

double ScaleOnlyOperator::inverse_curve(const ToneSetup&, double Ld) const { return Ld > 0 ? Ld : 0.0; }

bool Operator::luminance_ratio_setup(const ToneSetup& t) { return !t.per_channel && t.saturation == 1.0; }

bool Operator::fast_block(const ToneSetup&, const KernelArgs&, const float*, float*, int, uint32_t*) const
{
    throw Error("internal: operator '" + name() + "' claims a fast path but gives no kernel (fast_block)");
}

bool ScaleOnlyOperator::fast_block(const ToneSetup& t, const KernelArgs& a, const float* in, float* out, int n,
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

void pack_luminance_curve(LookPackage& pk, PackStep lut, std::function<double(double)> f)
{
    lut.kind = PackStep::Kind::HalfLut;
    lut.lut = [f = std::move(f)](float v, float o[3]) {
        o[0] = o[1] = std::isfinite(v) ? v : 0.0f;
        o[2] = std::isnan(v) ? 0.0f : float(f(double(v)));
    };
    for (const PackStep& s : pack_to_xyY())
        pk.steps.push_back(s);
    pk.steps.push_back(std::move(lut));
    for (const PackStep& s : pack_from_xyY())
        pk.steps.push_back(s);
}

void pack_image_curve(LookPackage& pk, const LookDef& look)
{
    for (const PackStep& s : pack_to_xyY())
        pk.steps.push_back(s);
    PackStep curve = pack_step(PackStep::Kind::DynamicCurve);
    curve.id = look.id;
    pk.steps.push_back(std::move(curve));
    for (const PackStep& s : pack_from_xyY())
        pk.steps.push_back(s);
}

CurveTable curve_table(const ToneSetup& t, int max_nodes)
{
    const std::optional<Operator::CurveGrid> g = t.op ? t.op->curve_grid(t) : std::nullopt;
    if (!g || !(g->hi > g->lo) || !std::isfinite(g->lo) || !std::isfinite(g->hi) || g->intervals < 1)
        throw Error("internal: curve_table: operator '" + (t.op ? t.op->name() : std::string("(none)"))
                    + "' gives this setup no curve grid (Operator::curve_grid)");
    CurveTable c;
    const double ln2 = std::log(2.0);
    c.lo_stops = g->lo / ln2;
    c.hi_stops = g->hi / ln2;
    c.intervals = g->intervals;
    // As many steps per interval as the nodes allow (at least one), one interval more below lo
    c.per_interval = std::max(1, (max_nodes - 1) / (g->intervals + 1));
    const int m = c.per_interval, n = (g->intervals + 1) * m + 1;
    c.values.resize(size_t(n));
    for (int k = 0; k < n; ++k)
        c.values[size_t(k)] = k <= m ? t.curve(std::exp2(c.lo_stops) * k / m)
                                     : t.curve(std::exp2(c.lo_stops + (c.hi_stops - c.lo_stops) * (k - m) / (n - 1 - m)));
    return c;
}

std::vector<PackStep> pack_from_xyY()
{
    return { pack_step(PackStep::Kind::FromxyY), pack_matrix(invert(rgb_to_xyz(rec709_chromaticities()))) };
}

const Names<GamutPolicy>& gamut_names()
{
    static const Names<GamutPolicy> names{ { GamutPolicy::Clip, "clip" }, { GamutPolicy::Scale, "scale" },
                                           { GamutPolicy::Desaturate, "desaturate" }, { GamutPolicy::None, "none" } };
    return names;
}

namespace {
// A bound as the range texts print it: "0.05", "10000", "1e9" (not "1e+09")
std::string bound_text(double v)
{
    std::string s = fmt_num(v);
    const size_t e = s.find('e');
    if (e != std::string::npos) {
        size_t d = e + 1;
        if (d < s.size() && s[d] == '+')
            s.erase(d, 1);
        else if (d < s.size() && s[d] == '-')
            ++d;
        while (d + 1 < s.size() && s[d] == '0')
            s.erase(d, 1);
    }
    return s;
}
}  // namespace

std::string Range::interval() const
{
    return std::string(lo_open ? "(" : "[") + bound_text(lo) + ", " + bound_text(hi) + (hi_open ? ")" : "]") + unit;
}

std::string Range::inequality(const std::string& name) const
{
    return bound_text(lo) + (lo_open ? " < " : " <= ") + name + (hi_open ? " < " : " <= ") + bound_text(hi) + unit;
}

const NumberOption kGammaOption{ "--gamma", "G", "gamma", { kMinGamma, kMaxGamma }, "display exponent g" };
const NumberOption kDeltaOption{ "--delta", "D", "delta", { 0, 1, true }, "log-average offset, eq. 1" };
const NumberOption kNitsPerUnitOption{ "--nits-per-unit", "N", "nits-per-unit", { 0, 1e9, true, false, " cd/m^2" },
                                       "absolute calibration of scene value 1.0 (overrides whiteLuminance / Radiance 179)" };
const NumberOption kFovOption{ "--fov", "DEG", "fov", { 0, 180, true, true, " degrees" },
                               "horizontal field of view, for the acuity blur" };

}  // namespace otm
