#include "ocio_tonemap/auto.h"

#include "engine/calibration.h"
#include "operators/reinhard/reinhard.h"
#include "util/format.h"

#include <cmath>
#include <sstream>

namespace otm {

namespace {
std::string jstr(const std::string& s)
{
    std::string o = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\')
            o += '\\';
        o += c;
    }
    return o + "\"";
}
std::string jnum(double v) { return std::isfinite(v) ? fmt_full(v) : "null"; }
}  // namespace

Recommendation recommend(const Image& img, std::optional<double> nits, double delta, int nthreads)
{
    Recommendation r;
    const Vec3 w = luminance_weights(img.chromaticities);
    StatsOptions so;
    so.delta = delta;
    so.nthreads = nthreads;
    r.stats = compute_stats(img, w, so);
    r.calibration = resolve_calibration(img, nits);
    r.la_nits = r.stats.log_average * r.calibration.nits_per_unit;
    r.vision = vision_class(r.la_nits);
    r.auto_key = reinhard_auto_key(r.stats.log_average, r.stats.p1, r.stats.p99);
    const ImageStats& s = r.stats;

    // Night
    r.night = r.vision != VisionClass::Photopic;
    r.decisions.push_back({ "night", r.night ? "yes" : "no",
                            "La = " + fmt_num(r.la_nits) + " cd/m^2 (" + r.calibration.source + ") is "
                                + vision_class_name(r.vision) + (r.night ? ": below" : ": at or above")
                                + " the CIE 191:2010 photopic limit " + fmt_num(kMesopicHigh) + " cd/m^2" });

    // Tone curve
    const double orders = (s.p1 > 0 && s.p999 > s.p1) ? std::log10(s.p999 / s.p1) : 0.0;
    Params& p = r.params;
    p.delta = delta;
    if (r.night) {
        p.op = OperatorId::Night;
        p.key_auto = true;
        r.decisions.push_back({ "tone_curve", "night",
                                "the night model, then the photographic curve with the automatic key" });
    } else if (orders <= kLdrOrders) {
        p.op = OperatorId::Normalize;
        r.decisions.push_back({ "tone_curve", "normalize",
                                "robust range p1..p99.9 is " + fmt_num(orders) + " orders <= " + fmt_num(kLdrOrders)
                                    + ": normalisation keeps every level" });
    } else {
        p.op = OperatorId::Reinhard;
        p.key_auto = true;
        r.decisions.push_back({ "tone_curve", "photographic",
                                "robust range p1..p99.9 is " + fmt_num(orders) + " orders > " + fmt_num(kLdrOrders) });
    }
    r.decisions.push_back({ "key", fmt_num(r.auto_key),
                            "Reinhard 2002 JGT eq. 1 from log-average " + fmt_num(s.log_average) + ", p1 " + fmt_num(s.p1)
                                + ", p99 " + fmt_num(s.p99) + (p.op == OperatorId::Normalize ? " (not used)" : "") });

    // Burn-out
    if (p.op != OperatorId::Normalize) {
        const double scale = reinhard_scale(r.auto_key, s.log_average);
        const double white = reinhard_auto_white(s.p1, s.p99);
        const bool burn = scale * s.max > white;
        if (burn)
            p.white_mode = WhiteMode::Auto;
        r.decisions.push_back({ "burn_out", burn ? "yes" : "no",
                                "scaled Lmax " + fmt_num(scale * s.max) + (burn ? " > " : " <= ") + "Lwhite "
                                    + fmt_num(white) + " (JGT eq. 2)" });
    } else {
        r.decisions.push_back({ "burn_out", "no", "normalisation maps Lmax to white" });
    }

    // Bloom: what does the chosen curve map to display white?
    r.setup = p.op == OperatorId::Night ? resolve_night(p, img, s, r.calibration, nthreads)
                                        : resolve_setup(p, s, r.calibration);
    const ToneSetup& t = r.setup;
    const double white_scene = inverse_tone_curve(t.curve, 1.0, t.white) / t.scale;
    r.bloom = std::isfinite(white_scene) && s.max > kBloomOverWhite * white_scene;
    const double diag = std::hypot(double(img.width), double(img.height));
    r.bloom_options.radius = std::max(2.0, std::round(kBloomRadiusFraction * diag));
    r.bloom_options.threshold = 1.0;
    r.bloom_options.mix = 1.0;
    r.decisions.push_back({ "bloom", r.bloom ? "yes" : "no",
                            std::isfinite(white_scene)
                                ? "Lmax " + fmt_num(s.max) + (r.bloom ? " > " : " <= ") + fmt_num(kBloomOverWhite)
                                      + " x display white " + fmt_num(white_scene)
                                      + (r.bloom ? "; radius " + fmt_num(r.bloom_options.radius) + " px (1 % of the diagonal)" : "")
                                : std::string("the curve never reaches display white: nothing to bloom") });
    return r;
}

std::string Recommendation::json() const
{
    std::ostringstream j;
    j << "{\n  \"statistics\": {";
    j << "\"width\": " << stats.width << ", \"height\": " << stats.height << ", \"log_average\": " << jnum(stats.log_average)
      << ", \"min\": " << jnum(stats.min) << ", \"max\": " << jnum(stats.max) << ", \"p1\": " << jnum(stats.p1)
      << ", \"p50\": " << jnum(stats.p50) << ", \"p99\": " << jnum(stats.p99) << ", \"p99_9\": " << jnum(stats.p999)
      << ", \"dynamic_range_stops\": " << jnum(stats.dynamic_range_stops()) << ", \"nan_count\": " << stats.nan_count
      << ", \"inf_count\": " << stats.inf_count << ", \"nonpositive_count\": " << stats.nonpositive_count << "},\n";
    j << "  \"calibration\": {\"nits_per_unit\": " << jnum(calibration.nits_per_unit) << ", \"source\": "
      << jstr(calibration.source) << "},\n";
    j << "  \"adaptation_nits\": " << jnum(la_nits) << ",\n  \"vision\": " << jstr(vision_class_name(vision)) << ",\n";
    j << "  \"auto_key\": " << jnum(auto_key) << ",\n  \"decisions\": [\n";
    for (size_t i = 0; i < decisions.size(); ++i)
        j << "    {\"name\": " << jstr(decisions[i].name) << ", \"value\": " << jstr(decisions[i].value)
          << ", \"reason\": " << jstr(decisions[i].reason) << "}" << (i + 1 < decisions.size() ? ",\n" : "\n");
    j << "  ],\n  \"operator\": " << jstr(operator_info(params.op).name) << ",\n  \"bloom\": " << (bloom ? "true" : "false")
      << ",\n  \"night\": " << (night ? "true" : "false") << "\n}\n";
    return j.str();
}

}  // namespace otm
