#include "operators/ward97/ward97.h"

#include "core/image.h"
#include "core/vision.h"
#include "operators/kernel.h"
#include "operators/night/acuity.h"
#include "operators/night/night.h"
#include "operators/option.h"
#include "util/error.h"
#include "util/format.h"
#include "util/parallel.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

namespace otm {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

const Names<Ward97Ceiling>& ward97_ceiling_names()
{
    static const Names<Ward97Ceiling> names{ { Ward97Ceiling::Human, "human" }, { Ward97Ceiling::Linear, "linear" } };
    return names;
}

double Ward97Display::bd_min() const { return std::log(ld_max / ld_range); }
double Ward97Display::bd_max() const { return std::log(ld_max); }

Ward97Samples ward97_samples(const Image& img, const Vec3& w, double nits, double fov_degrees, int nthreads)
{
    Ward97Samples s;
    const int W = img.width, H = img.height;
    if (W <= 0 || H <= 0)
        return s;
    // 1. The foveal grid: one-degree boxes across the horizontal field of view (pcond.c
    //    getfovimg: sqrt(hn2) / FOVDIA with hn2 = (2 tan(fov/2))^2), no finer than the pixels
    const double across = 2.0 * std::tan(0.5 * fov_degrees * kPi / 180.0) / (kWard97FovealDegrees * kPi / 180.0);
    s.boxes_x = int(std::clamp(across + 0.5, 2.0, double(std::max(W, 2))));
    s.boxes_y = int(std::clamp(across * double(H) / W + 0.5, 2.0, double(std::max(H, 2))));  // the view's vertical size
    s.boxes_x = std::min(s.boxes_x, W);
    s.boxes_y = std::min(s.boxes_y, H);
    auto lum = [&](const float* p, double& y) {
        if (!(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2])))
            return false;
        y = w[0] * std::max(double(p[0]), 0.0) + w[1] * std::max(double(p[1]), 0.0) + w[2] * std::max(double(p[2]), 0.0);
        y = std::max(y, 0.0) * nits;
        return std::isfinite(y);
    };
    // 2. Box means of Lw (pfilt -1 -b: each pixel in the one box that holds it), a row of boxes
    //    per task: each box sums its pixels in raster order whatever the thread count
    const size_t nb = size_t(s.boxes_x) * s.boxes_y;
    std::vector<double> sum(nb, 0.0);
    std::vector<uint32_t> count(nb, 0);
    const int bx = s.boxes_x, byn = s.boxes_y;
    OIIO::parallel_for(int64_t(0), int64_t(byn), [&](int64_t row) {
        // The image rows y with y * byn / H == row
        const int y0 = int((row * H + byn - 1) / byn), y1 = int(((row + 1) * H + byn - 1) / byn);
        const size_t base = size_t(row) * bx;
        for (int y = y0; y < std::min(y1, H); ++y)
            for (int x = 0; x < W; ++x) {
                double Lw;
                if (!lum(img.pixel(size_t(y) * W + x), Lw))
                    continue;
                const size_t b = base + size_t(int64_t(x) * bx / W);
                sum[b] += Lw;
                ++count[b];
            }
    }, par(nthreads));
    for (size_t b = 0; b < nb; ++b)
        if (count[b] > 0 && std::isfinite(sum[b]))
            s.boxes.push_back(sum[b] / count[b]);
    // 3. Point samples: 16 per box (at most every pixel), on a regular grid of stride k
    const double wanted = std::min(double(kWard97PointsPerBox) * double(nb), double(W) * double(H));
    s.point_stride = std::max(1, int(std::sqrt(double(W) * double(H) / wanted)));
    const int k = s.point_stride;
    for (int y = std::min(k / 2, H - 1); y < H; y += k)
        for (int x = std::min(k / 2, W - 1); x < W; x += k) {
            double Lw;
            if (lum(img.pixel(size_t(y) * W + x), Lw))
                s.points.push_back(Lw);
        }
    return s;
}

