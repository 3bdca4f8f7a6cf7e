#include "plugin.h"

#include "config_builder.h"
#include "grades.h"
#include "naming.h"
#include "engine/tonemap.h"
#include "util/format.h"

#include "util/parallel.h"

#include <OpenImageIO/parallel.h>

#include <algorithm>
#include <cctype>
#include <cmath>

namespace otm::plugin {

Adaptation measure(const Image& img, const LookDef& look, std::optional<double> nits, int nthreads)
{
    Adaptation a;
    Calibration cal = resolve_calibration(img, nits ? nits : look.params.nits_per_unit);
    if (!nits && look.params.nits_per_unit)  // the look's own (its tag), not an option given
        cal.source = "the look's " + fmt_num(cal.nits_per_unit) + " cd/m^2 per unit";
    ToneResult r = otm::measure(img, look.params, cal, nthreads);
    a.stats = r.stats;
    a.calibration = r.calibration;
    a.setup = std::move(r.setup);
    a.exposure = exposure_for_scale(a.setup.scale);
    a.needed = a.setup.scale > 0 && std::isfinite(a.setup.scale) ? std::log2(a.setup.scale) : a.exposure;
    a.measured = a.stats.positive_count > 0;
    return a;
}

void check_applicable(const Adaptation& a, const std::string& look)
{
    // Above +126 the clamped scale darkens the whole picture (1e-40 through Normalize would show
    // 0.0085, not 1): refused. Below -126 (a robust maximum above 8.5e37) only values beyond
    // 2^126 times the look's white clip, as they would in any float chain: kept, clamped.
    if (a.measured && !(a.needed <= kMaxDynamicStops))
        throw Error("look '" + look + "': the image needs an exposure of " + fmt_num(a.needed)
                    + " stops, beyond the " + fmt_num(kMaxDynamicStops)
                    + " a float OCIO chain applies (its luminance lies below about 1e-38): scale it first, "
                      "or use the exact engine");
}

Adaptation measure_for_host(const OCIO::ConstConfigRcPtr& config, Image img, const LookDef& look,
                            const std::string& source, std::optional<double> nits, int nthreads)
{
    // The pixels in the look's process space, converted with the config (a studio config's ACEScg)
    if (!source.empty()) {
        if (!config->getColorSpace(source.c_str()))
            throw Error("source_colorspace: '" + source + "' is not a colour space of the config");
        const OCIO::ConstLookRcPtr l = config->getLook(look.name.c_str());
        const std::string process = l && l->getProcessSpace() ? l->getProcessSpace() : names::kSceneLinear;
        if (source != process) {
            OCIO::ConstCPUProcessorRcPtr cpu =
                config->getProcessor(source.c_str(), process.c_str())->getDefaultCPUProcessor();
            OCIO::PackedImageDesc desc(img.rgba.data(), img.width, img.height, 4);
            cpu->apply(desc);
        }
    }
    Adaptation a = measure(img, look, nits, nthreads);
    if (nits)
        a.calibration.source = "nits_per_unit " + fmt_num(*nits) + " cd/m^2 (given)";
    return a;
}

std::string calibration_line(const LookDef& look, const Calibration& c)
{
    if (!c.assumed || !look.op().uses_absolute_luminance())
        return c.source;
    return c.source + ", assumed: '" + look.name + "' works in absolute luminance (cd/m^2) and nothing gave this "
           "image's calibration (nits per unit; a file's: OpenEXR whiteLuminance, Radiance 179 lm/W)";
}

void check_dynamic_stops(double stops, const std::string& what)
{
    if (!(std::fabs(stops) <= kMaxDynamicStops))
        throw Error(what + ": " + fmt_num(stops) + " is out of range; expected " + fmt_num(-kMaxDynamicStops)
                    + " <= stops <= " + fmt_num(kMaxDynamicStops)
                    + " (2^126: beyond it the float scale overflows or flushes to 0)");
}

LookProcessor::LookProcessor(OCIO::ConstConfigRcPtr config, const std::string& look, const std::string& src,
                             const std::string& dst, OCIO::OptimizationFlags flags)
    : src_(src), dst_(dst), flags_(flags), look_(recognise_look(config, look)), look_adaptive_(look_.adaptive())
{
    // Own processor per instance: no cache, so dynamic values are never shared
    auto cfg = cfg_ = own_config(config);
    // The grade in effect: the look's FileTransform that names the grades variable, resolved
    // through the config's current context, checked (a regular file: a FIFO would block OCIO)
    // and read before the processor below reads the same file
    if (look_adaptive_) {
        const GradeInEffect g = grade_in_effect(cfg, look);
        grade_path_ = g.path;
        grade_exposure_ = g.exposure;
        curve_ = has_curve_grade(look_);
        if (curve_)
            file_look_ = cfg->getLook(look.c_str())->createEditableCopy();  // reset_curve() puts it back
    }
    build(flags);
}

OCIO::ConfigRcPtr own_config(const OCIO::ConstConfigRcPtr& config)
{
    OCIO::ConfigRcPtr own = config->createEditableCopy();
    // OCIO 2.1.2's copy drops default_view_transform: without it a scene -> display conversion
    // takes the first view transform (in the ACES configs a tone scale, so a second one)
    own->setDefaultViewTransformName(config->getDefaultViewTransformName());
    own->setProcessorCacheFlags(OCIO::PROCESSOR_CACHE_OFF);
    return own;
}

void LookProcessor::build(OCIO::OptimizationFlags flags)
{
    auto lt = OCIO::LookTransform::Create();
    lt->setSrc(src_.c_str());
    lt->setDst(dst_.c_str());
    lt->setLooks(look_.name.c_str());
    dynamic_.reset();
    try {
        processor_ = cfg_->getProcessor(lt);
        cpu_ = processor_->getOptimizedCPUProcessor(flags);
    } catch (const OCIO::Exception& e) {
        throw Error("--look '" + look_.name + "': OpenColorIO cannot build it (" + e.what() + ")");
    }
    if (look_adaptive_ && processor_->hasDynamicProperty(OCIO::DYNAMIC_PROPERTY_GRADING_PRIMARY)) {
        try {
            auto dp = cpu_->getDynamicProperty(OCIO::DYNAMIC_PROPERTY_GRADING_PRIMARY);
            dynamic_ = OCIO::DynamicPropertyValue::AsGradingPrimary(dp);
        } catch (const OCIO::Exception&) {
            dynamic_.reset();  // stripped by the optimisation flags
        }
    }
}

double replace_curve(const OCIO::ConfigRcPtr& cfg, const LookDef& look_def, const ToneSetup& t, int nodes)
{
    // The look with its curve file replaced by the curve of t, in the config
    const OCIO::ConstLookRcPtr look = cfg->getLook(look_def.name.c_str());
    auto group = look ? OCIO::DynamicPtrCast<const OCIO::GroupTransform>(look->getTransform()) : nullptr;
    if (!group)
        throw Error("--look '" + look_def.name + "': its transform is not a group with a curve file");
    auto edited = OCIO::GroupTransform::Create();
    bool replaced = false;
    const std::string file = curve_grade_file(look_def);
    const std::string curve_id = grade_transform_id(file);
    for (int i = 0; i < group->getNumTransforms(); ++i) {
        OCIO::ConstTransformRcPtr child = group->getTransform(i);
        // The curve file, or the curve an earlier call put in its place (a group of the file's id)
        const auto f = OCIO::DynamicPtrCast<const OCIO::FileTransform>(child);
        const auto c = OCIO::DynamicPtrCast<const OCIO::GroupTransform>(child);
        const std::string src = f ? f->getSrc() : "";
        if ((f && ends_with(src, file))
            || (c && std::string(c->getFormatMetadata().getID()) == curve_id)) {
            edited->appendTransform(
                curve_grade_transform(look_def, t, nodes, "The plugin's curve of look '" + look_def.name + "'"));
            replaced = true;
        } else {
            edited->appendTransform(child->createEditableCopy());
        }
    }
    if (!replaced)
        throw Error("--look '" + look_def.name + "': the look reads no " + file
                    + " (is the config one ocio-tonemap generated?)");
    auto l = look->createEditableCopy();
    l->setTransform(edited);
    cfg->addLook(l);
    // The curve's top: where +Inf pixels go, when above the half maximum
    const std::optional<Operator::CurveGrid> grid = look_def.op().curve_grid(t);
    return std::max(65504.0, grid ? 2.0 * std::exp(grid->hi) : 0.0);
}

std::string api_message(const std::string& message)
{
    // A leading flag, "--name: " or "--name '": its name alone
    if (message.rfind("--", 0) != 0)
        return message;
    size_t i = 2;
    while (i < message.size() && (std::islower(static_cast<unsigned char>(message[i])) || message[i] == '-'))
        ++i;
    if (i == 2 || (message.compare(i, 2, ": ") != 0 && message.compare(i, 2, " '") != 0))
        return message;
    // The API's name of the same setting: --adapt-down -> adapt_down, --write-grades -> write_grades,
    // also where the range names it ("expected 0 < nits-per-unit <= 1e9" -> "nits_per_unit")
    const std::string flag = message.substr(2, i - 2);
    std::string name = flag;
    std::replace(name.begin(), name.end(), '-', '_');
    std::string rest = message.substr(i);
    if (name != flag)
        for (size_t at = rest.find(" " + flag + " "); at != std::string::npos; at = rest.find(" " + flag + " ", at))
            rest.replace(at + 1, flag.size(), name);
    return name + rest;
}

void LookProcessor::set_curve(const ToneSetup& t)
{
    if (!curve_)
        throw Error("--look '" + look_.name + "': the look has no per-image curve");
    // A config of its own first: a copy of this LookProcessor keeps the curve it had
    cfg_ = own_config(cfg_);
    white_L_ = replace_curve(cfg_, look_, t, kPluginCurveNodes);
    rebuild();
}

void LookProcessor::reset_curve()
{
    if (!curve_)
        return;
    cfg_ = own_config(cfg_);
    cfg_->addLook(file_look_);
    white_L_ = 65504.0;
    rebuild();
}

void LookProcessor::rebuild()
{
    const double value = dynamic_value();
    build(flags_);
    if (dynamic_) {
        OCIO::GradingPrimary v = dynamic_->getValue();
        v.m_exposure.m_master = value;
        dynamic_->setValue(v);
    }
}

void LookProcessor::set_exposure(double stops)
{
    if (!dynamic_)
        throw Error("--look '" + look_.name
                    + "': the processor has no dynamic exposure (a gamma look, or optimisation flags such as "
                      "OPTIMIZATION_DRAFT / OCIO_OPTIMIZATION_FLAGS stripped it)");
    check_dynamic_stops(stops, "--look '" + look_.name + "': exposure");
    OCIO::GradingPrimary v = dynamic_->getValue();
    v.m_exposure.m_master = dynamic_value_for(stops, grade_exposure_);  // the grade, then this: `stops` in all
    dynamic_->setValue(v);
}

double LookProcessor::dynamic_value() const { return dynamic_ ? dynamic_->getValue().m_exposure.m_master : 0.0; }

void set_dynamic_exposure(OCIO::DynamicPropertyRcPtr dp, double stops)
{
    const auto gp = OCIO::DynamicPropertyValue::AsGradingPrimary(dp);
    if (!gp)
        throw Error("internal: the dynamic property is not a GradingPrimary");
    check_dynamic_stops(stops, "stops");
    OCIO::GradingPrimary v = gp->getValue();
    v.m_exposure.m_master = stops;
    gp->setValue(v);
}

double LookProcessor::exposure() const { return grade_exposure_ + dynamic_value(); }

Adaptation LookProcessor::adapt(const Image& img, std::optional<double> nits, int nthreads)
{
    if (!look_adaptive_) {
        Adaptation a;
        a.setup.explain = "gamma look: nothing to measure";
        return a;
    }
    Adaptation a = measure(img, look_, nits, nthreads);
    check_applicable(a, look_.name);
    if (curve_ && a.measured)
        set_curve(a.setup);
    else if (curve_)
        reset_curve();  // nothing measured: the grade's curve, as the grade's exposure
    set_exposure(a.measured ? a.exposure : grade_exposure_);  // nothing measured: the grade alone
    return a;
}

void LookProcessor::clip_to_display(Image& img, GamutPolicy gamut)
{
    if (gamut == GamutPolicy::None)
        return;
    for (size_t i = 0; i < img.pixel_count(); ++i)
        for (int c = 0; c < 3; ++c) {
            float& v = img.pixel(i)[c];
            v = std::isnan(v) ? 0.0f : std::clamp(v, 0.0f, 1.0f);
        }
}

void LookProcessor::apply(Image& img, int nthreads, bool sanitize) const
{
    constexpr int64_t kBand = 32;
    const int64_t bands = (img.height + kBand - 1) / kBand;
    // 65504 (half max) after the look's scale: the top of every LUT, display white
    const float white = float(std::min(white_L_ / std::exp2(exposure()), 3.0e38));
    OIIO::parallel_for(int64_t(0), bands, [&](int64_t b) {
        const int y0 = int(b * kBand), rows = int(std::min<int64_t>(kBand, img.height - y0));
        if (sanitize)
            for (size_t i = size_t(y0) * img.width; i < size_t(y0 + rows) * img.width; ++i) {
                float* p = img.pixel(i);
                if (p[0] == INFINITY || p[1] == INFINITY || p[2] == INFINITY) {
                    p[0] = p[1] = p[2] = white;
                    continue;
                }
                for (int c = 0; c < 3; ++c)
                    p[c] = p[c] > 0.0f ? p[c] : 0.0f;  // NaN, -Inf, negatives
            }
        OCIO::PackedImageDesc desc(img.pixel(size_t(y0) * img.width), img.width, rows, 4);
        cpu_->apply(desc);
        // The float xyY round trip of saturated primaries leaves values of -1e-7: clamp at 0
        if (sanitize)
            for (size_t i = size_t(y0) * img.width; i < size_t(y0 + rows) * img.width; ++i) {
                float* p = img.pixel(i);
                for (int c = 0; c < 3; ++c)
                    p[c] = p[c] > 0.0f ? p[c] : 0.0f;
            }
    }, par(nthreads));
}

}  // namespace otm::plugin
