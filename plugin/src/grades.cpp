#include "grades.h"

#include "config_builder.h"
#include "naming.h"
#include "operators/registry.h"
#include "engine/stats_json.h"
#include "engine/temporal.h"
#include "fs/input_file.h"
#include "fs/output_file.h"
#include "util/format.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

namespace fs = std::filesystem;

namespace otm {

std::string grade_file(const LookDef& look) { return look_scale_file(look.id); }

std::string curve_grade_file(const LookDef& look) { return look.id + "_curve.clf"; }

std::string grade_transform_id(const std::string& file) { return transform_id(file.substr(0, file.rfind('.'))); }

bool ends_with(const std::string& s, const std::string& tail)
{
    return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

bool has_curve_grade(const LookDef& look)
{
    const LookPackage p = look.package();
    return std::any_of(p.steps.begin(), p.steps.end(),
                       [](const PackStep& s) { return s.kind == PackStep::Kind::DynamicCurve; });
}

temporal::Target look_target(const LookDef& look, const plugin::Adaptation& a)
{
    temporal::Target t;
    t.exposure = a.measured ? a.exposure : temporal::kNaN;
    if (a.measured && has_curve_grade(look))
        t.values = look.op().adaptive_values(a.setup);
    return t;
}

ToneSetup look_setup(const LookDef& look, const temporal::Target& planned)
{
    ToneSetup t = look.op().resolve(look.params, reference_stats(), reference_calibration());
    look.op().set_adaptive_values(t, planned.values);
    if (std::isfinite(planned.exposure))
        t.scale = std::exp2(planned.exposure);
    return t;
}

OCIO::GroupTransformRcPtr curve_grade_transform(const LookDef& look, const ToneSetup& t, int max_nodes,
                                                const std::string& description, const LookGrade* m,
                                                const std::string& source)
{
    const CurveTable c = curve_table(t, max_nodes);
    auto g = OCIO::GroupTransform::Create();
    OCIO::FormatMetadata& md = g->getFormatMetadata();
    md.setID(grade_transform_id(curve_grade_file(look)).c_str());
    md.addChildElement(OCIO::METADATA_DESCRIPTION, description.c_str());
    md.addChildElement(OCIO::METADATA_INFO, "");
    OCIO::FormatMetadata& info = md.getChildElement(md.getNumChildrenElements() - 1);
    const auto add = [&](const char* k, const std::string& v) { info.addChildElement(k, v.c_str()); };
    if (!source.empty())
        add("Source", source);
    add("Look", look.name);
    add("Operator", look.op().name());
    add("DomainLog2", fmt_full(c.lo_stops) + " " + fmt_full(c.hi_stops) + " (linear in L below)");
    add("Nodes", std::to_string(c.values.size()) + " (" + std::to_string(c.per_interval) + " per interval of the curve's "
                     + std::to_string(c.intervals) + ", and one interval for L in [0, 2^" + fmt_num(c.lo_stops) + "])");
    if (m) {
        add("ScaleStops", fmt_full(m->adaptation.exposure));
        add("NitsPerUnit", fmt_full(m->adaptation.calibration.nits_per_unit) + " (" + m->adaptation.calibration.source + ")");
        add("Width", std::to_string(m->adaptation.stats.width));
        add("Height", std::to_string(m->adaptation.stats.height));
    }
    add("Explain", t.explain);
    // x and y: the linear segment below 2, y = 1 x + (log2(2) + 1 - 2) = x exactly. L: log2 L
    // from [lo - d, hi] (d one interval of the grid) into [0, 1] above the break 2^lo, and below
    // it the linear segment from 0 at L = 0 to the log side's d / (hi - lo + d) at the break
    const double lo = c.domain_lo_stops(), a = 1.0 / (c.hi_stops - lo), brk_L = std::exp2(c.lo_stops);
    const double brk[3] = { 2.0, 2.0, brk_L };
    auto log = OCIO::LogCameraTransform::Create(brk);
    log->setBase(2.0);
    const double log_slope[3] = { 1.0, 1.0, a }, log_offset[3] = { 1.0, 1.0, -lo * a };
    const double one[3] = { 1.0, 1.0, 1.0 }, zero[3] = { 0.0, 0.0, 0.0 };
    const double linear[3] = { 1.0, 1.0, a * (c.lo_stops - lo) / brk_L };
    log->setLogSideSlopeValue(log_slope);
    log->setLogSideOffsetValue(log_offset);
    log->setLinSideSlopeValue(one);
    log->setLinSideOffsetValue(zero);
    log->setLinearSlopeValue(linear);
    g->appendTransform(log);
    auto lut = OCIO::Lut1DTransform::Create();
    const unsigned n = unsigned(c.values.size());
    lut->setLength(n);
    for (unsigned k = 0; k < n; ++k) {
        const float id = float(double(k) / (n - 1));
        lut->setValue(k, id, id, float(c.values[k]));
    }
    lut->setInterpolation(OCIO::INTERP_LINEAR);
    g->appendTransform(lut);
    return g;
}

std::vector<LookGrade> measure_grades(const OCIO::ConstConfigRcPtr& config, const Image& src,
                                      std::optional<double> nits, int nthreads)
{
    // The config's looks work in Linear Rec.709 (as apply --engine ocio converts)
    const Image* img = &src;
    Image converted;
    if (!src.chromaticities.approx_equal(rec709_chromaticities(), 1e-5)) {
        converted = src;
        convert_primaries(converted, rec709_chromaticities());
        img = &converted;
    }
    std::vector<LookGrade> out;
    for (const std::string& name : tagged_looks(config)) {
        LookGrade g;
        g.look = recognise_look(config, name);
        if (!g.look.adaptive())
            continue;
        g.adaptation = plugin::measure(*img, g.look, nits, nthreads);
        g.default_exposure = look_default_exposure(g.look);
        out.push_back(std::move(g));
    }
    return out;
}

OCIO::GroupTransformRcPtr grade_transform(const LookDef& look, double exposure, const std::string& description,
                                          const LookGrade* m, const std::string& source)
{
    auto g = OCIO::GroupTransform::Create();
    OCIO::FormatMetadata& md = g->getFormatMetadata();
    md.setID(grade_transform_id(grade_file(look)).c_str());
    md.addChildElement(OCIO::METADATA_DESCRIPTION, description.c_str());
    if (m) {
        // The measured statistics, one element each (CTF <Info> is free-form metadata)
        md.addChildElement(OCIO::METADATA_INFO, "");
        OCIO::FormatMetadata& info = md.getChildElement(md.getNumChildrenElements() - 1);
        const ImageStats& s = m->adaptation.stats;
        const auto add = [&](const char* k, const std::string& v) { info.addChildElement(k, v.c_str()); };
        add("Source", source);
        add("Look", look.name);
        add("Operator", look.op().name());
        add("Scale", fmt_full(m->adaptation.setup.scale));
        add("ScaleStops", fmt_full(m->adaptation.exposure));
        add("ViewerExposureStops", fmt_full(m->viewer_exposure()));
        add("LogAverage", fmt_full(s.log_average));
        add("Delta", fmt_full(s.delta));
        add("Min", fmt_full(s.min));
        add("Max", fmt_full(s.max));
        if (stats_options(look.params).percentiles)
            add("P99_9", fmt_full(s.p999));
        add("NitsPerUnit", fmt_full(m->adaptation.calibration.nits_per_unit) + " (" + m->adaptation.calibration.source + ")");
        add("Width", std::to_string(s.width));
        add("Height", std::to_string(s.height));
        add("Explain", m->adaptation.setup.explain);
    }
    const double s = std::exp2(exposure);
    const double m44[16] = { s, 0, 0, 0, 0, s, 0, 0, 0, 0, s, 0, 0, 0, 0, 1 };
    auto mt = OCIO::MatrixTransform::Create();
    mt->setMatrix(m44);
    g->appendTransform(mt);
    return g;
}

std::string grade_clf_text(const OCIO::GroupTransformRcPtr& g)
{
    std::ostringstream os;
    g->write(OCIO::Config::CreateRaw(), "Academy/ASC Common LUT Format", os);
    return os.str();
}

double read_grade_exposure(const std::string& path)
{
    // Before OCIO opens it: a FIFO would block, a device never end
    check_input_file(path, kGradesVar, "a grade file (.clf)", kMaxGradeFileBytes);
    OCIO::ConstGroupTransformRcPtr g;
    try {
        auto ft = OCIO::FileTransform::Create();
        ft->setSrc(path.c_str());
        g = OCIO::Config::CreateRaw()->getProcessor(ft)->createGroupTransform();
    } catch (const OCIO::Exception& e) {
        throw Error(std::string(kGradesVar) + ": " + path + ": cannot read the grade (" + one_line(e.what()) + ")");
    }
    // A product of uniform diagonal matrices (OCIO may have dropped an identity one)
    double s = 1.0;
    for (int i = 0; i < g->getNumTransforms(); ++i) {
        auto m = OCIO::DynamicPtrCast<const OCIO::MatrixTransform>(g->getTransform(i));
        double v[16], off[4];
        if (m) {
            m->getMatrix(v);
            m->getOffset(off);
        }
        if (!m || v[1] || v[2] || v[4] || v[6] || v[8] || v[9] || v[0] != v[5] || v[0] != v[10] || off[0] || off[1]
            || off[2] || !(v[0] > 0) || !std::isfinite(v[0]))
            throw Error(std::string(kGradesVar) + ": " + path
                        + ": not a grade (expected one uniform positive scale, as analyze --write-grades writes)");
        s *= v[0];
    }
    return std::log2(s);
}

std::vector<std::string> write_grades(const std::string& dir, const std::vector<LookGrade>& grades,
                                      const std::string& source)
{
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir, ec))
        throw Error("--write-grades: " + dir + ": cannot create the folder (" + ec.message() + ")");
    // Build every file in memory first, so a failure leaves nothing half-written
    std::vector<std::pair<fs::path, std::string>> files;
    const std::string name = fs::path(source).filename().string();
    for (const LookGrade& g : grades) {
        const std::string desc = "Grade of look '" + g.look.name + "' for " + name + ": scale "
                                 + fmt_num(g.adaptation.setup.scale) + " = 2^" + fmt_num(g.adaptation.exposure)
                                 + ", measured by ocio-tonemap analyze --write-grades. Read through $"
                                 + kGradesVar + ".";
        files.emplace_back(fs::path(dir) / grade_file(g.look),
                           grade_clf_text(grade_transform(g.look, g.adaptation.exposure, desc, &g, name)));
        if (has_curve_grade(g.look))
            files.emplace_back(fs::path(dir) / curve_grade_file(g.look),
                               grade_clf_text(curve_grade_transform(
                                   g.look, g.adaptation.setup, kCurveGradeNodes,
                                   "Curve of look '" + g.look.name + "' for " + name + " over log2 of the scaled "
                                       "luminance, measured by ocio-tonemap analyze --write-grades. Read through $"
                                       + kGradesVar + ", after the scale of " + grade_file(g.look) + ".",
                                   &g, name)));
    }
    // Every file through the guarded writer, committed together: all of them, or none
    OutputTransaction tx;
    std::vector<std::pair<OutputFile*, const std::string*>> outputs;
    for (const auto& [path, text] : files)
        outputs.emplace_back(&tx.add(path.string(), { source }, false, "--write-grades"), &text);
    for (const auto& [file, text] : outputs)
        file->write(*text);
    tx.commit();
    std::vector<std::string> written;
    for (const auto& [path, text] : files)
        written.push_back(path.string());
    return written;
}

