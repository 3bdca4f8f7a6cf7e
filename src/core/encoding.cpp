#include "core/encoding.h"

namespace otm {

namespace {
struct ITP {
    double i, t, p;
};

ITP to_itp(const double rgb709[3])
{
    // Rec.709 -> Rec.2020 (BT.2087), then BT.2100 LMS, PQ, ICtCp
    static const Mat3 to2020 = rgb_to_rgb(rec709_chromaticities(), { 0.708, 0.292, 0.170, 0.797, 0.131, 0.046, 0.3127, 0.3290 });
    const Vec3 c = apply(to2020, { rgb709[0] * 100 / 10000, rgb709[1] * 100 / 10000, rgb709[2] * 100 / 10000 });
    const double L = pq_encode((1688 * c[0] + 2146 * c[1] + 262 * c[2]) / 4096);
    const double M = pq_encode((683 * c[0] + 2951 * c[1] + 462 * c[2]) / 4096);
    const double S = pq_encode((99 * c[0] + 309 * c[1] + 3688 * c[2]) / 4096);
    return { 0.5 * L + 0.5 * M, 0.5 * (6610 * L - 13613 * M + 7003 * S) / 4096, (17933 * L - 17390 * M - 543 * S) / 4096 };
}
}  // namespace

double delta_e_itp(const double a[3], const double b[3])
{
    const ITP x = to_itp(a), y = to_itp(b);
    return 720 * std::sqrt((x.i - y.i) * (x.i - y.i) + (x.t - y.t) * (x.t - y.t) + (x.p - y.p) * (x.p - y.p));
}

}  // namespace otm