Ward97Histogram ward97_histogram(const std::vector<double>& boxes, const std::vector<double>& points)
{
    Ward97Histogram h;
    // 1. The extrema of every finite sample (pcond3.c comphist; NaN and Inf count nowhere)
    double lw_min = kInf, lw_max = 0;
    for (const auto* v : { &boxes, &points })
        for (double l : *v) {
            if (!std::isfinite(l))
                continue;
            lw_min = std::min(lw_min, l);
            lw_max = std::max(lw_max, l);
        }
    {
        double sum = 0;
        size_t n = 0;
        for (const auto* v : { &boxes, &points })
            for (double l : *v)
                if (std::isfinite(l) && l > 0)
                    sum += std::log(l), ++n;
        if (n > 0)
            h.b_mean_all = sum / double(n);
    }
    lw_max = std::min(lw_max * 1.01, kWard97LMax);
    if (!(lw_max > kWard97LMin))
        return h;  // nothing visible: no bins
    h.b_max = std::log(lw_max);
    // 2. Below LMIN the bins start at LMIN; else one bin is added below the minimum
    if (lw_min < kWard97LMin) {
        lw_min = kWard97LMin;
        h.b_min = std::log(kWard97LMin);
    } else {
        h.b_min = h.b_max - (h.b_max - std::log(lw_min)) * kWard97Bins / (kWard97Bins - 1);
        lw_min = std::exp(h.b_min);
        h.bottom_duplicated = true;
    }
    // 3. Count the boxes (weight 1), then the points with the boxes' total over their number
    double bsum = 0;
    auto add = [&](double l, double weight) {
        if (!(l >= lw_min) || !(l < lw_max))
            return;
        const double b = std::log(l);
        // (the added bottom bin holds no sample: the minimum lies on its upper edge, which
        // rounding could put below)
        const int i = std::clamp(int(kWard97Bins * (b - h.b_min) / (h.b_max - h.b_min)), h.bottom_duplicated ? 1 : 0,
                                 kWard97Bins - 1);
        h.counts[size_t(i)] += weight;
        h.total += weight;
        bsum += weight * b;
        ++h.samples;
    };
    for (double l : boxes)
        add(l, 1.0);
    const double pw = points.empty() ? 0.0 : (h.total > 0 ? h.total : 1.0) / double(points.size());
    for (double l : points)
        add(l, pw);
    if (!(h.total > 0))
        return h;
    h.b_mean = bsum / h.total;
    // 4. The duplicated bottom bin takes half of the lowest filled one (pcond's "false samples")
    if (h.bottom_duplicated) {
        h.counts[1] *= 0.5;
        h.counts[0] += h.counts[1];
    }
    return h;
}

namespace {

// P at b on the edges' cumulative distribution (pcond3.c cf, BLw's range checks)
double cumulative(const Ward97CurveView& c, double b)
{
    if (!(b > c.b_lo))
        return 0.0;
    if (!(b < c.b_hi))
        return 1.0;
    const double x = kWard97Bins * (b - c.b_lo) / (c.b_hi - c.b_lo);
    const int i = std::clamp(int(x), 0, kWard97Bins - 1);
    const double f = x - i;
    return c.P[size_t(i)] * (1.0 - f) + c.P[size_t(i) + 1] * f;
}

// P at the edges of `counts` (pcond3.c mkcumf); returns their total
double cumulate(Ward97Curve& c)
{
    double total = 0;
    for (double n : c.counts)
        total += n;
    double sum = 0;
    for (int i = 0; i < kWard97Bins; ++i) {
        c.P[size_t(i)] = total > 0 ? sum / total : 0.0;
        sum += c.counts[size_t(i)];
    }
    c.P[kWard97Bins] = 1.0;
    return total;
}

}  // namespace