static const char* primaries_name(const Chromaticities& c)
{
    if (c.approx_equal(acescg_chromaticities(), 1e-3))
        return "ACES AP1 (ACEScg)";
    if (c.approx_equal(ap0_chromaticities(), 1e-3))
        return "ACES AP0 (ACES2065-1)";
    if (c.approx_equal(rec709_chromaticities(), 1e-3))
        return "Rec.709";
    return nullptr;
}

std::string primaries_warning(const std::string& path, const Image& img, std::optional<WorkingSpace> declared,
                              bool hosts)
{
    if (!img.chromaticities_from_file)
        return "";
    const char* file = primaries_name(img.chromaticities);
    std::string w;
    if (declared && !img.chromaticities.approx_equal(chromaticities_of(*declared), 1e-3))
        w = "warning: " + path + ": its chromaticities attribute says " + (file ? file : "custom primaries")
            + " but --working-space says " + (*declared == WorkingSpace::ACEScg ? "acescg" : "rec709")
            + "; the attribute wins.\n";
    if (hosts && !img.chromaticities.approx_equal(rec709_chromaticities(), 1e-3)) {
        const std::string space = file && std::string(file).find("AP1") != std::string::npos ? names::kACEScg
                                  : file && std::string(file).find("AP0") != std::string::npos ? names::kACES2065
                                                                                               : "";
        w += "warning: " + path + ": its chromaticities attribute says " + (file ? file : "custom primaries")
             + "; OCIO hosts tag EXRs 'Linear' (Linear Rec.709) and ignore it: "
             + (space.empty() ? std::string("convert it to Rec.709 primaries first")
                              : "set the input colour space to '" + space + "' there (oiiotool --iscolorspace "
                                    + space + "; Blender: the image's Color Space)")
             + ".\n";
    }
    return w;
}

