#include "core/stats.h"

#include "util/bits.h"
#include "util/parallel.h"

#include <OpenImageIO/parallel.h>

#include <algorithm>
#include <cstring>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

namespace otm {

double ImageStats::dynamic_range_stops() const
{
    return (min > 0 && max > min) ? std::log2(max / min) : 0.0;
}
double ImageStats::dynamic_range_orders() const
{
    return (min > 0 && max > min) ? std::log10(max / min) : 0.0;
}
double ImageStats::robust_range_orders() const { return (p1 > 0 && p999 > p1) ? std::log10(p999 / p1) : 0.0; }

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
constexpr int kBandRows = kStatsBandRows;
constexpr int kBlock = 256;  // pixels per vector block (its buffers stay in L1)
static_assert(kBlock < 1024, "gather_block_float packs its counts in 10 bits");
static_assert(kBlock <= 8 * 32, "accumulate_log_sum: at most 32 mantissas per lane per block");

struct Partial {
    uint64_t finite = 0, nan = 0, inf = 0, nonpos = 0, negch = 0, pos = 0;
    double log_sum = 0, sum = 0;
    double lane[8] = { 1, 1, 1, 1, 1, 1, 1, 1 };  // the float path's log-sum as a product m 2^lane_exp
    int64_t lane_exp = 0;
    double min = std::numeric_limits<double>::infinity(), max = 0;
};

// The reference: one pixel in double (StatsOptions::precise, and blocks the float kernel cannot take)
void gather_pixel_double(const float* c, const Vec3& w, double delta, Partial& p)
{
    if (std::isnan(c[0]) || std::isnan(c[1]) || std::isnan(c[2])) {
        ++p.nan;
        return;
    }
    if (std::isinf(c[0]) || std::isinf(c[1]) || std::isinf(c[2])) {
        ++p.inf;
        return;
    }
    ++p.finite;
    if (c[0] < 0 || c[1] < 0 || c[2] < 0)
        ++p.negch;
    // Negative channels as 0, as the engine takes them (engine/tonemap.h)
    const double Y = w[0] * std::max(c[0], 0.0f) + w[1] * std::max(c[1], 0.0f) + w[2] * std::max(c[2], 0.0f);
    if (Y > 0) {
        ++p.pos;
        p.min = std::min(p.min, Y);
        p.max = std::max(p.max, Y);
        p.sum += Y;
        p.log_sum += std::log(delta + Y);
    } else {
        ++p.nonpos;
        p.log_sum += std::log(delta);
    }
}

// Sums n floats in double with 8 fixed lanes (vectorisable, and the same order every run)
double sum_fixed_order(const float* v, int n)
{
    double lane[8] = {};
    int i = 0;
    for (; i + 8 <= n; i += 8)
        for (int k = 0; k < 8; ++k)
            lane[k] += double(v[i + k]);
    double s = 0;
    for (; i < n; ++i)
        s += double(v[i]);
    for (int k = 0; k < 8; ++k)
        s += lane[k];
    return s;
}

// Simple loops over L1-sized buffers that GCC vectorises (with -fno-trapping-math, set for
// this file in src/CMakeLists.txt): integer sums, and min/max of non-negative floats taken on
// their bit patterns, which order the same way as the values.
uint32_t sum_u32(const uint32_t* __restrict v, int n)
{
    uint32_t s = 0;
    for (int i = 0; i < n; ++i)
        s += v[i];
    return s;
}
uint32_t min_bits(const float* __restrict v, int n)
{
    uint32_t m = 0xffffffffu;
    for (int i = 0; i < n; ++i) {
        const uint32_t u = float_bits(v[i]);
        m = u < m ? u : m;
    }
    return m;
}
uint32_t max_bits(const float* __restrict v, int n)
{
    uint32_t m = 0;
    for (int i = 0; i < n; ++i) {
        const uint32_t u = float_bits(v[i]);
        m = u > m ? u : m;
    }
    return m;
}
// Adds sum ln v[i] for n <= kBlock positive normal floats to p, without a logarithm per value:
// v = m 2^e with m in [1, 2) read from the bits, so sum ln v = ln 2 sum e + ln prod m. The
// mantissas multiply into 8 double lanes (2^-53 rounding per product; at most 32 per lane per
// block, so a lane stays below 2^32 before frexp renormalises it), and finish_log_sum takes
// 8 logarithms per band: as accurate as summing exact logs of the floats.
void accumulate_log_sum(const float* __restrict v, int n, Partial& p)
{
    int32_t esum = 0;
    for (int i = 0; i < n; ++i)
        esum += int32_t(float_bits(v[i]) >> 23) - 127;
    double lane[8];
    std::copy(p.lane, p.lane + 8, lane);
    int i = 0;
    for (; i + 8 <= n; i += 8)
        for (int k = 0; k < 8; ++k)
            lane[k] *= double(float_from_bits((float_bits(v[i + k]) & 0x007fffffu) | 0x3f800000u));
    for (; i < n; ++i)
        lane[i % 8] *= double(float_from_bits((float_bits(v[i]) & 0x007fffffu) | 0x3f800000u));
    p.lane_exp += esum;
    for (int k = 0; k < 8; ++k) {
        int e = 0;
        p.lane[k] = std::frexp(lane[k], &e);
        p.lane_exp += e;
    }
}

void finish_log_sum(Partial& p)
{
    double s = double(p.lane_exp) * 0.69314718055994530942;  // ln 2
    for (double l : p.lane)
        s += std::log(l);
    p.log_sum += s;
}

// Gathers n <= kBlock contiguous RGBA pixels. Float luminance and delta + Y (2^-24 relative each),
// exact logs of those floats (accumulate_log_sum): far below what subsampling costs
// (docs/benchmarks.md).
// Returns false, having added nothing, when float cannot represent the block exactly enough:
// Y overflowing float, or delta + Y below FLT_MIN (delta = 0 with denormal Y); the caller then
// takes the block through gather_pixel_double.
bool gather_block_float(const float* __restrict px, int n, const float wf[3], float delta, Partial& p)
{
    alignas(64) float x[kBlock], yv[kBlock], ylo[kBlock];
    alignas(64) uint32_t flags[kBlock];
    constexpr float kMax = std::numeric_limits<float>::max();
    constexpr float kInf = std::numeric_limits<float>::infinity();
    const float w0 = wf[0], w1 = wf[1], w2 = wf[2];
    // Classify and form delta + max(Y, 0): branch-free, no reductions
    for (int i = 0; i < n; ++i) {
        const float r = px[4 * i], g = px[4 * i + 1], b = px[4 * i + 2];
        const bool fin = (std::fabs(r) <= kMax) & (std::fabs(g) <= kMax) & (std::fabs(b) <= kMax);
        const float Y = w0 * std::max(r, 0.0f) + w1 * std::max(g, 0.0f) + w2 * std::max(b, 0.0f);  // negatives as 0
        const bool pos = fin & (Y > 0.0f);
        const bool neg = fin & ((r < 0.0f) | (g < 0.0f) | (b < 0.0f));
        const float Yp = pos ? Y : 0.0f;
        x[i] = fin ? delta + Yp : 1.0f;  // ln 1 = 0: non-finite pixels add nothing
        yv[i] = Yp;
        ylo[i] = pos ? Y : kInf;
        flags[i] = uint32_t(fin) | (uint32_t(pos) << 10) | (uint32_t(neg) << 20);  // 10-bit counters
    }
    // Reduce (all values below are >= +0, so their bits order as they do)
    const float hi = float_from_bits(max_bits(yv, n));
    const float lo = float_from_bits(min_bits(ylo, n));
    const float xlo = float_from_bits(min_bits(x, n));
    if (!(hi <= kMax) || xlo < std::numeric_limits<float>::min())
        return false;
    const uint32_t counts = sum_u32(flags, n);
    const uint32_t nfin = counts & 0x3ff, npos = (counts >> 10) & 0x3ff, nneg = counts >> 20;
    accumulate_log_sum(x, n, p);
    p.sum += sum_fixed_order(yv, n);
    p.finite += nfin;
    p.pos += npos;
    p.nonpos += nfin - npos;
    p.negch += nneg;
    if (npos) {
        p.min = std::min(p.min, double(lo));
        p.max = std::max(p.max, double(hi));
    }
    if (nfin != uint32_t(n))  // NaN or Inf: tell them apart (rare)
        for (int i = 0; i < n; ++i) {
            const float* c = px + 4 * i;
            if (std::isnan(c[0]) || std::isnan(c[1]) || std::isnan(c[2]))
                ++p.nan;
            else if (std::isinf(c[0]) || std::isinf(c[1]) || std::isinf(c[2]))
                ++p.inf;
        }
    return true;
}
}  // namespace