double ward97_ceiling(const Ward97Curve& c, const Ward97Display& d, Ward97Ceiling ceiling, int i, double T)
{
    const double db = (c.b_hi - c.b_lo) / kWard97Bins;
    const double range = d.bd_max() - d.bd_min();
    if (ceiling == Ward97Ceiling::Linear)
        return T * db / range;
    const double b = c.b_lo + (i + 0.5) * db;
    const double Lw = std::exp(b);
    const double Ld = std::exp(d.bd_min() + cumulative(c.view(), b) * range);
    return T * db / range * (ferwerda_threshold_nits(Ld) / ferwerda_threshold_nits(Lw)) * (Lw / Ld);
}

Ward97Curve ward97_adjust(const Ward97Histogram& h, const Ward97Display& d, Ward97Ceiling ceiling)
{
    Ward97Curve c;
    c.counts = h.counts;
    c.b_avg = h.b_mean;
    c.b_lo = h.b_min;
    c.b_hi = h.b_max;
    const double range = d.bd_max() - d.bd_min();
    auto linear = [&](std::string why) {
        // Ld = k Lw, k from the display's middle brightness and the samples' log-average
        // (pcond.c mapimage); as a curve: P rises linearly over the display's range mapped back
        const double b_mid = 0.5 * (d.bd_min() + d.bd_max());
        const double b_avg = h.total > 0 ? h.b_mean : std::isfinite(h.b_mean_all) ? h.b_mean_all : b_mid;
        c.b_avg = b_avg;
        c.k = ceiling == Ward97Ceiling::Linear
                  ? std::exp(b_mid - b_avg)
                  : ferwerda_threshold_nits(std::exp(b_mid)) / ferwerda_threshold_nits(std::exp(b_avg));
        c.linear = true;
        c.black = 0.0;
        c.b_lo = d.bd_min() - std::log(c.k);
        c.b_hi = d.bd_max() - std::log(c.k);
        for (int i = 0; i <= kWard97Bins; ++i)
            c.P[size_t(i)] = double(i) / kWard97Bins;
        c.why = std::move(why) + ": linear, Ld = " + fmt_num(c.k) + " Lw";
        return c;
    };
    if (!(h.total > 0))
        return linear("no sample in [1e-07, 1e+07] cd/m^2");
    // 1. A scene whose range fits the display's needs no histogram (pcond.c check2do)
    if (h.b_max - h.b_min <= range)
        return linear("the scene's " + fmt_num((h.b_max - h.b_min) / std::log(10.0)) + " decades fit the display's "
                      + fmt_num(range / std::log(10.0)));
    // 2. Cut every bin to its ceiling until the cut is under 2.5 % of T (pcond3.c mkbrmap)
    double trimmed;
    do {
        const double T = cumulate(c);
        if (T <= h.total * kWard97Tolerance)
            return linear("the ceiling left " + fmt_num(100.0 * T / h.total) + " % of the samples after "
                          + std::to_string(c.iterations) + " passes, under 2.5 %");
        ++c.iterations;
        trimmed = 0;
        // every bin's ceiling under this pass's curve: P is not touched while the counts are cut
        for (int i = 0; i < kWard97Bins; ++i) {
            const double top = ward97_ceiling(c, d, ceiling, i, T);
            if (c.counts[size_t(i)] > top) {
                trimmed += c.counts[size_t(i)] - top;
                c.counts[size_t(i)] = top;
            }
        }
        if (!(trimmed > T * kWard97Tolerance))
            break;
    } while (true);
    // P stays the cumulative distribution the last pass cut against, before its own cut (pcond's
    // mkbrmap leaves the loop without mkcumf); `counts` hold the cut histogram
    double T = 0;
    for (double n : c.counts)
        T += n;
    c.why = "histogram of " + fmt_num((h.b_max - h.b_min) / std::log(10.0)) + " decades onto the display's "
            + fmt_num(range / std::log(10.0)) + ", " + ward97_ceiling_names().name(ceiling) + " ceiling: "
            + std::to_string(c.iterations) + (c.iterations == 1 ? " pass" : " passes") + ", " + fmt_num(100.0 * T / h.total)
            + " % of the samples kept";
    return c;
}

