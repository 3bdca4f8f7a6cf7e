// ocio-tonemap-bench curve-grades: a per-image curve's grade file (histogram adjustment, grades.h),
// its size against its error, for LUTs of several sizes: each through OCIO's CPU processor
// against the exact curve (double), over the curve's whole range and 4 stops below, on the
// built-in scenes and, with --shared, the Rec.709 photographs of ../shared/hdr.
#include "bench/bench.h"

#include "config_builder.h"
#include "core/encoding.h"
#include "grades.h"
#include "io/image_io.h"
#include "operators/registry.h"
#include "plugin.h"
#include "scenes/scenes.h"
#include "util/format.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

namespace fs = std::filesystem;

namespace otm {

namespace {

struct CurveError {
    double linear = 0, code10 = 0;
};

// The curve of `t` as a grade of `nodes` entries, through OCIO, against t.curve
CurveError grade_error(const LookDef& look, const ToneSetup& t, int nodes, size_t& bytes)
{
    const OCIO::GroupTransformRcPtr g = curve_grade_transform(look, t, nodes, "bench");
    bytes = grade_clf_text(g).size();
    const auto cpu = OCIO::Config::CreateRaw()->getProcessor(g)->getDefaultCPUProcessor();
    const CurveTable c = curve_table(t, nodes);
    CurveError e;
    std::vector<float> px;
    std::vector<double> L;
    for (double s = c.lo_stops - 4; s <= c.hi_stops + 1; s += 0.002) {
        L.push_back(double(float(std::exp2(s))));
        px.insert(px.end(), { 0.3127f, 0.329f, float(L.back()) });
    }
    OCIO::PackedImageDesc d(px.data(), long(L.size()), 1, 3);
    cpu->apply(d);
    for (size_t i = 0; i < L.size(); ++i) {
        const double o = px[3 * i + 2], x = t.curve(L[i]);
        e.linear = std::max(e.linear, std::fabs(o - x));
        e.code10 = std::max(e.code10, std::fabs(srgb_encode(std::clamp(o, 0.0, 1.0)) - srgb_encode(x)) * 1023);
    }
    return e;
}

}  // namespace

int bench_curve_grades(const std::string& shared, const std::string& out_md)
{
    const LookDef* look = nullptr;
    for (const LookDef& l : all_looks())
        if (has_curve_grade(l) && !look)
            look = &l;
    if (!look)
        throw Error("curve-grades: no look with a per-image curve");
    // The images: built-in scenes, then the Rec.709 photographs
    std::vector<std::pair<std::string, Image>> images;
    for (const char* s : { "sunlit_interior", "night_street", "overcast", "lights" })
        images.emplace_back(s, make_scene(s, 480, 320));
    const char* photos[] = { "ScanLines/Desk.exr", "ScanLines/StillLife.exr", "ScanLines/CandleGlass.exr",
                             "ScanLines/MtTamWest.exr", "ScanLines/Cannon.exr", "Tiles/GoldenGate.exr" };
    if (!shared.empty())
        for (const char* p : photos) {
            const fs::path f = fs::path(shared) / p;
            if (fs::is_regular_file(f))
                images.emplace_back(fs::path(p).stem().string(), read_image(f.string()));
        }
    std::vector<ToneSetup> setups;
    for (const auto& [name, img] : images)
        setups.push_back(plugin::measure(img, *look).setup);
    const int budgets[] = { 102, 203, 405, 607, 809, 1201, 2021, kPluginCurveNodes };
    std::ostringstream md;
    md << "Look '" << look->name << "' (`" << look->op().name() << "` at its defaults). Each image's curve as a grade "
          "file of at most N LUT entries (11 per histogram bin at the file's " << kCurveGradeNodes << "; the plugin's "
          "in-memory LUT at most " << kPluginCurveNodes << "), through OCIO " << OCIO::GetVersion() << "'s CPU processor "
          "against the exact curve in double, over log2 L from 4 stops below the curve's range to 1 above it in "
          "steps of 0.002 stops. " << images.size() << " images: ";
    for (size_t i = 0; i < images.size(); ++i)
        md << (i ? ", " : "") << images[i].first;
    md << ". Worst image per row.\n\n| N (max entries) | entries | CLF bytes | max display-linear | max 10-bit sRGB codes |\n"
          "|---|---|---|---|---|\n";
    for (int n : budgets) {
        CurveError worst;
        size_t bytes = 0, entries = 0;
        for (const ToneSetup& t : setups) {
            size_t b = 0;
            const CurveError e = grade_error(*look, t, n, b);
            worst.linear = std::max(worst.linear, e.linear);
            worst.code10 = std::max(worst.code10, e.code10);
            bytes = std::max(bytes, b);
            entries = std::max(entries, curve_table(t, n).values.size());
        }
        md << "| " << n << (n == kCurveGradeNodes ? " (grade files)" : n == kPluginCurveNodes ? " (plugin)" : "")
           << " | " << entries << " | " << bytes << " | " << fmt_num(worst.linear) << " | " << fmt_fixed(worst.code10, 4)
           << " |\n";
        std::fprintf(stderr, "curve-grades: %d entries done\n", n);
    }
    const std::string text = md.str();
    if (out_md.empty())
        std::fputs(text.c_str(), stdout);
    else {
        std::ofstream(out_md) << "# A per-image curve's grade file: size against error\n\nGenerated by "
                                 "`ocio-tonemap-bench curve-grades --shared ../shared/hdr/openexr-images` "
                                 "(scripts/bench.sh).\n\n"
                              << text;
        std::fprintf(stderr, "wrote %s\n", out_md.c_str());
    }
    return 0;
}

}  // namespace otm