GradeInEffect grade_in_effect(const OCIO::ConstConfigRcPtr& cfg, const std::string& look)
{
    GradeInEffect g;
    auto l = cfg ? cfg->getLook(look.c_str()) : nullptr;
    auto group = l ? OCIO::DynamicPtrCast<const OCIO::GroupTransform>(l->getTransform()) : nullptr;
    for (int i = 0; group && i < group->getNumTransforms(); ++i)
        if (auto f = OCIO::DynamicPtrCast<const OCIO::FileTransform>(group->getTransform(i)))
            if (const std::string src = f->getSrc(); src.find(std::string("$") + kGradesVar) != std::string::npos) {
                std::string path;
                try {
                    path = cfg->getCurrentContext()->resolveFileLocation(f->getSrc());
                } catch (const OCIO::Exception& e) {
                    // A grade folder without the look's file: one line naming the file
                    const std::string expanded = cfg->getCurrentContext()->resolveStringVar(f->getSrc());
                    if (!expanded.empty() && expanded[0] == '/')
                        throw Error(std::string(kGradesVar) + ": " + expanded + ": no such file");
                    throw Error("--look '" + look + "': " + one_line(e.what()));
                }
                // The scale grade is read; a curve grade (a curve look's) is checked before OCIO
                // opens it (a FIFO would block, a device never end)
                if (ends_with(src, look_scale_file(""))) {
                    g.path = path;
                    g.exposure = read_grade_exposure(g.path);
                } else {
                    check_input_file(path, kGradesVar, "a curve grade file (.clf)", kMaxGradeFileBytes);
                }
            }
    return g;
}

