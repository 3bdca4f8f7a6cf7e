// ocio-tonemap-bench: speed measured side by side in one run (see docs/benchmarks.md).
#include "bench/bench.h"
#include "fs/output_file.h"

#include "options/args.h"
#include "core/image.h"
#include "filters/bloom.h"
#include "scenes/scenes.h"
#include "util/format.h"

#include <OpenImageIO/sysutil.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <thread>

namespace otm {

double bench_median(std::vector<double> v)
{
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

double bench_seconds(const std::function<void()>& f)
{
    const auto t0 = std::chrono::steady_clock::now();
    f();
    return seconds_since(t0);
}

std::string machine_description()
{
    std::ostringstream m;
    m << OIIO::Sysutil::physical_memory() / (1024.0 * 1024 * 1024) << " GiB, " << std::thread::hardware_concurrency()
      << " hardware threads";
    std::ifstream cpu("/proc/cpuinfo");
    std::string line;
    while (std::getline(cpu, line))
        if (line.rfind("model name", 0) == 0) {
            m << ", " << line.substr(line.find(':') + 2);
            break;
        }
    return m.str();
}

namespace {

using Planes = std::vector<std::vector<double>>;

Planes planes_of(const Image& img)
{
    Planes p(3, std::vector<double>(img.pixel_count()));
    for (size_t i = 0; i < img.pixel_count(); ++i)
        for (int c = 0; c < 3; ++c)
            p[c][i] = img.pixel(i)[c];
    return p;
}

struct Row {
    std::string size, method;
    double radius, seconds;
    bool estimated;
    double max_rel = -1, mean_rel = -1, peak_rel = -1;  // against direct
};

}  // namespace

int bench_bloom(const std::string& out_path, bool quick)
{
    struct Size {
        const char* name;
        int w, h;
    };
    std::vector<Size> sizes = { { "1080p", 1920, 1080 }, { "4K", 3840, 2160 } };
    std::vector<double> radii = { 8, 32, 128 };
    if (quick) {
        sizes = { { "360p", 640, 360 } };
        radii = { 8, 32 };
    }
    std::vector<Row> rows;
    for (const Size& s : sizes) {
        const Image img = make_scene("lights", s.w, s.h);
        const Planes src = planes_of(img);
        for (double r : radii) {
            // direct: on a band of rows through the middle when the full frame would take long,
            // scaled to the frame (cost per interior row is constant)
            const int band = std::min(s.h, quick ? s.h : std::max(8, int(4e7 / (s.w * M_PI * r * r))));
            const int y0 = (s.h - band) / 2;
            // Best of 3 (timings on a shared 2-core machine vary by tens of per cent)
            Planes d = src;
            double td = 1e30;
            for (int rep = 0; rep < 3; ++rep) {
                d = src;
                const auto t0 = std::chrono::steady_clock::now();
                bloom_direct_rows(d, s.w, s.h, r, y0, y0 + band);
                td = std::min(td, seconds_since(t0) * double(s.h) / band);
            }
            rows.push_back({ s.name, "direct", r, td, band < s.h });
            for (BloomMethod m : { BloomMethod::FFT, BloomMethod::Fast }) {
                Planes p = src;
                double t = 1e30;
                for (int rep = 0; rep < 5; ++rep) {
                    p = src;
                    const auto t0 = std::chrono::steady_clock::now();
                    bloom_planes(p, s.w, s.h, r, m);
                    t = std::min(t, seconds_since(t0));
                }
                Row row{ s.name, bloom_method_name(m), r, t, false };
                // Error against direct on the band
                double worst = 0, mean = 0, worst_abs = 0, peak = 0;
                size_t n = 0;
                for (int c = 0; c < 3; ++c)
                    for (int y = y0; y < y0 + band; ++y)
                        for (int x = 0; x < s.w; ++x) {
                            const size_t i = size_t(y) * s.w + x;
                            const double e = std::fabs(p[c][i] - d[c][i]) / std::max(std::fabs(d[c][i]), 1e-30);
                            worst = std::max(worst, e);
                            worst_abs = std::max(worst_abs, std::fabs(p[c][i] - d[c][i]));
                            peak = std::max(peak, std::fabs(d[c][i]));
                            mean += e;
                            ++n;
                        }
                row.max_rel = worst;
                row.mean_rel = mean / double(n);
                row.peak_rel = worst_abs / peak;
                rows.push_back(row);
            }
            std::fprintf(stderr, "bench bloom: %s r = %g done\n", s.name, r);
        }
    }
    // Table
    std::ostringstream md;
    md << "| frame | r (px) | method | time (s) | speed-up over direct | max error / pixel | mean error / pixel | max error / frame peak |\n";
    md << "|---|---|---|---|---|---|---|---|\n";
    for (const Row& row : rows) {
        double direct = 0;
        for (const Row& o : rows)
            if (o.size == row.size && o.radius == row.radius && o.method == "direct")
                direct = o.seconds;
        auto g3 = [](double v) {
            char b[32];
            std::snprintf(b, sizeof b, "%.3g", v);
            return std::string(b);
        };
        char buf[320];
        std::snprintf(buf, sizeof buf, "| %s | %g | %s | %.3f%s | %s | %s | %s | %s |\n", row.size.c_str(), row.radius,
                      row.method.c_str(), row.seconds, row.estimated ? " (est.)" : "",
                      row.method == "direct" ? "1x" : (g3(direct / row.seconds) + "x").c_str(),
                      row.max_rel < 0 ? "reference" : g3(row.max_rel).c_str(),
                      row.mean_rel < 0 ? "reference" : g3(row.mean_rel).c_str(),
                      row.peak_rel < 0 ? "reference" : g3(row.peak_rel).c_str());
        md << buf;
    }
    // The targets of the bloom issue
    auto find = [&](const std::string& size, const std::string& m, double r) {
        for (const Row& o : rows)
            if (o.size == size && o.method == m && o.radius == r)
                return o.seconds;
        return std::nan("");
    };
    std::ostringstream notes;
    for (const Size& s : sizes) {
        notes << "- " << s.name << ": fft at r = 32 is " << fmt_num(find(s.name, "direct", 32) / find(s.name, "fft", 32))
              << "x faster than direct (target >= 50x)";
        if (!quick)
            notes << "; fft at r = 128 costs " << fmt_num(find(s.name, "fft", 128) / find(s.name, "fft", 8))
                  << "x fft at r = 8 (target <= 1.3x)";
        notes << ".\n";
    }
    const std::string report = "Machine: " + machine_description() + ". All threads. Scene: built-in `lights`. "
                               "Best of 3 (direct) or 5 (fft, fast) runs.\n"
                               "fft (double) and fast (float) run pocketfft (third_party/pocketfft; "
                               "docs/bloom-fft-comparison.md has the run that replaced the kissfft lanes).\n"
                               "Direct times marked (est.) were measured on a band of rows through the middle of "
                               "the frame and scaled to the frame height; errors are against direct on that band "
                               "(relative to each pixel's direct value).\n\n"
                               + md.str() + "\n" + notes.str();
    std::fputs(report.c_str(), stdout);
    if (!out_path.empty()) {
        write_file_guarded(out_path, "# Bloom benchmark\n\nGenerated by `build/bin/ocio-tonemap-bench bloom --out " + out_path
                                         + "`.\n\n" + report,
                           {}, "--out");
    }
    return 0;
}

}  // namespace otm
