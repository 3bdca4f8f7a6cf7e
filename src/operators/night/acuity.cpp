#include "operators/night/acuity.h"

#include "filters/bloom.h"
#include "operators/night/night.h"
#include "util/format.h"

#include "util/parallel.h"

#include <OpenImageIO/parallel.h>

#include <cmath>
#include <random>

namespace otm {

double acuity_sigma_px(double la_nits, int width, double fov_degrees)
{
    const double ppd = double(width) / fov_degrees;
    return ppd / (2.0 * M_PI * std::max(visual_acuity(la_nits), 1e-3));
}

NightSpatialReport night_spatial(Image& img, const NightSpatialOptions& o)
{
    NightSpatialReport r;
    r.acuity_cpd = visual_acuity(o.la_nits);
    r.sigma_px = acuity_sigma_px(o.la_nits, img.width, o.fov_degrees);
    const size_t n = img.pixel_count();
    if (o.acuity && r.sigma_px >= 0.3) {
        // Finite, non-negative values blur; NaN/Inf pixels keep their value for the tone mapper
        std::vector<std::vector<double>> planes(3, std::vector<double>(n));
        for (size_t i = 0; i < n; ++i)
            for (int c = 0; c < 3; ++c) {
                const float v = img.pixel(i)[c];
                planes[c][i] = std::isfinite(v) && v > 0 ? v : 0.0;
            }
        blur_planes_gaussian(planes, img.width, img.height, r.sigma_px, o.nthreads);
        for (size_t i = 0; i < n; ++i) {
            float* p = img.pixel(i);
            if (!(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2])))
                continue;
            for (int c = 0; c < 3; ++c)
                p[c] = float(planes[c][i]);
        }
        r.blurred = true;
    }
    if (o.noise > 0) {
        OIIO::parallel_for(int64_t(0), int64_t(img.height), [&](int64_t y) {
            std::mt19937_64 rng((uint64_t(o.seed) << 32) ^ uint64_t(y) * 0x9E3779B97F4A7C15ull);
            std::normal_distribution<double> normal(0.0, 1.0);
            for (int x = 0; x < img.width; ++x) {
                float* p = img.pixel(size_t(y) * img.width + x);
                const double k = std::max(0.0, 1.0 + o.noise * normal(rng));
                for (int c = 0; c < 3; ++c)
                    if (std::isfinite(p[c]))
                        p[c] = float(p[c] * k);
            }
        }, par(o.nthreads));
        r.noisy = true;
    }
    r.reason = (o.acuity ? "acuity " + fmt_num(r.acuity_cpd) + " cycles/degree at La " + fmt_num(o.la_nits) + " cd/m^2: "
                               + (r.blurred ? "blur sigma " + fmt_num(r.sigma_px) + " px"
                                            : "no blur (sigma " + fmt_num(r.sigma_px) + " px < 0.3)")
                         : std::string("acuity off (--no-acuity)"))
               + (r.noisy ? ", noise " + fmt_num(o.noise) + " seed " + std::to_string(o.seed) : ", no noise");
    return r;
}

}  // namespace otm
