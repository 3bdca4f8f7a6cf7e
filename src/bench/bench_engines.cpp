// ocio-tonemap-bench engines: the speed/accuracy trade of every engine and LUT method, the
// statistics' subsampling, the memcpy floor, and the peers, measured side by side in one run.
#include "io/image_io.h"
#include "bench/bench.h"
#include "fs/output_file.h"

#include "config_builder.h"
#include "naming.h"
#include "core/image.h"
#include "engine/calibration.h"
#include "engine/tonemap.h"
#include "operators/registry.h"
#include "plugin.h"
#include "core/encoding.h"
#include "scenes/scenes.h"
#include "util/format.h"
#include "util/parallel.h"

#include <Imath/half.h>

#include <OpenImageIO/parallel.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace otm {

namespace {

namespace OCIO = OCIO_NAMESPACE;

struct Errors {
    double max8 = 0, p99_8 = 0, max10 = 0, p99_10 = 0, max_de = 0;
};

// Display-encoded output against the double-precision reference (sRGB-encoded, clipped)
Errors measure(const Image& out, const std::vector<double>& ref)
{
    Errors e;
    std::vector<float> d;
    d.reserve(out.pixel_count() * 3);
    for (size_t i = 0; i < out.pixel_count(); ++i) {
        double a[3], b[3];
        for (int c = 0; c < 3; ++c) {
            const double v = std::clamp(std::isnan(out.pixel(i)[c]) ? 0.0 : double(out.pixel(i)[c]), 0.0, 1.0);
            d.push_back(float(std::fabs(v - ref[i * 3 + c])));
            a[c] = srgb_decode(v);
            b[c] = srgb_decode(ref[i * 3 + c]);
        }
        if (i % 7 == 0)  // Delta E on a fixed 1-in-7 sample (it is costly)
            e.max_de = std::max(e.max_de, delta_e_itp(a, b));
    }
    std::vector<float> sorted = d;
    const size_t k = size_t(0.99 * double(sorted.size() - 1));
    std::nth_element(sorted.begin(), sorted.begin() + k, sorted.end());
    const double p99 = sorted[k], mx = *std::max_element(d.begin(), d.end());
    e.max8 = mx * 255, e.p99_8 = p99 * 255, e.max10 = mx * 1023, e.p99_10 = p99 * 1023;
    return e;
}

// Double-precision reference: the engine's math without float rounding, sRGB-encoded
std::vector<double> reference(const Image& in, const ToneSetup& t0, const LookDef& look)
{
    ToneSetup t = t0;
    t.to_xyz = rgb_to_xyz(in.chromaticities);
    t.from_xyz = invert(t.to_xyz);
    const Vec3 w = luminance_weights(in.chromaticities);
    std::vector<double> ref(in.pixel_count() * 3);
    OIIO::parallel_for(int64_t(0), int64_t(in.height), [&](int64_t y) {
        for (int x = 0; x < in.width; ++x) {
            const size_t i = size_t(y) * in.width + x;
            double o[3];
            tonemap_pixel(t, w, in.pixel(i), o);
            apply_gamut(GamutPolicy::Clip, w, o);
            for (int c = 0; c < 3; ++c)
                ref[i * 3 + c] = look.display_encoded ? gamma_encode(o[c], look.params.gamma) : srgb_encode(o[c]);
        }
    }, par(0));
    return ref;
}

template <class F>
double best_time(F&& f, int reps)
{
    double best = 1e30;
    for (int r = 0; r < reps; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        f();
        best = std::min(best, seconds_since(t0));
    }
    return best;
}

struct Row {
    std::string look, path;
    Errors e;
    double mpix1 = 0, mpixN = 0;
};

std::string g3(double v)
{
    char b[32];
    std::snprintf(b, sizeof b, "%.3g", v);
    return b;
}

// Copies `in` to `out` and applies a CPU processor to it row by row on nt threads (0: all)
void apply_rows(const OCIO::ConstCPUProcessorRcPtr& cpu, const Image& in, Image& out, int nt)
{
    out = in;
    OIIO::parallel_for(int64_t(0), int64_t(out.height), [&](int64_t y) {
        OCIO::PackedImageDesc d(out.pixel(size_t(y) * out.width), out.width, 1, 4);
        cpu->apply(d);
    }, par(nt));
}

// The look inline, its half-domain LUTs replaced by a log2 shaper and an N-entry LUT1D, with a
// fixed exposure, then the config's sRGB display encoding
OCIO::ConstProcessorRcPtr shaper_processor(const OCIO::ConstConfigRcPtr& config, const LookDef& look, int n,
                                           double exposure)
{
    Packaging pk;
    pk.files = false;
    pk.lut = LutMethod::Shaper;
    pk.shaper_size = n;
    pk.exposure = exposure;
    auto g = OCIO::GroupTransform::Create();
    g->appendTransform(look_transform(look, pk));
    g->appendTransform(OCIO::ColorSpaceTransform::Create());
    auto cst = OCIO::DynamicPtrCast<OCIO::ColorSpaceTransform>(g->getTransform(1));
    cst->setSrc(names::kSceneLinear);
    cst->setDst(names::kSRGBDisplay);
    auto cfg = config->createEditableCopy();
    cfg->setProcessorCacheFlags(OCIO::PROCESSOR_CACHE_OFF);
    return cfg->getProcessor(g);
}

bool has_step(const LookDef& look, PackStep::Kind k)
{
    for (const PackStep& s : look.package().steps)
        if (s.kind == k)
            return true;
    return false;
}

// Whether every LUT of the look takes linear input, so a log2 shaper can replace its half domain
bool shaper_applies(const LookDef& look)
{
    bool any = false;
    for (const PackStep& s : look.package().steps)
        if (s.kind == PackStep::Kind::HalfLut) {
            if (!s.linear_domain)
                return false;
            any = true;
        }
    return any;
}

}  // namespace

