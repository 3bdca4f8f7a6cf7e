// ocio-tonemap-bench local: the extra time of local adaptation over the global operator on a
// 4K frame, ours and pfstmo_reinhard02's side by side in one run, and the Gaussians' accuracy
// against a direct double-precision convolution on sampled pixels of that frame.
#include "bench/bench.h"
#include "filters/gaussian_reference.h"

#include "io/image_io.h"
#include "engine/local.h"
#include "operators/reinhard/dodge_burn.h"
#include "engine/pipeline.h"
#include "operators/registry.h"
#include "scenes/scenes.h"
#include "util/format.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>

namespace otm {

namespace {

double median(std::vector<double> v) { return bench_median(std::move(v)); }
double timed(const std::function<void()>& f) { return bench_seconds(f); }

void sh(const std::string& cmd)
{
    if (std::system(("(" + cmd + ") >/dev/null 2>&1").c_str()) != 0)
        throw Error("bench local: command failed: " + cmd);
}

std::string q(const std::string& s) { return "'" + s + "'"; }

}  // namespace

int bench_local(const std::string& out_md, const std::string& work, bool quick)
{
    namespace fs = std::filesystem;
    fs::create_directories(work);
    const int W = quick ? 960 : 3840, H = quick ? 540 : 2160, reps = quick ? 3 : 5;
    const Image frame = make_scene("sunlit_interior", W, H);
    std::ostringstream md;
    md << "Machine: " << machine_description() << ". Frame: built-in `sunlit_interior`, " << W << "x" << H
       << ", all threads. Medians of " << reps << " runs, global and local alternating.\n\n";

    // Ours, in process: the whole pipeline (statistics, resolve, local, tone map, sRGB) on the frame
    auto pipeline = [&](const std::string& op, bool local) {
        Pipeline pl;
        pl.tone = operator_info(op).defaults();
        pl.tone.local = local;
        return timed([&] { run_pipeline(pl, Image(frame)); });
    };
    // The copy of the frame that run_pipeline consumes, timed alone and subtracted from both
    const double copy_t = median({ timed([&] { Image c(frame); }), timed([&] { Image c(frame); }),
                                   timed([&] { Image c(frame); }) });
    std::vector<double> rg, rl, wg, wl;
    for (int i = 0; i < reps; ++i) {
        rg.push_back(pipeline("reinhard", false) - copy_t);
        rl.push_back(pipeline("reinhard", true) - copy_t);
        wg.push_back(pipeline("ward94", false) - copy_t);
        wl.push_back(pipeline("ward94", true) - copy_t);
        std::fprintf(stderr, "bench local: ours run %d of %d\n", i + 1, reps);
    }
    // pfstmo_reinhard02 on the same frame (pfsin's stream written once; its read and write of the
    // stream are in both runs and cancel in the difference)
    const std::string exr = work + "/local_frame.exr", pfs = work + "/local_frame.pfs";
    WriteOptions wo;
    wo.depth = PixelDepth::Float;
    wo.write_alpha = false;
    wo.force = true;
    write_image(exr, frame, wo);
    bool have_pfs = std::system("command -v pfstmo_reinhard02 >/dev/null 2>&1 && command -v pfsin >/dev/null 2>&1") == 0;
    std::vector<double> pg, pl_;
    if (have_pfs) {
        sh("pfsin " + q(exr) + " > " + q(pfs));
        for (int i = 0; i < reps; ++i) {
            pg.push_back(timed([&] { sh("pfstmo_reinhard02 --key 0.18 < " + q(pfs) + " > /dev/null"); }));
            pl_.push_back(timed([&] { sh("pfstmo_reinhard02 --key 0.18 --scales --phi 8 < " + q(pfs) + " > /dev/null"); }));
            std::fprintf(stderr, "bench local: pfstmo run %d of %d\n", i + 1, reps);
        }
        fs::remove(pfs);
    }
    fs::remove(exr);
    const double ours_extra = median(rl) - median(rg), ward_extra = median(wl) - median(wg);
    const double pfs_extra = have_pfs ? median(pl_) - median(pg) : 0.0;
    md << "| | global (s) | local (s) | extra time of local (s) |\n|---|---|---|---|\n";
    md << "| ours, `--operator reinhard --local` (8 scales, phi 8, exact Gaussians), in process | "
       << fmt_fixed(median(rg), 3) << " | " << fmt_fixed(median(rl), 3) << " | " << fmt_fixed(ours_extra, 3) << " |\n";
    md << "| ours, `--operator ward94 --local` (0.5 deg), in process | " << fmt_fixed(median(wg), 3) << " | "
       << fmt_fixed(median(wl), 3) << " | " << fmt_fixed(ward_extra, 3) << " |\n";
    if (have_pfs)
        md << "| pfstmo_reinhard02 `--scales --phi 8` (octave pyramid, approximate), process | " << fmt_fixed(median(pg), 3)
           << " | " << fmt_fixed(median(pl_), 3) << " | " << fmt_fixed(pfs_extra, 3) << " |\n";
    md << "\n";
    if (have_pfs && pfs_extra > 0)
        md << "Our extra cost is **" << fmt_fixed(ours_extra / pfs_extra, 2)
           << "x** pfstmo's (goal: at most 0.5x), with exact Gaussians where pfstmo approximates them.\n\n";
    else
        md << "pfstmo_reinhard02 is not installed: no side-by-side figure.\n\n";

    // Accuracy of the Gaussians on this frame's scaled luminance: sampled pixels against the direct
    // 2D sum (every offset within 8 sigma_p + 2, weights products of erf differences)
    const Vec3 wt = luminance_weights(frame.chromaticities);
    std::vector<double> L(frame.pixel_count());
    for (size_t i = 0; i < L.size(); ++i) {
        const float* c = frame.pixel(i);
        L[i] = wt[0] * c[0] + wt[1] * c[1] + wt[2] * c[2];
    }
    const GaussianBank bank(L, W, H);
    std::mt19937 rng(1);
    std::vector<std::pair<int, int>> at;
    for (int i = 0; i < (quick ? 50 : 200); ++i)
        at.push_back({ int(rng() % unsigned(W)), int(rng() % unsigned(H)) });
    at.push_back({ 0, 0 });
    at.push_back({ W - 1, H - 1 });
    double worst = 0, forward_t = 0;
    std::vector<double> inverse_t;
    forward_t = timed([&] { GaussianBank b(L, W, H); });
    for (int i = 0; i <= kLocalScales; ++i) {
        const double sp = kLocalAlpha1 * std::pow(kLocalScaleRatio, i);
        std::vector<double> v;
        inverse_t.push_back(timed([&] { bank.convolve(sp, v); }));
        const int R = int(std::ceil(8 * sp)) + 2;
        const std::vector<double> k = local_kernel_1d(sp, R);
        for (auto [x, y] : at) {
            const double acc = reference::direct_2d_at(L, W, H, k, R, x, y);
            worst = std::max(worst, std::fabs(v[size_t(y) * W + x] - acc) / acc);
        }
    }
    md << "Gaussians (V_1 at s = 1.6^0 .. 1.6^8, the 9 that 8 scales need) against the direct double-precision "
          "2D convolution at "
       << at.size() << " sampled pixels of this frame: max relative error **" << fmt_num(worst)
       << "** (goal 1e-4). One forward 2D DCT " << fmt_fixed(forward_t, 3)
       << " s; then per scale s = 1.6^0 .. 1.6^8 (direct sums up to 1.6^2, one inverse DCT above; the cost does not "
          "grow with the scale):";
    for (double t : inverse_t)
        md << " " << fmt_fixed(t, 3);
    md << " s.\n";
    const std::string text = md.str();
    std::fputs(text.c_str(), stdout);
    if (!out_md.empty()) {
        std::ofstream f(out_md);
        f << text;
        if (!f)
            throw Error(out_md + ": cannot write");
    }
    return 0;
}

}  // namespace otm