double ward97_display_value(const Ward97CurveView& c, const Ward97Display& d, double b)
{
    if (std::isnan(b))
        return 0.0;
    // In units of Ldmin, Ld = R^P with R = Ldmax / Ldmin, so v = (R^P - w) / (R - w) for black
    // weight w: written as expm1(P ln R) + (1 - w), which does not cancel where R^P is near w.
    // Below b_lo: the histogram's Ldmin (black), or the linear scale's k Lw continued.
    const double R = d.ld_range, w = c.black;
    const double num = b > c.b_lo ? std::expm1(cumulative(c, b) * std::log(R)) + (1.0 - w)
                                  : (1.0 - w) * std::exp(b - c.b_lo);
    return std::clamp(num / (R - w), 0.0, 1.0);
}

namespace {

const NumberOption kLdMaxOption{ "--ldmax", "CD", "ldmax", { 1e-6, 1e6, false, false, " cd/m^2" },
                                 "the display's maximum luminance Ldmax (pcond -u)", "" };
const NumberOption kLdRangeOption{ "--ldrange", "R", "ldrange", { 2, 1e6, false, false, "" },
                                   "the display's range Ldmax / Ldmin (pcond -d)", "" };

// The widest display range the float kernel serves: v = R^P / R amplifies an error in P by ln R,
// so beyond 1000 : 1 (ln R = 6.9) float's P (about 2e-7) no longer holds 2e-6 of the double
// curve, and the engine runs the double reference instead (tests/test_ward97.cpp)
constexpr double kFloatRangeLimit = 1000.0;

// The setup's nodes: [b_lo, b_hi] in ln L (L = Lw / Lwa), the black weight, then P at the 101 edges
constexpr size_t kNodeLo = 0, kNodeHi = 1, kNodeBlack = 2, kNodeP = 3, kNodeCount = kNodeP + kWard97Bins + 1;

Ward97Display display_of(const Params& p)
{
    const Ward97Options& o = p.own<Ward97Options>();
    return { o.ld_max, o.ld_range };
}

// The curve of the setup's nodes, in ln L, read in place (a setup without them: all black)
Ward97CurveView curve_of(const ToneSetup& t)
{
    static const std::array<double, kWard97Bins + 1> none{};
    if (t.nodes.size() != kNodeCount)
        return { 0, 0, 1, none.data() };
    return { t.nodes[kNodeLo], t.nodes[kNodeHi], t.nodes[kNodeBlack], t.nodes.data() + kNodeP };
}

class Ward97Operator final : public Operator {
public:
    std::string name() const override { return "ward97"; }
    std::string summary() const override
    {
        return "Ward Larson, Rushmeier & Piatko 1997 histogram adjustment (IEEE TVCG 3(4); Radiance pcond)";
    }
    std::vector<OptionDoc> options() const override
    {
        return {
            { "--ceiling", "human|linear", "human", "",
              "the histogram's ceiling: human contrast sensitivity (Ferwerda 1996) or contrast only" },
            kLdMaxOption.doc(fmt_num(kWard97LdMax)),
            kLdRangeOption.doc(fmt_num(kWard97LdRange)),
            { kFovOption.flag, kFovOption.metavar, "60", kFovOption.range.interval(),
              "horizontal field of view: the histogram's one-degree foveal boxes (pcond's view)" },
            { "--mesopic", "", "off", "", "loss of colour in dim light: night's scotopic blend at La = Lwa" },
            { "--acuity", "", "off", "", "loss of acuity in dim light: night's blur at La = Lwa" },
        };
    }
    void own_options(const Params& p, OptionMap& out) const override
    {
        const Ward97Options& o = p.own<Ward97Options>();
        out.put("--ceiling", ward97_ceiling_names().name(o.ceiling));
        out.put(kLdMaxOption.flag, fmt_full(o.ld_max));
        out.put(kLdRangeOption.flag, fmt_full(o.ld_range));
        if (o.mesopic)
            out.put_flag("--mesopic");
        if (o.acuity)
            out.put_flag("--acuity");
    }
    void set_options(const OptionValues& v, Params& p) const override
    {
        Ward97Options& o = p.own<Ward97Options>();
        if (auto c = v.str("--ceiling")) {
            const auto e = ward97_ceiling_names().parse(*c);
            if (!e)
                throw Error("--ceiling: unknown ceiling '" + *c + "'; expected " + ward97_ceiling_names().list());
            o.ceiling = *e;
        }
        kLdMaxOption.read(v, o.ld_max);
        kLdRangeOption.read(v, o.ld_range);
        if (v.flag("--mesopic"))
            o.mesopic = true;
        if (v.flag("--acuity"))
            o.acuity = true;
    }
    void validate(const Params& p) const override
    {
        const Ward97Options& o = p.own<Ward97Options>();
        kLdMaxOption.check(o.ld_max);
        kLdRangeOption.check(o.ld_range);
    }
    // Its statistic is its own histogram: the frame's percentiles (a partial sort) are not needed
    void request_statistics(const Params&, StatsOptions& so) const override { so.percentiles = false; }
    bool uses_absolute_luminance() const override { return true; }  // Lw in cd/m^2: the bins' limits, dLt
    bool resolves_from_statistics() const override { return false; }  // its histogram is of the image
    bool per_image_curve() const override { return true; }
    // From statistics alone there is no histogram: the linear scale around the log-average
    ToneSetup resolve(const Params& p, const ImageStats& s, const Calibration& cal) const override
    {
        Ward97Histogram h;
        h.total = 1;
        h.b_mean = std::log(std::max(s.log_average, 1e-300) * cal.nits_per_unit);
        h.b_min = h.b_max = h.b_mean;
        return setup(p, ward97_adjust(h, display_of(p), p.own<Ward97Options>().ceiling), cal,
                     "statistics only (no histogram), Lwa = log-average");
    }
    ToneSetup resolve_image(const Params& p, const Image& img, const ImageStats&, const Calibration& cal,
                            int nthreads) const override
    {
        const Ward97Samples s = ward97_samples(img, luminance_weights(img.chromaticities), cal.nits_per_unit,
                                               p.fov_degrees, nthreads);
        const Ward97Histogram h = ward97_histogram(s.boxes, s.points);
        return setup(p, ward97_adjust(h, display_of(p), p.own<Ward97Options>().ceiling), cal,
                     std::to_string(s.boxes.size()) + " foveal boxes (" + std::to_string(s.boxes_x) + " x "
                         + std::to_string(s.boxes_y) + ", 1 degree at --fov " + fmt_num(p.fov_degrees) + ") and "
                         + std::to_string(s.points.size()) + " point samples (every " + std::to_string(s.point_stride)
                         + " px)");
    }
    double curve(const ToneSetup& t, double L) const override
    {
        if (!(L > 0))
            return 0.0;
        const Ward97Display d{ t.shape[0], t.shape[1] };
        return ward97_display_value(curve_of(t), d, std::log(L));
    }
    // The smallest L with f(L) >= Ld: bisection in ln L over the curve's range
    double inverse_curve(const ToneSetup& t, double Ld) const override
    {
        if (!(Ld > 0))
            return 0.0;
        if (Ld > 1.0)
            return kInf;
        const Ward97CurveView c = curve_of(t);
        const Ward97Display d{ t.shape[0], t.shape[1] };
        // Below b_lo the linear scale continues (Ld proportional to L): there, exactly
        const double v_lo = ward97_display_value(c, d, c.b_lo);
        if (Ld <= v_lo && v_lo > 0)
            return std::exp(c.b_lo + std::log(Ld / v_lo));
        double lo = c.b_lo, hi = c.b_hi;
        for (int i = 0; i < 200; ++i) {
            const double mid = 0.5 * (lo + hi);
            if (mid <= lo || mid >= hi)
                break;
            (ward97_display_value(c, d, mid) >= Ld ? hi : lo) = mid;
        }
        return std::exp(hi);
    }
    bool has_fast_path(const ToneSetup& t) const override
    {
        return luminance_ratio_setup(t) && t.nodes.size() == kNodeCount && t.shape[1] <= kFloatRangeLimit
               && !(t.viewer.modelled && t.viewer.photopic_weight < 1.0);
    }
    // --mesopic: night's per-pixel map toward the scotopic percept (w < 1 only)
    void premap(const ToneSetup& t, double rgb[3]) const override
    {
        if (t.viewer.modelled && t.viewer.photopic_weight < 1.0)
            night_pixel(t.to_xyz, t.from_xyz, t.viewer.photopic_weight, rgb);
    }
    // --acuity: night's blur at La = Lwa
    std::optional<std::string> spatial_step(const Params& p, const ToneSetup& t, Image& img, int nthreads) const override
    {
        if (!p.own<Ward97Options>().acuity)
            return std::nullopt;
        NightSpatialOptions no;
        no.la_nits = t.viewer.la_nits;
        no.fov_degrees = p.fov_degrees;
        no.nthreads = nthreads;
        return "ward97 --acuity " + night_spatial(img, no).reason;
    }
    // k = s f(L) / L in float: P between edges, Ld = exp(Bd), display-linear
    bool fast_block(const ToneSetup& t, const KernelArgs& a, const float* in, float* out, int n,
                    uint32_t* big) const override
    {
        std::array<float, kWard97Bins + 1> P;
        for (size_t i = 0; i < P.size(); ++i)
            P[i] = float(t.nodes[kNodeP + i]);
        // ln L about the middle of the curve's range, so that float's logarithm keeps its absolute
        // error small across a wide range: b' = ln(L e^-mid) in [lo - mid, hi - mid]
        const double mid = 0.5 * (t.nodes[kNodeLo] + t.nodes[kNodeHi]);
        const float s = float(t.scale), cmid = float(std::exp(-mid));
        const float lo = float(t.nodes[kNodeLo] - mid), hi = float(t.nodes[kNodeHi] - mid);
        const float per = float(kWard97Bins / (t.nodes[kNodeHi] - t.nodes[kNodeLo]));
        const Ward97Display d{ t.shape[0], t.shape[1] };
        const double w = t.nodes[kNodeBlack], R = d.ld_range;
        const float lnR = float(std::log(R)), one_w = float(1.0 - w), inv = float(1.0 / (R - w));
        // Below b_lo: k = s (1 - w) / (R - w) / L_lo, constant in L
        const float k_lo = float(t.scale * (1.0 - w) / (R - w) / std::exp(t.nodes[kNodeLo]));
        return ratio_block(in, out, n, a, big, [&](float L) {
            if (!(L > 0.0f))
                return 0.0f;
            const float b = std::log(L * cmid);
            if (!(b > lo))
                return k_lo;
            if (!(b < hi))
                return s / L * (1.0f + 0x1p-21f);  // display white: 8 ulps over, for the clip to give 1
            const float x = (b - lo) * per;
            const int i = std::min(int(x), kWard97Bins - 1);
            const float f = x - float(i);
            const float p = P[size_t(i)] * (1.0f - f) + P[size_t(i) + 1] * f;
            // R^P - 1: expm1 where it is near 0 (no cancellation), exp - 1 above (faster; the
            // subtraction then loses at most e^0.5 / (e^0.5 - 1) = 1.5 ulps)
            const float e = p * lnR;
            const float r1 = e > 0.5f ? std::exp(e) - 1.0f : std::expm1(e);
            const float v = std::min(std::max((r1 + one_w) * inv, 0.0f), 1.0f);
            return s * v / L;
        }, s);
    }
    // The histogram's bins: P is linear inside each, so the curve is smooth between their edges
    std::optional<CurveGrid> curve_grid(const ToneSetup& t) const override
    {
        if (t.nodes.size() != kNodeCount)
            return std::nullopt;
        return CurveGrid{ t.nodes[kNodeLo], t.nodes[kNodeHi], kWard97Bins };
    }
    std::vector<LookDef> looks() const override
    {
        LookDef l;
        l.name = "Histogram adjustment";
        l.id = "histogram_adjustment";
        l.params = defaults();
        const Ward97Options& o = l.params.own<Ward97Options>();
        l.description =
            "Ward Larson, Rushmeier and Piatko 1997 histogram adjustment (IEEE TVCG 3(4); Jensen CSE168 'More Tone "
            "Mapping'): Bd = ln Ldmin + (ln Ldmax - ln Ldmin) P(ln Lw), P the cumulative histogram of the image's "
            "foveal brightness (100 bins, 1-degree boxes at --fov " + fmt_num(l.params.fov_degrees) + "), every bin "
            "capped by the " + ward97_ceiling_names().name(o.ceiling) + " contrast ceiling, for a display of "
            "Ldmax " + fmt_num(o.ld_max) + " cd/m^2 and range " + fmt_num(o.ld_range) + ", with chromaticity kept "
            "(xyY). The curve is per image: a LUT1D over log2(Y/Lwa) in $OTM_GRADES/" + l.id + "_curve.clf, after "
            "the scale nits_per_unit/Lwa (a dynamic GradingPrimary exposure and $OTM_GRADES/" + l.id + "_grade.clf). "
            "The ocio-tonemap plugin measures the image and sets both (the curve as an in-memory LUT in place of the "
            "file); without it the shipped neutral grade is the curve of a scene of log-average 0.18 that nobody "
            "measured, the paper's linear scale, and `ocio-tonemap analyze IN --write-grades DIR` writes an image's "
            "curve and scale.";
        return { l };
    }
    // Clamp negatives, the dynamic scale nits/Lwa, then the image's curve over log2 L in xyY
    LookPackage package(const LookDef& look) const override
    {
        LookPackage pk{ { pack_step(PackStep::Kind::ClampNegative), pack_dynamic_scale(look) } };
        pack_image_curve(pk, look);
        return pk;
    }
    void params_to_json(const Params& p, nlohmann::json& j) const override
    {
        const Ward97Options& o = p.own<Ward97Options>();
        j["ceiling"] = ward97_ceiling_names().name(o.ceiling);
        j["ldmax"] = o.ld_max;
        j["ldrange"] = o.ld_range;
        j["fov"] = p.fov_degrees;
        j["mesopic"] = o.mesopic;
        j["acuity"] = o.acuity;
    }
    void params_from_json(const nlohmann::json& j, Params& p) const override
    {
        Ward97Options& o = p.own<Ward97Options>();
        if (j.contains("ceiling")) {
            const std::string c = j["ceiling"].is_string() ? j["ceiling"].get<std::string>() : j["ceiling"].dump();
            const auto e = ward97_ceiling_names().parse(c);
            if (!e)
                throw Error("ceiling: unknown ceiling '" + c + "'; expected " + ward97_ceiling_names().list());
            o.ceiling = *e;
        }
        o.ld_max = j.value("ldmax", o.ld_max);
        o.ld_range = j.value("ldrange", o.ld_range);
        o.mesopic = j.value("mesopic", o.mesopic);
        o.acuity = j.value("acuity", o.acuity);
        p.fov_degrees = j.value("fov", p.fov_degrees);
    }
    AdaptiveValues adaptive_values(const ToneSetup& t) const override
    {
        AdaptiveValues v;
        const bool ok = t.nodes.size() == kNodeCount;
        v.set("range_lo_stops", ok ? t.nodes[kNodeLo] / std::log(2.0) : std::nan(""));
        v.set("range_hi_stops", ok ? t.nodes[kNodeHi] / std::log(2.0) : std::nan(""));
        v.set("black_weight", ok ? t.nodes[kNodeBlack] : std::nan(""));
        v.set_curve("brightness", ok ? std::vector<double>(t.nodes.begin() + kNodeP, t.nodes.end())
                                     : std::vector<double>(kWard97Bins + 1, std::nan("")));
        put_viewer_values(t, v);  // the adaptation of --mesopic and --acuity, as night's
        return v;
    }
    std::string set_adaptive_values(ToneSetup& t, const AdaptiveValues& v) const override
    {
        if (t.nodes.size() != kNodeCount)
            return {};
        std::string what;
        const double lo = v.scalar("range_lo_stops"), hi = v.scalar("range_hi_stops");
        if (std::isfinite(lo) && std::isfinite(hi) && lo < hi) {
            t.nodes[kNodeLo] = lo * std::log(2.0);
            t.nodes[kNodeHi] = hi * std::log(2.0);
            what = "range " + fmt_num(lo) + " .. " + fmt_num(hi) + " stops";
        }
        if (const double k = v.scalar("black_weight"); std::isfinite(k))
            t.nodes[kNodeBlack] = std::clamp(k, 0.0, 1.0);
        if (const AdaptiveValue* c = v.find("brightness"); c && c->curve && c->nodes.size() == kWard97Bins + 1) {
            bool finite = true;
            for (double x : c->nodes)
                finite = finite && std::isfinite(x);
            if (finite) {
                // Monotone and in [0, 1] whatever a file says, so the curve stays a tone curve
                double prev = 0;
                for (size_t i = 0; i <= kWard97Bins; ++i)
                    t.nodes[kNodeP + i] = prev = std::clamp(c->nodes[i], prev, 1.0);
                t.nodes[kNodeP] = 0.0;  // a cumulative distribution: 0 at its first edge, 1 at its last
                t.nodes[kNodeP + kWard97Bins] = 1.0;
                what += std::string(what.empty() ? "" : ", ") + "brightness curve";
            }
        }
        const std::string viewer = set_viewer_values(t, v);
        return what + (what.empty() || viewer.empty() ? "" : ", ") + viewer;
    }

private:
    // The setup: s = nits / Lwa, the curve's range relative to Lwa, the display in shape
    ToneSetup setup(const Params& p, const Ward97Curve& c, const Calibration& cal,
                    const std::string& sampled) const
    {
        ToneSetup t;
        t.op = this;
        t.scale = cal.nits_per_unit / std::exp(c.b_avg);
        if (!(t.scale > 0) || !std::isfinite(t.scale))
            t.scale = 1.0;
        const double b_ref = std::log(cal.nits_per_unit / t.scale);  // ln Lwa, as s gives it
        t.nodes.resize(kNodeCount);
        t.nodes[kNodeLo] = c.b_lo - b_ref;
        t.nodes[kNodeHi] = c.b_hi - b_ref;
        t.nodes[kNodeBlack] = c.black;
        std::copy(c.P.begin(), c.P.end(), t.nodes.begin() + kNodeP);
        const Ward97Display d = display_of(p);
        t.shape[0] = d.ld_max;
        t.shape[1] = d.ld_range;
        // The adaptation La = Lwa of --mesopic and --acuity (night's model)
        const Ward97Options& o = p.own<Ward97Options>();
        t.viewer.la_nits = std::exp(b_ref);
        if (o.mesopic) {
            t.viewer.modelled = true;
            t.viewer.weight_from_frame = true;
            t.viewer.photopic_weight = mesopic_weight(t.viewer.la_nits);
        }
        t.explain = sampled + ", Lwa = " + fmt_num(std::exp(b_ref)) + " cd/m^2 (" + cal.source + "); " + c.why
                    + (o.mesopic ? "; mesopic weight w = " + fmt_num(t.viewer.photopic_weight) + " (" +
                                       vision_class_name(vision_class(t.viewer.la_nits)) + ")"
                                 : std::string());
        return t;
    }
};

}  // namespace

const Operator& ward97_operator()
{
    static const Ward97Operator op;
    return op;
}

}  // namespace otm