int bench_engines(const std::string& out_md, const std::string& out_csv, bool quick)
{
    const std::string config_path = std::string(OTM_SOURCE_DIR) + "/ocio/config.ocio";
    auto config = OCIO::Config::CreateFromFile(config_path.c_str());
    const int W = quick ? 480 : 1920, H = quick ? 270 : 1080;
    const Image img = make_scene("sunlit_interior", W, H);
    const Calibration cal = resolve_calibration(img, std::nullopt);
    const double mpix = double(W) * H / 1e6;
    const int threads = int(std::thread::hardware_concurrency());
    std::vector<Row> rows;
    std::ostringstream csv;
    csv << "look,path,max8,p99_8,max10,p99_10,max_dE_ITP,mpix_1thread,mpix_all\n";

    for (const LookDef& look : all_looks()) {
        if (quick && !(shaper_applies(look) && has_step(look, PackStep::Kind::ToxyY)))  // the luminance-curve looks
            continue;
        plugin::LookProcessor lp(config, look.name, names::kSceneLinear,
                                 look.display_encoded ? names::kDisplayLinear : names::kSRGBDisplay);
        const plugin::Adaptation ad = lp.adapt(img);
        const ToneSetup setup = lp.is_adaptive() ? ad.setup : resolve_setup(look.params, reference_stats(), reference_calibration());
        const std::vector<double> ref = reference(img, setup, look);
        const Display disp = look.display_encoded ? Display::Gamma : Display::SRGB;
        auto add = [&](const std::string& path, const Image& out, double t1, double tn) {
            Row r{ look.name, path, measure(out, ref), mpix / t1, mpix / tn };
            rows.push_back(r);
            csv << '"' << look.name << "\",\"" << path << "\"," << r.e.max8 << ',' << r.e.p99_8 << ',' << r.e.max10 << ','
                << r.e.p99_10 << ',' << r.e.max_de << ',' << r.mpix1 << ',' << r.mpixN << '\n';
        };
        // Exact engine (double math, float output)
        {
            Image out;
            const Vec3 w = luminance_weights(img.chromaticities);
            // (tens of ms a run: more runs, so that a burst of load on the shared machine rarely spans all)
            const double t1 = best_time([&] { apply_setup(out, img, setup, w, disp, look.params.gamma, 1); }, 5);
            const double tn = best_time([&] { apply_setup(out, img, setup, w, disp, look.params.gamma, 0); }, 5);
            add("exact engine", out, t1, tn);
        }
        // OCIO half-domain LUT, float input, at three optimisation levels
        for (auto [flag, name] : { std::pair{ OCIO::OPTIMIZATION_DEFAULT, "OCIO half-domain LUT, float in" },
                                   std::pair{ OCIO::OPTIMIZATION_LOSSLESS, "OCIO LOSSLESS" },
                                   std::pair{ OCIO::OPTIMIZATION_GOOD, "OCIO GOOD" } }) {
            plugin::LookProcessor p(config, look.name, names::kSceneLinear,
                                    look.display_encoded ? names::kDisplayLinear : names::kSRGBDisplay, flag);
            if (p.is_adaptive())
                p.set_exposure(ad.exposure);
            if (p.has_curve())  // the image's curve, as the reference's setup (an in-memory LUT)
                p.set_curve(ad.setup);
            Image out;
            const double t1 = best_time([&] { out = img; p.apply(out, 1, false); }, 3);
            const double tn = best_time([&] { out = img; p.apply(out, 0, false); }, 3);
            std::string label = name;
            if (p.has_curve() && flag == OCIO::OPTIMIZATION_DEFAULT)
                label = "OCIO image-curve LUT, float in";
            add(label, out, t1, tn);
        }
        // OCIO half-domain LUT, half input
        {
            auto cpu = lp.processor()->getOptimizedCPUProcessor(OCIO::BIT_DEPTH_F16, OCIO::BIT_DEPTH_F32, OCIO::OPTIMIZATION_DEFAULT);
            if (lp.is_adaptive()) {
                plugin::set_dynamic_exposure(cpu->getDynamicProperty(OCIO::DYNAMIC_PROPERTY_GRADING_PRIMARY),
                                             plugin::dynamic_value_for(ad.exposure, lp.grade_exposure()));
            }
            std::vector<half> hin(img.rgba.size());
            for (size_t i = 0; i < hin.size(); ++i)
                hin[i] = half(std::clamp(img.rgba[i], -65504.0f, 65504.0f));
            Image out = img;
            auto run = [&](int nt) {
                OIIO::parallel_for(int64_t(0), int64_t(H), [&](int64_t y) {
                    OCIO::PackedImageDesc src(&hin[size_t(y) * W * 4], W, 1, 4, OCIO::BIT_DEPTH_F16, 2, 8, 8 * W);
                    OCIO::PackedImageDesc dst(out.pixel(size_t(y) * W), W, 1, 4);
                    cpu->apply(src, dst);
                }, par(nt));
            };
            const double t1 = best_time([&] { run(1); }, 2), tn = best_time([&] { run(0); }, 2);
            add(lp.has_curve() ? "OCIO image-curve LUT, half in" : "OCIO half-domain LUT, half in", out, t1, tn);
        }
        // Log-shaper LUT1D of N entries (per-channel and luminance curves only)
        if (shaper_applies(look))
            for (int n : { 256, 1024, 4096, 16384 }) {
                auto cpu = shaper_processor(config, look, n, ad.exposure)->getDefaultCPUProcessor();
                Image out;
                const double t1 = best_time([&] { apply_rows(cpu, img, out, 1); }, 1);
                const double tn = best_time([&] { apply_rows(cpu, img, out, 0); }, 1);
                add("log-shaper LUT1D " + std::to_string(n), out, t1, tn);
            }
        // Baked 3D LUTs (what ociobakelut makes), against the look's default (non-adaptive) scale
        if (!look.display_encoded && !quick) {
            const ToneSetup def = resolve_setup(look.params, reference_stats(), reference_calibration());
            const std::vector<double> dref = reference(img, def, look);
            for (int n : { 17, 33, 65 }) {
                auto baker = OCIO::Baker::Create();
                baker->setConfig(config);
                baker->setFormat("resolve_cube");  // 1D shaper + 3D, as ociobakelut --format resolve_cube
                baker->setInputSpace(names::kSceneLinear);
                baker->setShaperSpace(names::kLog);
                baker->setLooks(look.name.c_str());
                baker->setTargetSpace(names::kSRGBDisplay);
                baker->setShaperSize(4096);
                baker->setCubeSize(n);
                const fs::path cube = fs::temp_directory_path() / ("otm-bench-" + look.id + "-" + std::to_string(n) + ".cube");
                {
                    std::ofstream f(cube);
                    baker->bake(f);
                }
                auto ft = OCIO::FileTransform::Create();
                ft->setSrc(cube.c_str());
                ft->setInterpolation(OCIO::INTERP_TETRAHEDRAL);
                auto raw = OCIO::Config::CreateRaw();
                auto cpu = raw->getProcessor(ft)->getDefaultCPUProcessor();
                Image out;
                const double t1 = best_time([&] { apply_rows(cpu, img, out, 1); }, 1);
                const double tn = best_time([&] { apply_rows(cpu, img, out, 0); }, 1);
                Row r{ look.name, "baked 3D LUT " + std::to_string(n) + " (default scale)", measure(out, dref), mpix / t1, mpix / tn };
                rows.push_back(r);
                csv << '"' << look.name << "\",\"" << r.path << "\"," << r.e.max8 << ',' << r.e.p99_8 << ',' << r.e.max10
                    << ',' << r.e.p99_10 << ',' << r.e.max_de << ',' << r.mpix1 << ',' << r.mpixN << '\n';
                fs::remove(cube);
            }
        }
        std::fprintf(stderr, "bench engines: %s done\n", look.name.c_str());
    }

    std::ostringstream md;
    md << "Image: built-in `sunlit_interior`, " << W << "x" << H << " RGBA float, " << g3(mpix) << " Mpix; " << threads
       << " threads for 'all'. Reference: the engine's math in double precision, sRGB-encoded. Errors are in "
          "display code values (8 and 10 bit); Delta E ITP (ITU-R BT.2124, 100 cd/m^2 white) on a 1-in-7 pixel "
          "sample. Dynamic scale: the plugin's, except for baked 3D LUTs (resolve_cube: a 4096-entry 1D shaper "
          "into Log2 Rec.709, 0.0007 to 46, then the cube), which cannot carry it and are compared at the look's "
          "default scale; their error comes from values outside the shaper's range and from the shaper's "
          "linear-domain sampling of dark values. OCIO GPU on Mesa (llvmpipe, a CPU rasteriser, so no throughput "
          "is given): within 1.3e-6 of OCIO CPU for every look (tests/test_gpu.cpp). OPTIMIZATION_DRAFT is not "
          "listed: it strips the dynamic property (the plugin refuses it).\n\n";
    md << "| look | path | max 8-bit | p99 8-bit | max 10-bit | p99 10-bit | max dE ITP | Mpix/s 1 thread | Mpix/s all |\n";
    md << "|---|---|---|---|---|---|---|---|---|\n";
    for (const Row& r : rows)
        md << "| " << r.look << " | " << r.path << " | " << g3(r.e.max8) << " | " << g3(r.e.p99_8) << " | " << g3(r.e.max10)
           << " | " << g3(r.e.p99_10) << " | " << g3(r.e.max_de) << " | " << g3(r.mpix1) << " | " << g3(r.mpixN) << " |\n";

    // Statistics: subsampled log-average
    md << "\n### Statistics: log-average at full resolution vs subsampled\n\n";
    md << "| stride | time (ms) | speed-up | log-average | error (stops) |\n|---|---|---|---|---|\n";
    const Image big = make_scene("sunlit_interior", quick ? 960 : 3840, quick ? 540 : 2160);
    const Vec3 wts = luminance_weights(big.chromaticities);
    double t_full = 0, la_full = 0, t4 = 0, stops4 = 0;
    for (int stride : { 1, 2, 4, 8, 16 }) {
        StatsOptions so;
        so.stride = stride;
        so.percentiles = false;  // the log-average (and min, max) only
        ImageStats st;
        const double t = best_time([&] { st = compute_stats(big, wts, so); }, 3);
        if (stride == 1)
            t_full = t, la_full = st.log_average;
        const double stops = std::fabs(std::log2(st.log_average / la_full));
        if (stride == 4)
            t4 = t, stops4 = stops;
        md << "| " << stride << " | " << g3(t * 1e3) << " | " << g3(t_full / t) << "x | " << g3(st.log_average) << " | "
           << g3(stops) << " |\n";
    }
    // An exposure error of e stops scales display-linear values by 2^e: at most (2^e - 1) * 255 codes
    md << "\nRecommended default: full resolution (stride 1). The whole pass takes " << g3(t_full * 1e3)
       << " ms on this 4K frame, so subsampling can save no more than that per frame, and its error is a "
          "bias that moves with the content from frame to frame. For interactive preview, stride 4: "
       << g3(t_full / t4) << "x faster for " << g3(stops4) << " stops, an exposure change of "
       << g3((std::exp2(stops4) - 1) * 100) << " % (at most " << g3((std::exp2(stops4) - 1) * 255)
       << " 8-bit codes before display encoding).\n";

    // The physical limit: memcpy of the same buffer, and the exact engine (stats + apply)
    const size_t bytes = big.rgba.size() * sizeof(float);
    PixelBuffer dst(big.rgba.size());  // the same allocator (huge pages) as the frame
    const double t_memcpy = best_time([&] { std::memcpy(dst.data(), big.rgba.data(), bytes); }, 5);
    // The same copy cut into row bands over all threads (what the memory system can give us)
    const size_t row_floats = size_t(big.width) * 4;
    const double t_parcopy = best_time([&] {
        OIIO::parallel_for(int64_t(0), int64_t(big.height), [&](int64_t y) {
            std::memcpy(dst.data() + size_t(y) * row_floats, big.rgba.data() + size_t(y) * row_floats,
                        row_floats * sizeof(float));
        }, par(0));
    }, 5);
    Image out4k;
    const double t_engine = best_time([&] {
        ToneResult r = tonemap_image(big, Params{}, Display::SRGB, cal);
        out4k = std::move(r.image);
    }, 4);
    md << "\n### The physical limit (" << big.width << "x" << big.height << " RGBA float, "
       << g3(double(bytes) / (1 << 20)) << " MiB, in memory, all threads)\n\n";
    md << "Ratios are to one `std::memcpy` of the buffer (the issue's measure); the parallel copy "
          "shows what all threads can move.\n\n";
    md << "| path | time (ms) | x memcpy | x parallel copy |\n|---|---|---|---|\n";
    auto limit_row = [&](const std::string& name, double t) {
        md << "| " << name << " | " << g3(t * 1e3) << " | " << g3(t / t_memcpy) << "x | " << g3(t / t_parcopy)
           << "x |\n";
    };
    limit_row("memcpy of the same buffer (one call)", t_memcpy);
    limit_row("copy in row bands, all threads", t_parcopy);
    {
        // In place, without allocating the output (what a host with its own buffer pays)
        StatsOptions so;
        so.percentiles = false;
        // (the frame is tone-mapped again each run: the cost does not depend on the values, and no
        // copy has to be timed and subtracted)
        Image work = big;
        const double t_inplace = best_time([&] {
            const ImageStats st = compute_stats(work, wts, so);
            const ToneSetup ts = resolve_setup(Params{}, st, cal);
            apply_setup(work, work, ts, wts, Display::SRGB, 2.2);
        }, 6);
        limit_row("exact engine, reinhard: statistics + apply in place (sRGB out)", t_inplace);
        ImageStats st;
        const double t_stats = best_time([&] { st = compute_stats(big, wts, so); }, 4);
        limit_row("of which statistics (log-average, min, max; float blocks, the default)", t_stats);
        StatsOptions precise = so;
        precise.precise = true;
        ImageStats sp;
        const double t_precise = best_time([&] { sp = compute_stats(big, wts, precise); }, 3);
        limit_row("statistics in double per pixel (StatsOptions::precise), for comparison: log-average "
                      + g3(std::fabs(st.log_average / sp.log_average - 1)) + " relative from the default's",
                  t_precise);
    }
    limit_row("exact engine, reinhard: statistics + apply into a new image", t_engine);

    const std::string report = "Machine: " + machine_description() + ".\n\n" + md.str();
    std::fputs(report.c_str(), stdout);
    OutputTransaction tx;  // the table and its CSV together
    if (!out_md.empty())
        tx.add(out_md, {}, false, "--out").write(report);
    if (!out_csv.empty())
        tx.add(out_csv, {}, false, "--csv").write(csv.str());
    tx.commit();
    return 0;
}

}  // namespace otm