struct StatsAccumulator::State {
    int width = 0, height = 0;
    Vec3 w{};
    StatsOptions o;
    std::vector<Partial> partial;               // one per kBandRows rows of the frame
    std::vector<std::vector<float>> positives;  // finite Y > 0 of each band, for the percentiles
    int next_row = 0;
};

StatsAccumulator::StatsAccumulator(int width, int height, const Vec3& w, const StatsOptions& o)
    : s_(std::make_unique<State>())
{
    s_->width = width;
    s_->height = height;
    s_->w = w;
    s_->o = o;
    s_->o.stride = std::max(1, o.stride);
    const int bands = (height + kBandRows - 1) / kBandRows;
    s_->partial.resize(size_t(std::max(bands, 0)));
    s_->positives.resize(s_->partial.size());
}

StatsAccumulator::~StatsAccumulator() = default;
StatsAccumulator::StatsAccumulator(StatsAccumulator&&) noexcept = default;
StatsAccumulator& StatsAccumulator::operator=(StatsAccumulator&&) noexcept = default;

int StatsAccumulator::next_row() const { return s_->next_row; }

void StatsAccumulator::add_rows(const Image& rows, int y0)
{
    State& S = *s_;
    if (rows.width != S.width || y0 != S.next_row || y0 % kStatsBandRows || y0 + rows.height > S.height
        || (rows.height % kStatsBandRows && y0 + rows.height != S.height))
        throw std::logic_error("StatsAccumulator::add_rows: rows out of order");
    const int stride = S.o.stride;
    const double delta = S.o.delta;
    const Vec3& w = S.w;
    const float wf[3] = { float(w[0]), float(w[1]), float(w[2]) };
    const int b0 = y0 / kBandRows, b1 = (y0 + rows.height + kBandRows - 1) / kBandRows;

    // Gather per band, in blocks of kBlock pixels (subsampled pixels are packed first)
    auto band = [&](int64_t bi) {
        Partial p;
        std::vector<float>& pv = S.positives[bi];
        std::vector<float> packed;
        const int ya = int(bi) * kBandRows, yb = std::min(S.height, ya + kBandRows);
        for (int y = ya; y < yb; ++y) {
            if (y % stride)
                continue;
            const float* row = rows.pixel(size_t(y - y0) * rows.width);
            int count = rows.width;
            if (stride > 1) {
                count = (rows.width + stride - 1) / stride;
                packed.resize(size_t(count) * 4);
                for (int i = 0; i < count; ++i)
                    std::memcpy(&packed[size_t(i) * 4], row + size_t(i) * stride * 4, 4 * sizeof(float));
                row = packed.data();
            }
            for (int k0 = 0; k0 < count; k0 += kBlock) {
                const int nb = std::min(kBlock, count - k0);
                const float* px = row + size_t(k0) * 4;
                prefetch_rgba(px + size_t(nb) * 4, std::min(kBlock, count - k0 - nb));
                if (S.o.precise || !gather_block_float(px, nb, wf, float(delta), p))
                    for (int i = 0; i < nb; ++i)
                        gather_pixel_double(px + size_t(i) * 4, w, delta, p);
            }
            if (S.o.percentiles)
                for (int i = 0; i < count; ++i) {
                    const float* c = row + size_t(i) * 4;
                    if (std::isfinite(c[0]) && std::isfinite(c[1]) && std::isfinite(c[2])) {
                        const double Y = w[0] * std::max(c[0], 0.0f) + w[1] * std::max(c[1], 0.0f)
                                         + w[2] * std::max(c[2], 0.0f);
                        if (Y > 0)
                            pv.push_back(float(Y));
                    }
                }
        }
        finish_log_sum(p);
        S.partial[bi] = p;
    };
    OIIO::parallel_for(int64_t(b0), int64_t(b1), band, par(S.o.nthreads));
    S.next_row = y0 + rows.height;
}