OCIO::ConstConfigRcPtr load_config_file(const std::string& path, const std::string& source)
{
    std::error_code ec;
    if (fs::is_directory(path, ec))
        throw Error(source + ": " + path + ": is a directory; expected a config file (e.g. DIR/config.ocio)");
    if (!fs::exists(path, ec))
        throw Error(source + ": " + path + ": no such config file");
    if (!fs::is_regular_file(path, ec))
        throw Error(source + ": " + path + ": is not a regular file; expected a config file");
    try {
        return OCIO::Config::CreateFromFile(path.c_str());
    } catch (const OCIO::Exception& e) {
        throw Error(source + ": " + path + ": cannot load (" + one_line(e.what()) + ")");
    }
}

OCIO::ConstConfigRcPtr load_config_file(const std::string& path)
{
    std::error_code ec;
    if (!fs::is_regular_file(path, ec))  // a directory or a FIFO too: "no such config file"
        throw Error("--config: " + path + ": no such config file");
    return load_config_file(path, "--config");
}

nlohmann::ordered_json look_measurement_json(const LookDef& look, const plugin::Adaptation& ad, double grade_exposure)
{
    nlohmann::ordered_json j;
    j["name"] = look.name;
    j["operator"] = look.op().name();
    j["adaptive"] = look.adaptive();
    if (!look.adaptive()) {
        j["viewer_exposure_stops"] = 0.0;
        return j;
    }
    // A frame with no finite pixel of Y > 0 carries no measurement: the grade stays (0)
    j["measured"] = ad.measured;
    j["viewer_exposure_stops"] = json_number(ad.measured ? plugin::dynamic_value_for(ad.exposure, grade_exposure) : 0.0);
    j[temporal::kScaleStopsKey] = ad.measured ? json_number(ad.exposure) : nlohmann::ordered_json();
    j["grade_scale_stops"] = json_number(grade_exposure);
    j["scale"] = json_number(ad.setup.scale);
    j["uses_absolute_luminance"] = look.op().uses_absolute_luminance();
    j["nits_per_unit"] = json_number(ad.calibration.nits_per_unit);
    j["calibration"] = plugin::calibration_line(look, ad.calibration);
    j["robust_max"] = ad.stats.has_percentiles ? json_number(ad.stats.robust_max) : nlohmann::ordered_json();
    j["stats"] = stats_json(ad.stats);
    return j;
}

}  // namespace otm