namespace otm {

namespace {
double time_command(const std::string& cmd, int reps)
{
    return best_time([&] {
        if (std::system((cmd + " >/dev/null 2>&1").c_str()) != 0)
            throw Error("bench peers: command failed: " + cmd);
    }, reps);
}
std::string q(const std::string& s) { return "'" + s + "'"; }
}  // namespace

int bench_peers(const std::string& self, const std::string& shared_hdr, const std::string& work, const std::string& out_md,
                bool quick)
{
    namespace fs = std::filesystem;
    fs::create_directories(work);
    const std::string config = std::string(OTM_SOURCE_DIR) + "/ocio/config.ocio";
    // Inputs: a 4K half EXR from the scene generator, and real images without non-positive pixels
    std::vector<std::pair<std::string, std::string>> inputs;
    {
        const Image s = make_scene("sunlit_interior", quick ? 960 : 3840, quick ? 540 : 2160);
        WriteOptions wo;
        wo.depth = PixelDepth::Half;
        wo.write_alpha = false;
        wo.white_luminance = s.white_luminance;
        const std::string p = work + "/scene4k.exr";
        write_image(p, s, wo);
        inputs.push_back({ quick ? "sunlit_interior 960x540 (half)" : "sunlit_interior 3840x2160 (half)", p });
    }
    if (!shared_hdr.empty() && fs::is_directory(shared_hdr))
        for (const char* f : { "ScanLines/MtTamWest.exr", "ScanLines/Cannon.exr", "Tiles/GoldenGate.exr", "ScanLines/Desk.exr" })
            inputs.push_back({ f, shared_hdr + "/" + f });
    std::ostringstream md;
    md << "| input | I/O floor (oiiotool copy, s) | ours end to end (s) | ours processing, end to end - floor (s) "
          "| ours processing in process (s) | pfstmo processing / ours in process "
          "| oiiotool --ociolook processing (s) | pfstmo_reinhard02 processing (s) | pfstmo / ours end-to-end processing "
          "| tone mapping over I/O floor | max rel. diff vs pfstmo |\n";
    md << "|---|---|---|---|---|---|---|---|---|---|---|\n";
    const int reps = quick ? 1 : 3, pair_reps = quick ? 1 : 6;
    for (const auto& [name, in] : inputs) {
        const std::string o = work + "/out.exr";
        const std::string floor_cmd = "oiiotool " + q(in) + " -d half --compression zip -o " + q(o);
        const std::string ours_cmd = q(self) + " apply " + q(in) + " -o " + q(work + "/ours.exr")
                                     + " --operator reinhard --key 0.18 --white max --delta 1e-5 --display linear --gamut none --depth half";
        // The floor and ours alternate, so that drift in the shared machine's speed hits both
        double floor_t = 1e30, ours_t = 1e30;
        for (int i = 0; i < pair_reps; ++i) {
            floor_t = std::min(floor_t, time_command(floor_cmd, 1));
            ours_t = std::min(ours_t, time_command(ours_cmd, 1));
        }
        const double look_t = time_command("oiiotool --colorconfig " + q(config) + " " + q(in)
                                               + " --ociolook:from=\"Linear Rec.709\":to=\"Display Linear\" \"Photographic key 0.18\""
                                                 " -d half --compression zip -o " + q(o),
                                           reps);
        const double pfs_floor = time_command("pfsinexr " + q(in) + " | pfsoutexr " + q(o), reps);
        const double pfs_t = time_command("pfsinexr " + q(in) + " | pfstmo_reinhard02 --key 0.18 | pfsoutexr " + q(work + "/pfs.exr"), reps);
        // Our processing measured inside one process as well: statistics + apply on the decoded frame
        // (the end-to-end difference below is noise-limited once it is a few per cent of the floor)
        // The peer's operator and options, as on our command line above
        Params pp = make_params("reinhard", OptionMap({ { "--key", "0.18" }, { "--white", "max" }, { "--delta", "1e-5" } }));
        pp.gamut = GamutPolicy::None;
        // (in place, again on its own output each run, as the in-memory engine row: the cost does
        // not depend on the values, and no copy has to be timed and subtracted)
        Image frame = read_image(in);
        const Calibration dcal = resolve_calibration(frame, std::nullopt);
        const double inproc_t = best_time([&] {
            ToneResult tr = tonemap_image(std::move(frame), pp, Display::Linear, dcal);
            frame = std::move(tr.image);
        }, 3);
        // Processing as the difference of two timings: below 2 % of the floor it is noise, not speed
        const double ours_proc = ours_t - floor_t, pfs_proc = pfs_t - pfs_floor;
        const double noise = 0.02 * floor_t;
        // Accuracy against pfstmo (which fails on non-positive pixels)
        const Image a = read_image(work + "/ours.exr"), b = read_image(work + "/pfs.exr");
        double worst = 0;
        size_t garbage = 0;
        for (size_t i = 0; i < a.pixel_count(); ++i)
            for (int c = 0; c < 3; ++c) {
                const double x = a.pixel(i)[c], y = b.pixel(i)[c];
                if (y >= 65504 || !std::isfinite(y))
                    ++garbage;
                worst = std::max(worst, std::fabs(x - y) / std::max({ std::fabs(x), std::fabs(y), 1e-6 }));
            }
        const std::string acc = garbage > a.pixel_count() ? "pfstmo output invalid (" + std::to_string(garbage / 3)
                                                                 + " pixels at 65504 or NaN: non-positive input)"
                                                           : g3(worst);
        const std::string speed = pfs_proc <= 0.02 * pfs_floor ? "pfstmo within its I/O noise"
                                  : ours_proc > noise          ? g3(pfs_proc / ours_proc) + "x"
                                                               : "ours within the I/O noise (< " + g3(noise) + " s)";
        const std::string inproc_speed = pfs_proc <= 0.02 * pfs_floor ? "pfstmo within its I/O noise"
                                                                      : g3(pfs_proc / inproc_t) + "x";
        md << "| " << name << " | " << g3(floor_t) << " | " << g3(ours_t) << " | " << g3(ours_proc) << " | "
           << g3(inproc_t) << " | " << inproc_speed << " | "
           << g3(look_t - floor_t) << " | " << g3(pfs_proc) << " | " << speed << " | "
           << g3(100 * ours_proc / floor_t) << " % | " << acc << " |\n";
        std::fprintf(stderr, "bench peers: %s done\n", name.c_str());
    }
    const std::string report = "Machine: " + machine_description() + ". Best of " + std::to_string(reps)
                               + " runs of each command (" + std::to_string(pair_reps)
                               + ", alternating, for the I/O floor and ours). Processing = end to end minus the I/O floor of the same "
                                 "tool chain (oiiotool copy for ours and oiiotool; pfsinexr | pfsoutexr for pfstmo). "
                                 "Ours: `apply --operator reinhard --key 0.18 --white max --delta 1e-5 --display linear "
                                 "--depth half`, the settings pfstmo_reinhard02 uses. Ours reads half EXRs natively and widens "
                                 "and narrows them on all threads, so its I/O can beat the floor's: a negative "
                                 "processing time means ours ran faster end to end than the plain copy. On the small real "
                                 "images (under 1.1 Mpix) processing is the difference of two timings of about 0.3 s and "
                                 "lies within their run-to-run noise; the 4K frame is the measurement. 'In process' times the same "
                                 "statistics + apply on the decoded frame inside one process (best of 3), the "
                                 "noise-free measure of our processing; pfstmo's processing is its pipeline minus "
                                 "pfsinexr | pfsoutexr.\n\n"
                               + md.str();
    std::fputs(report.c_str(), stdout);
    if (!out_md.empty())
        write_file_guarded(out_md, report, {}, "--out");
    return 0;
}

}  // namespace otm