ImageStats StatsAccumulator::finish()
{
    State& S = *s_;
    if (S.next_row != S.height)
        throw std::logic_error("StatsAccumulator::finish: rows missing");
    const double delta = S.o.delta;
    ImageStats s;
    s.robust_max_percentile = S.o.robust_max_percentile;
    s.width = S.width;
    s.height = S.height;
    s.delta = delta;

    // Merge in band order
    Partial t;
    size_t npos = 0;
    for (const Partial& p : S.partial) {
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
    for (const auto& v : S.positives)
        npos += v.size();
    std::vector<float> all;
    all.reserve(npos);
    for (auto& v : S.positives) {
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
    s.has_percentiles = S.o.percentiles;
    if (t.pos > 0 && S.o.percentiles) {
        s.p1 = percentile(all, 1.0);
        s.p50 = percentile(all, 50.0);
        s.p99 = percentile(all, 99.0);
        s.p999 = percentile(all, 99.9);
        s.robust_max = S.o.robust_max_percentile >= 100.0 ? s.max : percentile(all, S.o.robust_max_percentile);
    }
    return s;
}

ImageStats compute_stats(const Image& img, const Vec3& w, const StatsOptions& o)
{
    StatsAccumulator acc(img.width, img.height, w, o);
    acc.add_rows(img, 0);
    return acc.finish();
}

}  // namespace otm
