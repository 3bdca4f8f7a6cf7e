#include "core/stats.h"

#include "util/parallel.h"

#include <OpenImageIO/parallel.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace otm {

double ImageStats::dynamic_range_stops() const
{
    return (min > 0 && max > min) ? std::log2(max / min) : 0.0;
}
double ImageStats::dynamic_range_orders() const
{
    return (min > 0 && max > min) ? std::log10(max / min) : 0.0;
}
double ImageStats::robust_range_stops() const
{
    return (p1 > 0 && p99 > p1) ? std::log2(p99 / p1) : 0.0;
}

double percentile(std::vector<float>& v, double q)
{
    if (v.empty())
        return 0.0;
    const double pos = std::clamp(q, 0.0, 100.0) / 100.0 * double(v.size() - 1);
    const size_t lo = size_t(std::floor(pos));
    const double frac = pos - double(lo);
    std::nth_element(v.begin(), v.begin() + lo, v.end());
    const double a = v[lo];
    if (frac == 0.0 || lo + 1 >= v.size())
        return a;
    const double b = *std::min_element(v.begin() + lo + 1, v.end());
    return a + frac * (b - a);
}

namespace {
constexpr int kBandRows = 64;

struct Partial {
    uint64_t finite = 0, nan = 0, inf = 0, nonpos = 0, negch = 0, pos = 0;
    double log_sum = 0, sum = 0;
    double min = std::numeric_limits<double>::infinity(), max = 0;
};
}  // namespace

ImageStats compute_stats(const Image& img, const Vec3& w, const StatsOptions& o)
{
    const double delta = o.delta;
    int stride = o.stride;
    ImageStats s;
    s.robust_max_percentile = o.robust_max_percentile;
    s.width = img.width;
    s.height = img.height;
    s.delta = delta;
    stride = std::max(1, stride);
    const int bands = (img.height + kBandRows - 1) / kBandRows;
    std::vector<Partial> partial(size_t(std::max(bands, 0)));
    std::vector<std::vector<float>> positives(partial.size());

    // Gather per band
    auto band = [&](int64_t bi) {
        Partial p;
        std::vector<float>& pv = positives[bi];
        const int y0 = int(bi) * kBandRows, y1 = std::min(img.height, y0 + kBandRows);
        for (int y = y0; y < y1; ++y) {
            if (y % stride)
                continue;
            const float* row = img.pixel(size_t(y) * img.width);
            for (int x = 0; x < img.width; x += stride) {
                const float* c = row + size_t(x) * 4;
                if (std::isnan(c[0]) || std::isnan(c[1]) || std::isnan(c[2])) {
                    ++p.nan;
                    continue;
                }
                if (std::isinf(c[0]) || std::isinf(c[1]) || std::isinf(c[2])) {
                    ++p.inf;
                    continue;
                }
                ++p.finite;
                if (c[0] < 0 || c[1] < 0 || c[2] < 0)
                    ++p.negch;
                const double Y = w[0] * c[0] + w[1] * c[1] + w[2] * c[2];
                if (Y > 0) {
                    ++p.pos;
                    p.min = std::min(p.min, Y);
                    p.max = std::max(p.max, Y);
                    p.sum += Y;
                    p.log_sum += std::log(delta + Y);
                    if (o.percentiles)
                        pv.push_back(float(Y));
                } else {
                    ++p.nonpos;
                    p.log_sum += std::log(delta);
                }
            }
        }
        partial[bi] = p;
    };
    const OIIO::paropt opt = par(o.nthreads);
    OIIO::parallel_for(int64_t(0), int64_t(bands), band, opt);

    // Merge in band order
    Partial t;
    size_t npos = 0;
    for (const Partial& p : partial) {
        t.finite += p.finite;
        t.nan += p.nan;
        t.inf += p.inf;
        t.nonpos += p.nonpos;
        t.negch += p.negch;
        t.pos += p.pos;
        t.log_sum += p.log_sum;
        t.sum += p.sum;
        t.min = std::min(t.min, p.min);
        t.max = std::max(t.max, p.max);
    }
    for (const auto& v : positives)
        npos += v.size();
    std::vector<float> all;
    all.reserve(npos);
    for (auto& v : positives) {
        all.insert(all.end(), v.begin(), v.end());
        std::vector<float>().swap(v);
    }

    s.pixel_count = t.finite + t.nan + t.inf;
    s.finite_count = t.finite;
    s.nan_count = t.nan;
    s.inf_count = t.inf;
    s.nonpositive_count = t.nonpos;
    s.negative_channel_count = t.negch;
    s.positive_count = t.pos;
    if (t.finite > 0) {
        s.log_average = std::exp(t.log_sum / double(t.finite));
        s.mean = t.sum / double(t.finite);
    } else {
        s.log_average = delta;  // no finite pixel (all NaN/Inf): as a black frame
    }
    if (t.pos > 0) {
        s.min = t.min;
        s.max = t.max;
    }
    if (t.pos > 0 && o.percentiles) {
        s.p1 = percentile(all, 1.0);
        s.p50 = percentile(all, 50.0);
        s.p99 = percentile(all, 99.0);
        s.p999 = percentile(all, 99.9);
        s.robust_max = o.robust_max_percentile >= 100.0 ? s.max : percentile(all, o.robust_max_percentile);
    }
    return s;
}

}  // namespace otm
